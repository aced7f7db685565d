// The recipe for a new material model (docs/architecture.md, "Adding a material model") with a
// model that exists only here (linear_fluid_model.hpp): one line appends it to the list of models,
// and the registry and the GPU backend's dispatch built from that list find it. The built-in list
// (material/model_list.hpp) is extended here, not edited, so the program itself never sees it.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "gpu/device_setup.hpp"
#include "gpu/device_solver.hpp"
#include "material/linear_fluid_model.hpp"  // tests/material/
#include "material/model_list.hpp"
#include "material/point_dispatch.hpp"
#include "material/registry.hpp"

namespace scribesph {
namespace {

using material::ModelEntry;
using test_models::describe_linear_fluid;
using test_models::describe_linear_fluid_cpu;
using test_models::LinearFluidPoint;

// The one line of the recipe (here appended to the built-in list; in src it is a line of
// material/model_list.hpp), and a model the GPU backend does not run.
using TestModels = material::Models::append<ModelEntry<describe_linear_fluid, LinearFluidPoint>,
                                            ModelEntry<describe_linear_fluid_cpu>>;

std::string error_of(const material::Registry& r, const std::string& model, const std::string& preset) {
  try {
    r.make_model(model, preset, {}, "case.toml: materials.water");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MaterialModelList, MakeModelFindsAnAppendedModelWithItsParametersAndPresets) {
  const material::Registry r = material::make_registry<TestModels>();
  EXPECT_EQ(r.names(), (std::vector<std::string>{"elastic", "jh2", "linear_fluid", "linear_fluid_cpu"}));
  const material::ModelDescription* d = r.find("linear_fluid");
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->parameters.size(), 2u);
  EXPECT_EQ(d->parameters[1].name, "bulk_modulus");
  EXPECT_EQ(d->presets.count("water"), 1u);

  // The preset, and an override with a unit over it.
  const std::unique_ptr<material::Model> m =
      r.make_model("linear_fluid", "water", {{"bulk_modulus", "2 GPa"}}, "t");
  EXPECT_EQ(m->name(), "linear_fluid");
  EXPECT_EQ(m->reference_density(), 998.2);
  EXPECT_EQ(m->bulk_modulus(), 2e9);
  EXPECT_DOUBLE_EQ(m->reference_sound_speed(), std::sqrt(2e9 / 998.2));
  // The registry's checks apply to it as to the built-in models.
  EXPECT_EQ(error_of(r, "linear_fluid", "")
                .rfind("case.toml: materials.water: density: missing required parameter "
                       "of model 'linear_fluid'",
                       0),
            0u);
  EXPECT_NE(error_of(r, "linear_fluid", "sea").find("unknown preset of model 'linear_fluid' (valid: water)"),
            std::string::npos);
  // The built-in models are still there, and the program's own registry is untouched.
  EXPECT_EQ(r.make_model("jh2", "sic_matrix", {}, "t")->name(), "jh2");
  EXPECT_EQ(material::find_model("linear_fluid"), nullptr);
  EXPECT_EQ(material::model_names(), (std::vector<std::string>{"elastic", "jh2"}));
}

TEST(MaterialModelList, AnUnknownModelNameListsTheValidNames) {
  const material::Registry r = material::make_registry<TestModels>();
  EXPECT_EQ(
      error_of(r, "linear_flud", ""),
      "case.toml: materials.water: linear_flud: unknown material model (valid: elastic, jh2, linear_fluid, "
      "linear_fluid_cpu)");
}

TEST(MaterialModelList, TheDeviceDispatchRunsTheAppendedModelsPointUpdate) {
  const material::Registry r = material::make_registry<TestModels>();
  const std::unique_ptr<material::Model> fluid = r.make_model("linear_fluid", "water", {}, "t");
  const std::optional<gpu::MaterialConstantsOf<TestModels>> m =
      gpu::material_constants<TestModels>(*fluid, 7.0);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->point.index, 2u);  // its place in the list
  EXPECT_EQ(m->speed_limit, 7.0);

