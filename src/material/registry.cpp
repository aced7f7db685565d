// Material models by name: the table built from the list of models, and the resolution of a
// model's parameters from defaults, a preset and the user's overrides (see registry.hpp).
#include "material/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string_view>

#include "core/edit_distance.hpp"
#include "core/error.hpp"
#include "material/model_list.hpp"

namespace scribesph::material {
namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

const ParameterSpec* find_parameter(const ModelDescription& d, std::string_view name) {
  for (const ParameterSpec& p : d.parameters)
    if (p.name == name) return &p;
  return nullptr;
}

std::string closest_parameter(const ModelDescription& d, std::string_view name) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const ParameterSpec& p : d.parameters) {
    const std::size_t distance = edit_distance(name, p.name);
    if (distance < best_distance) {
      best_distance = distance;
      best = p.name;
    }
  }
  return best;
}

}  // namespace

Registry::Registry(std::vector<ModelDescription> models) {
  for (ModelDescription& d : models) {
    const std::string name = d.name;
    if (!models_.emplace(name, std::move(d)).second) {
      throw std::logic_error(fmt::format("material model '{}' is in the list of models twice", name));
    }
  }
}

const ModelDescription* Registry::find(const std::string& name) const {
  const auto it = models_.find(name);
  return it == models_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> names;
  for (const auto& [name, description] : models_) names.push_back(name);
  return names;
}

const ModelDescription& Registry::find_or_throw(const std::string& model_name, const std::string& context) const {
  const ModelDescription* description = find(model_name);
  if (description == nullptr) {
    throw InputError(
        fmt::format("{}: {}: unknown material model (valid: {})", context, model_name, join(names())));
  }
  return *description;
}

ParameterSet Registry::resolve_parameters(const std::string& model_name, const std::string& preset,
                                          const std::vector<Override>& overrides, const std::string& context) const {
  const ModelDescription& d = find_or_throw(model_name, context);

  ParameterSet values;
  for (const ParameterSpec& p : d.parameters)
    if (p.default_value) values[p.name] = *p.default_value;

  if (!preset.empty()) {
    const auto it = d.presets.find(preset);
    if (it == d.presets.end()) {
      std::vector<std::string> valid;
      for (const auto& [name, set] : d.presets) valid.push_back(name);
      throw InputError(fmt::format("{}: {}: unknown preset of model '{}' (valid: {})", context, preset,
                                   model_name, valid.empty() ? std::string("none") : join(valid)));
    }
    for (const auto& [name, value] : it->second) values[name] = value;
  }

  for (const auto& [name, text] : overrides) {
    const ParameterSpec* spec = find_parameter(d, name);
    if (spec == nullptr) {
      std::vector<std::string> valid;
      for (const ParameterSpec& p : d.parameters) valid.push_back(p.name);
      throw InputError(fmt::format("{}: {}: unknown parameter of model '{}'; did you mean '{}'? (valid: {})",
                                   context, name, model_name, closest_parameter(d, name), join(valid)));
    }
    values[name] = units::parse(text, spec->dimension, fmt::format("{}: {}", context, name));
  }

  for (const ParameterSpec& p : d.parameters) {
    if (p.required && values.find(p.name) == values.end()) {
      throw InputError(fmt::format("{}: {}: missing required parameter of model '{}' ({}, in {}){}", context,
                                   p.name, model_name, p.description,
                                   p.dimension == units::Dimension::dimensionless
                                       ? std::string("no unit")
                                       : std::string(units::si_unit(p.dimension)),
                                   preset.empty() ? "; no preset was given" : ""));
    }
  }
  return values;
}

std::unique_ptr<Model> Registry::make_model(const std::string& model_name, const std::string& preset,
                                            const std::vector<Override>& overrides,
                                            const std::string& context) const {
  const ParameterSet values = resolve_parameters(model_name, preset, overrides, context);
  const ModelDescription& d = find_or_throw(model_name, context);
  try {
    return d.create(values);
  } catch (const InputError& e) {
    // The model names the parameter and the reason; we add where the values came from.
    throw InputError(fmt::format("{}: {}", context, e.what()));
  }
}

const Registry& registry() {
  // Built on first use, from the list: no static initialisation order, nothing for a linker to drop.
  static const Registry models = make_registry<Models>();
  return models;
}

const ModelDescription* find_model(const std::string& name) { return registry().find(name); }

std::vector<std::string> model_names() { return registry().names(); }

std::unique_ptr<Model> make_model(const std::string& model_name, const std::string& preset,
                                  const std::vector<Override>& overrides, const std::string& context) {
  return registry().make_model(model_name, preset, overrides, context);
}

ParameterSet resolve_parameters(const std::string& model_name, const std::string& preset,
                                const std::vector<Override>& overrides, const std::string& context) {
  return registry().resolve_parameters(model_name, preset, overrides, context);
}

}  // namespace scribesph::material
