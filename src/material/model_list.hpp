#pragma once
// The material models, one line each: the model's description function (name, parameters,
// presets, create; in the model's own file) and, for a model the GPU backend runs, its point model
// (a POD constants type and an SCRIBESPH_HD update). The registry (find_model, make_model, ...) and
// the device dispatch (gpu::material_point_update) are built from this list and nothing else;
// adding a model is its file(s) and one line here (docs/architecture.md, "Adding a material model").
// The order is only the device's index of a model within a run (nothing stores it).
#include "material/elastic.hpp"
#include "material/jh2.hpp"
#include "material/model_entry.hpp"

namespace scribesph::material {

// One model a line:
// clang-format off
using Models = ModelList<
    ModelEntry<describe_elastic, ElasticPoint>,
    ModelEntry<describe_jh2, Jh2Point>>;
// clang-format on

}  // namespace scribesph::material
