#pragma once
// Material models by name, with their parameters, defaults and presets.
//
// A model's file defines a ModelDescription and registers it with a file-scope
//   const bool registered = scribesph::material::register_model(describe_my_model());
// The library is linked as an object library, so that registration always runs.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/units.hpp"
#include "material/model.hpp"

namespace scribesph::material {

// One named parameter of a model, e.g. {"HEL", pressure, "Hugoniot elastic limit"}.
struct ParameterSpec {
  std::string name;
  units::Dimension dimension = units::Dimension::dimensionless;
  std::string description;
  std::optional<double> default_value;  // none: must come from a preset or be set
  // A required parameter without a default must be given by the preset or an override. Optional
  // parameters (alternatives, e.g. the elastic model's (E, nu) or (K, G)) may stay unset; the
  // model's `create` then checks which combination was given.
  bool required = true;
};

// Resolved parameter values in SI, by name.
using ParameterSet = std::map<std::string, double>;

struct ModelDescription {
  std::string name;                           // "jh2"
  std::string summary;                        // one line for --help and docs
  std::vector<ParameterSpec> parameters;      // every settable parameter
  std::map<std::string, ParameterSet> presets;  // e.g. "sic_matrix"
  // Builds the model from a complete ParameterSet; throws InputError for inconsistent values
  // (the message names the parameter and the reason; the caller prefixes where it came from).
  std::function<std::unique_ptr<Model>(const ParameterSet&)> create;
};

bool register_model(ModelDescription description);
const ModelDescription* find_model(const std::string& name);
std::vector<std::string> model_names();

// A parameter override as the user wrote it: name and text ("FS", "0.3"; "G", "170 GPa").
using Override = std::pair<std::string, std::string>;

// Resolves defaults <- preset <- overrides into a ParameterSet and creates the model. `context`
// prefixes every error (e.g. "case.toml: materials.matrix"), so messages name file and key.
// Unknown model, preset or parameter names are errors that list (or suggest) the valid ones.
std::unique_ptr<Model> make_model(const std::string& model_name, const std::string& preset,
                                  const std::vector<Override>& overrides, const std::string& context);

// Same resolution, returning the parameters (for resolved case files and `scribesph info`).
ParameterSet resolve_parameters(const std::string& model_name, const std::string& preset,
                                const std::vector<Override>& overrides, const std::string& context);

}  // namespace scribesph::material
