// Parameter resolution (defaults <- preset <- overrides) and every JH-2 parameter check.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "material/jh2.hpp"
#include "material/registry.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::material;

std::string error_of(const std::string& model, const std::string& preset, const std::vector<Override>& o) {
  try {
    make_model(model, preset, o, "case.toml: materials.matrix");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_CONTAINS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

TEST(MaterialRegistry, BothModelsRegistered) {
  const std::vector<std::string> names = model_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "jh2"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "elastic"), names.end());
  ASSERT_NE(find_model("jh2"), nullptr);
  EXPECT_EQ(find_model("jh2")->parameters.size(), 19u);
  EXPECT_EQ(find_model("nope"), nullptr);
}

TEST(MaterialRegistry, PresetsAreTable1) {
  // Li et al. Table 1, FS = 0.2; checked value by value against the paper's table.
  const ParameterSet m = resolve_parameters("jh2", "sic_matrix", {}, "t");
  const ParameterSet f = resolve_parameters("jh2", "sic_fiber", {}, "t");
  for (const ParameterSet* p : {&m, &f}) {
    EXPECT_EQ(p->at("A"), 0.96);
    EXPECT_EQ(p->at("B"), 0.35);
    EXPECT_EQ(p->at("C"), 0.09);
    EXPECT_EQ(p->at("M"), 1.0);
    EXPECT_EQ(p->at("N"), 0.65);
    EXPECT_EQ(p->at("EPSI"), 1.0);
    EXPECT_EQ(p->at("SFMAX"), 0.132);
    EXPECT_EQ(p->at("BETA"), 1.0);
    EXPECT_EQ(p->at("D1"), 0.48);
    EXPECT_EQ(p->at("D2"), 0.48);
    EXPECT_EQ(p->at("HEL"), 11.7e9);
    EXPECT_EQ(p->at("PHEL"), 7.0e9);
    EXPECT_EQ(p->at("K1"), 220e9);
    EXPECT_EQ(p->at("K2"), 361e9);
    EXPECT_EQ(p->at("K3"), 0.0);
    EXPECT_EQ(p->at("FS"), 0.2);
  }
  EXPECT_EQ(m.at("density"), 3163.0);
  EXPECT_EQ(m.at("G"), 170e9);
  EXPECT_EQ(m.at("T"), 0.75e9);
  EXPECT_EQ(f.at("density"), 2370.0);
  EXPECT_EQ(f.at("G"), 56.67e9);
  EXPECT_EQ(f.at("T"), 3.0e9);
}

TEST(MaterialRegistry, OverridesTakeUnitsAndWin) {
  const ParameterSet p = resolve_parameters(
      "jh2", "sic_matrix", {{"FS", "0.3"}, {"G", "150 GPa"}, {"density", "3.2 g/cm^3"}}, "t");
  EXPECT_EQ(p.at("FS"), 0.3);
  EXPECT_EQ(p.at("G"), 150e9);
  EXPECT_DOUBLE_EQ(p.at("density"), 3200.0);
  // A unit of the wrong dimension names context and parameter.
  const std::string e = error_of("jh2", "sic_matrix", {{"G", "170 m/s"}});
  EXPECT_EQ(e.rfind("case.toml: materials.matrix: G: ", 0), 0u) << e;
  EXPECT_CONTAINS(e, "speed");
}

TEST(MaterialRegistry, DefaultsFillWhatIsNotGiven) {
  // EPSI = 1/s, BETA = 1, K3 = 0 default; everything else must be given.
  std::vector<Override> all = {
      {"A", "0.96"},       {"B", "0.35"},       {"C", "0.09"},     {"M", "1"},
      {"N", "0.65"},       {"SFMAX", "0.132"},  {"D1", "0.48"},    {"D2", "0.48"},
      {"HEL", "11.7 GPa"}, {"PHEL", "7 GPa"},   {"K1", "220 GPa"}, {"K2", "361 GPa"},
      {"FS", "0.2"},       {"density", "3163"}, {"G", "170 GPa"},  {"T", "0.75 GPa"}};
  const ParameterSet p = resolve_parameters("jh2", "", all, "t");
  EXPECT_EQ(p.at("EPSI"), 1.0);
  EXPECT_EQ(p.at("BETA"), 1.0);
  EXPECT_EQ(p.at("K3"), 0.0);
  all.erase(all.begin() + 5);  // SFMAX
  const std::string e = error_of("jh2", "", all);
  EXPECT_EQ(e.rfind("case.toml: materials.matrix: SFMAX: missing required parameter", 0), 0u) << e;
}

