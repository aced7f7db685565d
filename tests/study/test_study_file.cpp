// Study files: the expansion of sweeps, linked axes and variants into runs (names, the order of the
// overrides), the values each variant reports, the regression per group, and the errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "study/calibration.hpp"
#include "study/results.hpp"
#include "study/runner.hpp"
#include "study/study_file.hpp"

namespace {
namespace fs = std::filesystem;
using namespace scribesph::study;

class StudyFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("scribesph_study_file_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write("case.toml",
          "[run]\nend_time = \"1 us\"\n[workpiece]\nsize = [\"60 um\", \"60 um\", \"30 um\"]\nspacing = \"2 um\"\n"
          "material = \"m\"\n[workpiece.fibers]\nmaterial = \"m\"\norientation = \"transversal\"\n"
          "[materials.m]\nmodel = \"elastic\"\ndensity = 3000\nyoungs_modulus = \"400 GPa\"\npoisson_ratio = 0.2\n"
          "[tool]\npreset = \"paper_20ms\"\nspeed = \"20 m/s\"\ndepth_of_cut = \"10 um\"\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  std::string error_of(const std::string& text) {
    try {
      read_study(write("bad.toml", text));
    } catch (const scribesph::InputError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(StudyFile, SweepIsTheCartesianProductWithTheLastAxisFastest) {
  const Study s = read_study(write("s.toml",
                                   "[study]\nname = \"demo\"\nbase = \"case.toml\"\njobs = 2\n"
                                   "[set]\nworkpiece.spacing = \"3 um\"\n"
                                   "[sweep]\n\"tool.depth_of_cut\" = [\"10 um\", \"15 um\"]\n"
                                   "workpiece.fibers.orientation = [\"transversal\", \"normal\", \"longitudinal\"]\n"),
                             {"run.end_time=\"2 us\""});
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.jobs, 2);
  EXPECT_EQ(s.output, fs::path("results/demo"));
  ASSERT_EQ(s.columns.size(), 2u);
  EXPECT_EQ(s.columns[0], "tool.depth_of_cut");
  EXPECT_EQ(s.columns[1], "workpiece.fibers.orientation");
  ASSERT_EQ(s.variants.size(), 6u);
  EXPECT_EQ(s.variants[0].name, "depth_of_cut-10um_orientation-transversal");
  EXPECT_EQ(s.variants[1].name, "depth_of_cut-10um_orientation-normal");
  EXPECT_EQ(s.variants[5].name, "depth_of_cut-15um_orientation-longitudinal");
  // [set] first, then the axes, then the command's --set.
  const std::vector<std::string> expected{"workpiece.spacing=\"3 um\"", "tool.depth_of_cut=\"15 um\"",
                                          "workpiece.fibers.orientation=\"longitudinal\"", "run.end_time=\"2 us\""};
  EXPECT_EQ(s.variants[5].set, expected);
  EXPECT_EQ(s.variants[5].base, dir_ / "case.toml");

  const std::vector<ResolvedVariant> resolved = resolve_variants(s);
  EXPECT_EQ(resolved[5].values, (std::vector<std::string>{"15 um", "longitudinal"}));
  EXPECT_DOUBLE_EQ(resolved[5].resolved.workpiece.spacing, 3e-6);
  EXPECT_DOUBLE_EQ(*resolved[5].resolved.run.end_time, 2e-6);
  EXPECT_DOUBLE_EQ(resolved[5].resolved.grains.front().depth_of_cut, 15e-6);
}

TEST_F(StudyFile, LinkedKeysStepTogetherAndVariantsAreCrossedWithTheAxes) {
  const Study s = read_study(write("s.toml",
                                   "[study]\nbase = \"case.toml\"\ncolumns = [\"materials.m.youngs_modulus\"]\n"
                                   "[[linked]]\nname = \"v\"\nlabels = [\"slow\", \"fast\"]\n"
                                   "\"tool.speed\" = [\"20 m/s\", \"40 m/s\"]\n"
                                   "\"tool.preset\" = [\"paper_20ms\", \"paper_40ms\"]\n"
                                   "[[variant]]\nname = \"soft\"\nset = { \"materials.m.youngs_modulus\" = \"200 GPa\" }\n"
                                   "[[variant]]\nname = \"stiff\"\n"));
  EXPECT_EQ(s.name, "s");
  ASSERT_EQ(s.variants.size(), 4u);
  EXPECT_EQ(s.variants[0].name, "soft_v-slow");
  EXPECT_EQ(s.variants[3].name, "stiff_v-fast");
  EXPECT_EQ(s.variants[1].set, (std::vector<std::string>{"materials.m.youngs_modulus=\"200 GPa\"",
                                                         "tool.speed=\"40 m/s\"", "tool.preset=\"paper_40ms\""}));
  const std::vector<ResolvedVariant> r = resolve_variants(s);
  EXPECT_EQ(r[1].values, (std::vector<std::string>{"40 m/s", "paper_40ms", "200 GPa"}));
  EXPECT_EQ(r[3].values, (std::vector<std::string>{"40 m/s", "paper_40ms", "400 GPa"}));
  EXPECT_DOUBLE_EQ(r[3].resolved.grains.front().speed, 40.0);
}

TEST_F(StudyFile, APassContinuesTheRunOfItsSourceWithTheSameAxisValues) {
  // Each run of a continued variant continues the source's run at the same axis values; the source
  // writes its end state (output.final_state forced on), the pass's own keys stay its own.
  const Study s = read_study(write("s.toml",
                                   "[study]\nbase = \"case.toml\"\n"
                                   "[sweep]\n\"tool.speed\" = [\"20 m/s\", \"40 m/s\"]\n"
                                   "[[variant]]\nname = \"first\"\n"
                                   "[[variant]]\nname = \"beside\"\ncontinue_from = \"first\"\n"
                                   "set = { \"continue.groove_offset\" = 0.5 }\n"));
  ASSERT_EQ(s.variants.size(), 4u);
  EXPECT_EQ(s.variants[0].continue_from, "");
  EXPECT_EQ(s.variants[2].name, "beside_speed-20m_s");
  EXPECT_EQ(s.variants[2].continue_from, "first_speed-20m_s");
  EXPECT_EQ(s.variants[3].continue_from, "first_speed-40m_s");
  const std::vector<ResolvedVariant> r = resolve_variants(s);
  EXPECT_TRUE(r[0].resolved.output.final_state);
  EXPECT_TRUE(r[1].resolved.output.final_state);
  EXPECT_FALSE(r[2].resolved.output.final_state);
  EXPECT_DOUBLE_EQ(r[3].resolved.continuation.groove_offset, 0.5);
  EXPECT_EQ(source_index(r, r[3]), 1u);
}

TEST_F(StudyFile, BadContinueFromIsRefused) {
  const std::string head = "[study]\nbase = \"case.toml\"\n";
  EXPECT_NE(error_of(head + "[[variant]]\nname = \"a\"\ncontinue_from = \"nobody\"\n").find(
                ":5: variant[0].continue_from: no [[variant]] is named 'nobody'"),
            std::string::npos);
  EXPECT_NE(error_of(head + "[[variant]]\nname = \"a\"\ncontinue_from = \"a\"\n").find("not defined before"),
            std::string::npos);
  // A pass on another workpiece: refused when the variants are resolved, naming the key.
  const Study s = read_study(write("p.toml", head + "[[variant]]\nname = \"a\"\n[[variant]]\nname = \"b\"\n"
                                                    "continue_from = \"a\"\nset = { \"workpiece.spacing\" = \"3 um\" }\n"));
  try {
    resolve_variants(s);
    FAIL() << "no error";
  } catch (const scribesph::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("variant 'b' (continue_from = \"a\")"), std::string::npos) << m;
    EXPECT_NE(m.find("workpiece.spacing"), std::string::npos) << m;
  }
}

TEST_F(StudyFile, ErrorsNameTheFileLineAndKey) {
  EXPECT_EQ(error_of("[study]\nbase = \"case.toml\"\n[sweep]\n\"tool.speed\" = \"20 m/s\"\n"),
            (dir_ / "bad.toml").string() + ":4: sweep.tool.speed: expected a list of values, e.g. [\"10 um\", \"15 um\"]");
  EXPECT_NE(error_of("[study]\nbase = \"nothere.toml\"\n").find("does not exist"), std::string::npos);
  EXPECT_NE(error_of("[study]\nbase = \"case.toml\"\njbos = 2\n").find(":3: study.jbos: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("[study]\nbase = \"case.toml\"\n[[linked]]\na = [1, 2]\nb = [1]\n").find(":5: linked[0].b: has 1 values"),
            std::string::npos);
  EXPECT_NE(error_of("[[variant]]\nname = \"a b\"\nbase = \"case.toml\"\n").find("not usable as a folder name"),
            std::string::npos);
  EXPECT_NE(error_of("[study]\nbase = \"case.toml\"\n[sweep]\nx = [1, 1]\n").find("two variants are named"),
            std::string::npos);
  // A bad value is caught when the variants are resolved, before anything runs.
  const Study s = read_study(write("v.toml", "[study]\nbase = \"case.toml\"\n[sweep]\n\"tool.speed\" = [\"20 GPa\"]\n"));
  try {
    resolve_variants(s);
    FAIL() << "no error";
  } catch (const scribesph::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("variant 'speed-20GPa'"), std::string::npos) << m;
    EXPECT_NE(m.find("is a pressure, but a speed is expected"), std::string::npos) << m;
  }
}

