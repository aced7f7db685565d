#pragma once
// Material models by name, with their parameters, defaults and presets.
//
// The registry is built from a compile-time list of models (material/model_list.hpp: each entry
// names a model's description function), once, on first use: nothing registers itself at static
// initialisation. The free functions below are the registry of that list; make_registry<List>()
// builds one for another list (tests append a model of their own to material::Models).
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "material/model.hpp"
#include "material/model_description.hpp"
#include "material/model_entry.hpp"

namespace scribesph::material {

// A parameter override as the user wrote it: name and text ("FS", "0.3"; "G", "170 GPa").
using Override = std::pair<std::string, std::string>;

class Registry {
 public:
  // Two models with one name are a programming error (std::logic_error naming it).
  explicit Registry(std::vector<ModelDescription> models);

  const ModelDescription* find(const std::string& name) const;
  std::vector<std::string> names() const;  // sorted

  // Resolves defaults <- preset <- overrides into a ParameterSet. `context` prefixes every error
  // (e.g. "case.toml: materials.matrix"), so messages name file and key. Unknown model, preset or
  // parameter names are errors that list (or suggest) the valid ones.
  ParameterSet resolve_parameters(const std::string& model_name, const std::string& preset,
                                  const std::vector<Override>& overrides, const std::string& context) const;
  // The same resolution, and the model built from it.
  std::unique_ptr<Model> make_model(const std::string& model_name, const std::string& preset,
                                    const std::vector<Override>& overrides, const std::string& context) const;

 private:
  const ModelDescription& find_or_throw(const std::string& model_name, const std::string& context) const;
  std::map<std::string, ModelDescription> models_;
};

// The registry of a list of models (material/model_entry.hpp: ModelList).
template <class... Entries>
Registry make_registry(ModelList<Entries...>) {
  std::vector<ModelDescription> models;
  (models.push_back(Entries::describe()), ...);
  return Registry(std::move(models));
}
template <class List>
Registry make_registry() {
  return make_registry(List{});
}

// The registry of material::Models (material/model_list.hpp).
const Registry& registry();

const ModelDescription* find_model(const std::string& name);
std::vector<std::string> model_names();
std::unique_ptr<Model> make_model(const std::string& model_name, const std::string& preset,
                                  const std::vector<Override>& overrides, const std::string& context);
ParameterSet resolve_parameters(const std::string& model_name, const std::string& preset,
                                const std::vector<Override>& overrides, const std::string& context);

}  // namespace scribesph::material