TEST(MaterialRegistry, UnknownNamesSuggestOrList) {
  std::string e = error_of("jh2", "sic_matrix", {{"HELL", "11 GPa"}});
  EXPECT_EQ(e.rfind("case.toml: materials.matrix: HELL: unknown parameter", 0), 0u) << e;
  EXPECT_CONTAINS(e, "did you mean 'HEL'?");
  EXPECT_CONTAINS(error_of("jh2", "sic_matrix", {{"fs", "0.1"}}), "did you mean 'FS'?");
  EXPECT_CONTAINS(error_of("jh2", "sic_matrix", {{"densty", "1"}}), "did you mean 'density'?");
  EXPECT_CONTAINS(error_of("elastic", "", {{"youngs_modulos", "1"}}), "did you mean 'youngs_modulus'?");
  e = error_of("jh2", "sic_matrx", {});
  EXPECT_EQ(e.rfind("case.toml: materials.matrix: sic_matrx: unknown preset", 0), 0u) << e;
  EXPECT_CONTAINS(e, "sic_fiber, sic_matrix");
  e = error_of("jh3", "", {});
  EXPECT_EQ(e.rfind("case.toml: materials.matrix: jh3: unknown material model", 0), 0u) << e;
  EXPECT_CONTAINS(e, "elastic, jh2");
  EXPECT_CONTAINS(error_of("jh2", "sic_matrix", {{"FS", "abc"}}), "FS: 'abc' is not a number");
}

struct BadValue {
  const char* name;
  const char* value;
  const char* reason;  // a piece of the message
};

TEST(Jh2Parameters, EveryCheckRejects) {
  const BadValue cases[] = {
      {"PHEL", "11.7 GPa", "must be < HEL"},  // PHEL = HEL: sigma_HEL = 0
      {"PHEL", "12 GPa", "sigma_HEL = 1.5 (HEL - PHEL)"},
      {"BETA", "-0.1", "[0, 1]"},
      {"BETA", "1.5", "[0, 1]"},
      {"K1", "0", "must be > 0"},
      {"K1", "-220 GPa", "must be > 0"},
      {"G", "0", "must be > 0"},
      {"density", "-1", "must be > 0"},
      {"HEL", "0", "must be > 0"},
      {"PHEL", "0", "must be > 0"},
      {"PHEL", "-1 GPa", "must be > 0"},
      {"EPSI", "0", "must be > 0"},
      {"D1", "0", "must be > 0"},
      {"D1", "-0.48", "must be > 0"},
      {"D2", "-0.1", "must be >= 0"},
      {"T", "-1 GPa", "must be >= 0"},
      {"A", "0", "must be > 0"},
      {"N", "0", "must be > 0"},
      {"M", "-1", "must be > 0"},
      {"B", "-0.35", "must be >= 0"},
      {"C", "-0.09", "must be >= 0"},
      {"SFMAX", "-0.1", "must be >= 0"},
  };
  for (const BadValue& c : cases) {
    const std::string e = error_of("jh2", "sic_matrix", {{c.name, c.value}});
    EXPECT_EQ(e.rfind(std::string("case.toml: materials.matrix: ") + c.name + ": ", 0), 0u)
        << c.name << " = " << c.value << ": " << e;
    EXPECT_CONTAINS(e, c.reason);
  }
  // Values at the edges of the ranges are accepted.
  for (const Override& ok : std::vector<Override>{{"BETA", "0"},
                                                  {"BETA", "1"},
                                                  {"D2", "0"},
                                                  {"T", "0"},
                                                  {"B", "0"},
                                                  {"C", "0"},
                                                  {"K2", "-100 GPa"},
                                                  {"K3", "1000 GPa"},
                                                  {"FS", "-0.5"},
                                                  {"FS", "0"}}) {
    EXPECT_EQ(error_of("jh2", "sic_matrix", {ok}), "(no error)") << ok.first << " = " << ok.second;
  }
}

TEST(Jh2Parameters, ModelReportsItsModuli) {
  const auto m = make_model("jh2", "sic_matrix", {}, "t");
  EXPECT_EQ(m->name(), "jh2");
  EXPECT_EQ(m->bulk_modulus(), 220e9);
  EXPECT_EQ(m->shear_modulus(), 170e9);
  EXPECT_EQ(m->reference_density(), 3163.0);
  // sqrt((220 + 226.667) GPa / 3163) = 11883.4 m/s.
  EXPECT_NEAR(m->reference_sound_speed(), 11883.4, 0.1);
}

}  // namespace