TEST(StudyNames, SafeNamesAndTomlText) {
  EXPECT_EQ(safe_name("15 um"), "15um");
  EXPECT_EQ(safe_name("20 m/s"), "20m_s");
  EXPECT_EQ(safe_name("[1, 0, 0]"), "_1_0_0_");
  toml::table t = toml::parse("a = \"15 um\"\nb = 0.25\nc = [1, 0, 0]\nd = 3\n");
  EXPECT_EQ(toml_text(*t.get("a")), "\"15 um\"");
  EXPECT_EQ(toml_text(*t.get("b")), "0.25");
  toml::table f = toml::parse("x = 0.1\ny = 2.0\nz = 1e-9\n");
  EXPECT_EQ(toml_text(*f.get("x")), "0.1");
  EXPECT_EQ(toml_text(*f.get("y")), "2.0");
  EXPECT_EQ(toml_text(*f.get("z")), "1e-09");
  EXPECT_EQ(toml_text(*t.get("c")), "[ 1, 0, 0 ]");
  EXPECT_EQ(value_label(*t.get("d")), "3");
}

// Two speeds × two orientations × three depths with peaks on known lines: one line per group,
// slopes and intercepts recovered, R² = 1; a group with a missing run gets no line.
TEST(StudyResults, RegressionPerGroupOfTheOtherValues) {
  std::vector<ResultRow> rows;
  const std::vector<std::string> columns{"tool.speed", "tool.depth_of_cut"};
  for (double v : {20.0, 40.0}) {
    for (const char* o : {"transversal", "normal"}) {
      for (double d : {10e-6, 15e-6, 20e-6}) {
        ResultRow r;
        r.name = "x";
        r.values = {v == 20.0 ? "20 m/s" : "40 m/s", "d"};
        r.speed = v, r.orientation = o, r.depth_of_cut = d;
        const double slope = (std::string(o) == "normal" ? 2e5 : 1e5) * (v / 20.0);
        r.peak_fn = slope * d + 0.25;
        if (!(v == 40.0 && std::string(o) == "normal" && d == 15e-6)) rows.push_back(r);
        else {
          r.peak_fn.reset();
          rows.push_back(r);
        }
      }
    }
  }
  const std::vector<GroupRegression> g = regress_on_depth(columns, rows);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].group, "tool.speed=20 m/s, speed=20 m/s, orientation=transversal");
  EXPECT_NEAR(g[0].fit.slope, 1e5, 1e-4);
  EXPECT_NEAR(g[1].fit.slope, 2e5, 1e-4);
  EXPECT_NEAR(g[2].fit.slope, 2e5, 1e-4);  // 40 m/s transversal
  EXPECT_NEAR(g[2].fit.intercept, 0.25, 1e-9);
  EXPECT_NEAR(g[2].fit.r_squared, 1.0, 1e-12);
  EXPECT_EQ(g[2].fit.points, 3);
  // One depth only: no regression at all.
  std::vector<ResultRow> single(rows.begin(), rows.begin() + 1);
  EXPECT_TRUE(regress_on_depth(columns, single).empty());
}

// RMS = sqrt(((1.1-1)^2 + (1.8-2)^2) / 2) = sqrt(0.025); mean relative = (0.1 + 0.1) / 2.
TEST(Calibration, ObjectivesHandComputed) {
  EXPECT_NEAR(objective_value(Objective::rms, {1.1, 1.8}, {1.0, 2.0}), std::sqrt(0.025), 1e-14);
  EXPECT_NEAR(objective_value(Objective::mean_relative, {1.1, 1.8}, {1.0, 2.0}), 0.1, 1e-14);
  Parameter p;
  p.key = "materials.m.T";
  p.unit = "GPa";
  EXPECT_EQ(p.set_argument(0.75), "materials.m.T=\"0.75 GPa\"");
  p.unit.clear();
  EXPECT_EQ(p.set_argument(0.35), "materials.m.T=0.35");
}

}  // namespace
