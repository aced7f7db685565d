#pragma once
// What a material model tells the registry about itself: its name, its parameters with their
// dimensions and defaults, its presets and the factory that builds it (material/registry.hpp
// resolves the parameters; material/model_list.hpp lists the models).
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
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
  std::string name;                             // "jh2"
  std::string summary;                          // one line for --help and docs
  std::vector<ParameterSpec> parameters;        // every settable parameter
  std::map<std::string, ParameterSet> presets;  // e.g. "sic_matrix"
  // Builds the model from a complete ParameterSet; throws InputError for inconsistent values
  // (the message names the parameter and the reason; the caller prefixes where it came from).
  std::function<std::unique_ptr<Model>(const ParameterSet&)> create;
};

}  // namespace scribesph::material