  material::PointState a, b;
  a.deviatoric_stress = b.deviatoric_stress = {1e6, -2e6, 1e6, 3e5, 0, 0};
  material::PointIncrement inc;
  inc.rate_of_deformation = {-1e3, 0, 0, 0, 0, 0};
  inc.dt = 1e-7;
  inc.density = 998.2 * 1.001;
  const material::PointUpdate on_cpu = fluid->update(a, inc);
  const material::PointUpdate dispatched = gpu::material_point_update(*m, b, inc);
  EXPECT_EQ(b.deviatoric_stress, SymTensor3{});  // the fluid's update, not the elastic one
  EXPECT_EQ(b.pressure, a.pressure);
  EXPECT_NEAR(b.pressure, 2.2e9 * 1e-3, 1e-3);  // K mu
  EXPECT_EQ(dispatched.sound_speed, on_cpu.sound_speed);
  EXPECT_EQ(dispatched.strength, 0.0);

  // The built-in models keep their entries in the longer list, bit for bit.
  const std::unique_ptr<material::Model> jh2 = r.make_model("jh2", "sic_matrix", {}, "t");
  const auto mj = gpu::material_constants<TestModels>(*jh2, 0.0);
  ASSERT_TRUE(mj.has_value());
  EXPECT_EQ(mj->point.index, 1u);
  material::PointState c, e;
  c.pressure = e.pressure = 5e9;
  c.deviatoric_stress = e.deviatoric_stress = {-12e9, 6e9, 6e9, 3e9, 0, 0};
  inc.rate_of_deformation = {-1e5, 0.5e5, 0.5e5, 2e4, 0, 0};
  inc.dt = 1e-9;
  inc.density = 3163.0 * 1.02;
  const material::PointUpdate uc = jh2->update(c, inc), ue = gpu::material_point_update(*mj, e, inc);
  EXPECT_GT(uc.plastic_strain_increment, 0.0);
  EXPECT_EQ(c.deviatoric_stress, e.deviatoric_stress);
  EXPECT_EQ(c.damage, e.damage);
  EXPECT_EQ(uc.strength, ue.strength);
}

TEST(MaterialModelList, AModelWithoutAPointModelInTheListIsNotOnTheDevice) {
  const material::Registry r = material::make_registry<TestModels>();
  const std::unique_ptr<material::Model> fluid = r.make_model("linear_fluid", "water", {}, "t");
  const std::unique_ptr<material::Model> cpu_only = r.make_model("linear_fluid_cpu", "water", {}, "t");
  // An entry without a point model: the model says so.
  EXPECT_FALSE(gpu::material_constants<TestModels>(*cpu_only, 0.0).has_value());
  EXPECT_EQ(material::device_model_names<TestModels>(),
            (std::vector<std::string>{"elastic", "jh2", "linear_fluid"}));
  // A point model the list does not have: the built-in list cannot run the test model, and the
  // refusal names the built-in list's device models.
  EXPECT_FALSE(gpu::material_constants<material::Models>(*fluid, 0.0).has_value());
  std::vector<std::unique_ptr<material::Model>> materials;
  materials.push_back(r.make_model("linear_fluid", "water", {}, "t"));
  EXPECT_EQ(gpu::unsupported_on_device(materials, {"water"}, nullptr),
            "materials.water.model = \"linear_fluid\": the GPU backend has the elastic and jh2 models only");
  materials.front() = material::make_model("jh2", "sic_matrix", {}, "t");
  EXPECT_EQ(gpu::unsupported_on_device(materials, {"matrix"}, nullptr), "");
}

TEST(MaterialModelList, TwoModelsOfOneNameAreAProgrammingError) {
  using Twice = material::Models::append<ModelEntry<material::describe_elastic>>;
  EXPECT_THROW((void)material::make_registry<Twice>(), std::logic_error);
}

}  // namespace
}  // namespace scribesph
