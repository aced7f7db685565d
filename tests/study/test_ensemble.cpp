// Ensembles (study/ensemble.hpp, study/ensemble_table.hpp): the [ensemble] table and its errors, the
// realisations' values (stratified fibre offsets, seeds, common random numbers), their runs' names
// and overrides, and ensemble.csv's statistics against hand-computed values.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "study/archive.hpp"
#include "study/ensemble.hpp"
#include "study/ensemble_table.hpp"
#include "study/runner.hpp"
#include "study/study_file.hpp"

namespace {
namespace fs = std::filesystem;
using namespace scribesph::study;

class EnsembleFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("scribesph_ensemble_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // Fibres with the default 17 um pitch on a 2 um lattice: at most 8 offsets a spacing apart.
    write("case.toml",
          "[run]\nend_time = \"1 us\"\n[workpiece]\nsize = [\"60 um\", \"60 um\", \"30 um\"]\nspacing = \"2 um\"\n"
          "material = \"m\"\n[workpiece.fibers]\nmaterial = \"m\"\norientation = \"transversal\"\n"
          "offset = [\"1 um\", 0]\n"
          "[workpiece.porosity]\nvolume_fraction = 0.01\npore_diameter = \"6 um\"\n"
          "[materials.m]\nmodel = \"elastic\"\ndensity = 3000\nyoungs_modulus = \"400 GPa\"\npoisson_ratio = 0.2\n"
          "[tool]\npreset = \"paper_20ms\"\nspeed = \"20 m/s\"\ndepth_of_cut = \"10 um\"\n");
    write("plain.toml",
          "[run]\nend_time = \"1 us\"\n[workpiece]\nsize = [\"60 um\", \"60 um\", \"30 um\"]\nspacing = \"2 um\"\n"
          "material = \"m\"\n[materials.m]\nmodel = \"elastic\"\ndensity = 3000\nyoungs_modulus = \"400 GPa\"\n"
          "poisson_ratio = 0.2\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  std::string error_of(const std::string& text, bool resolve = false) {
    try {
      const Study s = read_study(write("bad.toml", text));
      if (resolve) resolve_variants(s);
    } catch (const scribesph::InputError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

const std::string sweep = "[study]\nbase = \"case.toml\"\n[sweep]\n\"tool.speed\" = [\"20 m/s\", \"40 m/s\"]\n";

TEST_F(EnsembleFile, EachVariantBecomesItsRealisationsWithCommonRandomNumbers) {
  const Study s = read_study(write("s.toml", sweep + "[ensemble]\nrealisations = 3\n"
                                                     "vary = [\"fiber_offset\", \"pore_seed\", \"jitter\"]\nseed = 7\n"));
  ASSERT_TRUE(s.ensemble);
  EXPECT_EQ(s.ensemble->realisations, 3);
  EXPECT_EQ(s.ensemble->seed, 7u);
  EXPECT_DOUBLE_EQ(s.ensemble->jitter, default_ensemble_jitter);
  const std::vector<ResolvedVariant> runs = resolve_variants(s);
  ASSERT_EQ(runs.size(), 6u);
  // Realisation by realisation: r1 of both speeds, then r2, then r3.
  EXPECT_EQ(runs[0].variant.name, "speed-20m_s_r1");
  EXPECT_EQ(runs[1].variant.name, "speed-40m_s_r1");
  EXPECT_EQ(runs[4].variant.name, "speed-20m_s_r3");
  EXPECT_EQ(runs[3].variant.ensemble_of, "speed-40m_s");
  EXPECT_EQ(runs[3].variant.realisation, 2);
  EXPECT_EQ(runs[3].variant.level, std::vector<std::size_t>{1});
  for (int k = 0; k < 3; ++k) {
    const auto& a = runs[static_cast<std::size_t>(2 * k)];
    const auto& b = runs[static_cast<std::size_t>(2 * k + 1)];
    // Realisation k of both speeds: the same offset, pores and jitter (the overrides after the axis').
    const std::vector<std::string> tail_a(a.variant.set.end() - 4, a.variant.set.end());
    const std::vector<std::string> tail_b(b.variant.set.end() - 4, b.variant.set.end());
    EXPECT_EQ(tail_a, tail_b);
    EXPECT_EQ(a.resolved.workpiece.fibers->offset, b.resolved.workpiece.fibers->offset);
    EXPECT_EQ(a.resolved.workpiece.porosity->seed, b.resolved.workpiece.porosity->seed);
    ASSERT_TRUE(a.resolved.workpiece.jitter);
    EXPECT_DOUBLE_EQ(a.resolved.workpiece.jitter->amplitude, default_ensemble_jitter);
  }
  // The realisations differ from each other in every varied value.
  EXPECT_NE(runs[0].resolved.workpiece.porosity->seed, runs[2].resolved.workpiece.porosity->seed);
  EXPECT_NE(runs[0].resolved.workpiece.jitter->seed, runs[2].resolved.workpiece.jitter->seed);
  EXPECT_NE(runs[0].resolved.workpiece.fibers->offset, runs[2].resolved.workpiece.fibers->offset);
}

TEST_F(EnsembleFile, FibreOffsetsAreStratifiedOverOnePitchAndAnEnsembleGrowsWithoutChangingItsRuns) {
  Ensemble e;
  e.realisations = 9;
  e.vary = {EnsembleVary::fiber_offset};
  e.seed = 11;
  const std::vector<Realisation> r = make_realisations(e);
  ASSERT_EQ(r.size(), 9u);
  // The first 8 values of u (radical inverse base 2) lie one in each eighth of the pitch, the 9 of v
  // (base 3) one in each ninth: sorted, they step by exactly 1/8 and 1/9 (both shifted by c_u, c_v).
  const auto sorted_steps = [&](std::size_t c, std::size_t n) {
    std::vector<double> u;
    for (std::size_t i = 0; i < n; ++i) u.push_back(r[i].offset_fraction[c]);
    std::sort(u.begin(), u.end());
    EXPECT_GE(u.front(), 0.0);
    EXPECT_LT(u.back(), 1.0);
    EXPECT_LT(u.front(), 1.0 / static_cast<double>(n));
    for (std::size_t i = 1; i < n; ++i) EXPECT_NEAR(u[i] - u[i - 1], 1.0 / static_cast<double>(n), 1e-12);
  };
  sorted_steps(0, 8);
  sorted_steps(1, 9);
  // u_2 - u_1 = 1/2 and v_2 - v_1 = 1/3 (mod 1): the radical inverses of 0 and 1.
  EXPECT_NEAR(std::fmod(r[1].offset_fraction[0] - r[0].offset_fraction[0] + 1.0, 1.0), 0.5, 1e-12);
  EXPECT_NEAR(std::fmod(r[1].offset_fraction[1] - r[0].offset_fraction[1] + 1.0, 1.0), 1.0 / 3.0, 1e-12);
  // A smaller ensemble of the same seed is the first realisations of this one; another seed differs.
  e.realisations = 4;
  const std::vector<Realisation> first = make_realisations(e);
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].offset_fraction, r[i].offset_fraction);
    EXPECT_EQ(first[i].pore_seed, r[i].pore_seed);
    EXPECT_EQ(first[i].jitter_seed, r[i].jitter_seed);
  }
  e.seed = 12;
  EXPECT_NE(make_realisations(e)[3].offset_fraction, r[3].offset_fraction);

  const Study s = read_study(write("s.toml", sweep + "[ensemble]\nrealisations = 8\nvary = [\"fiber_offset\"]\nseed = 11\n"));
  const std::vector<ResolvedVariant> runs = resolve_variants(s);
  const auto& f = *runs[4].resolved.workpiece.fibers;  // r3 of 20 m/s
  EXPECT_NEAR(f.offset[0], 1e-6 + r[2].offset_fraction[0] * 17e-6, 1e-15);
  EXPECT_NEAR(f.offset[1], r[2].offset_fraction[1] * 17e-6, 1e-15);
}

TEST_F(EnsembleFile, BadInputIsRefusedNamingTheKey) {
  EXPECT_NE(error_of(sweep + "[ensemble]\nrealisations = 1\nvary = [\"jitter\"]\n").find("bad.toml:6: ensemble.realisations"),
            std::string::npos);
  EXPECT_NE(error_of(sweep + "[ensemble]\nvary = [\"jitter\"]\n").find("ensemble.realisations: missing"), std::string::npos);
  EXPECT_NE(error_of(sweep + "[ensemble]\nrealisations = 2\nvary = [\"fibre_offset\"]\n")
                .find("ensemble.vary: unknown entry 'fibre_offset'"),
            std::string::npos);
  EXPECT_NE(error_of(sweep + "[ensemble]\nrealisations = 2\nvary = []\n").find("ensemble.vary: the list is empty"),
            std::string::npos);
  EXPECT_NE(error_of(sweep + "[ensemble]\nrealisations = 2\nvary = [\"jitter\"]\njitter = 0.4\n")
                .find("ensemble.jitter: expected a fraction of the spacing in [0, 0.3]"),
            std::string::npos);
  EXPECT_NE(error_of(sweep + "[ensemble]\nrealisations = 2\nvary = [\"jitter\"]\ncount = 3\n")
                .find("ensemble.count: unknown key"),
            std::string::npos);
  // What the case must have: fibres for fiber_offset, pores for pore_seed, room in the pitch.
  const std::string plain = "[study]\nbase = \"plain.toml\"\n[ensemble]\nrealisations = 2\n";
  EXPECT_NE(error_of(plain + "vary = [\"fiber_offset\"]\n", true)
                .find("variant 'base': ensemble.vary: 'fiber_offset' needs fibres"),
            std::string::npos);
  EXPECT_NE(error_of(plain + "vary = [\"pore_seed\"]\n", true).find("'pore_seed' needs pores"), std::string::npos);
  // 40 offsets on the 17 x 17 um torus of the pitch: some two are closer than the 2 um spacing.
  const std::string crowded = error_of(sweep + "[ensemble]\nrealisations = 40\nvary = [\"fiber_offset\"]\n", true);
  EXPECT_NE(crowded.find("ensemble.realisations: the fibre offsets of realisations"), std::string::npos) << crowded;
  EXPECT_NE(crowded.find("less than the spacing 2 um (40 realisations over the 17 um pitch)"), std::string::npos)
      << crowded;
  EXPECT_EQ(error_of(plain + "vary = [\"jitter\"]\n", true), "no error");
}

TEST_F(EnsembleFile, TheArchiveKeepsTheSummaryAndADecimatedHistoryWithItsPeak) {
  const Study s = read_study(write("s.toml", sweep));
  const std::vector<ResolvedVariant> runs = resolve_variants(s);
  const fs::path run = dir_ / "run";
  fs::create_directories(run);
  std::ofstream(run / "summary.json") << "{\"peak_fn_N\": 9.5}";
  std::ofstream(run / "case.toml") << "# the case\n";
  {
    std::ofstream f(run / "forces.csv");
    f << "time_s,fn_N,ft_N\n";
    for (int i = 0; i < 5000; ++i) f << i << "," << (i == 3333 ? 9.5 : 1.0) << ",0\n";  // the peak off the stride
  }
  EXPECT_FALSE(is_archived(dir_ / "archive", runs[0]));
  archive_run(dir_ / "archive", runs[0], run);
  EXPECT_TRUE(is_archived(dir_ / "archive", runs[0]));
  EXPECT_FALSE(is_archived(dir_ / "archive", runs[1]));  // another case: not this folder's record
  std::ifstream in(dir_ / "archive" / runs[0].variant.name / "forces.csv");
  std::string line, peak;
  std::getline(in, line);
  EXPECT_EQ(line, "time_s,fn_N,ft_N");
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    if (line.rfind("3333,", 0) == 0) peak = line;
  }
  EXPECT_LE(rows, archive_force_rows + 2);  // every 3rd of 5000, the peak and the last row
  EXPECT_GE(rows, archive_force_rows / 2);
  EXPECT_EQ(peak, "3333,9.5,0");
  // Two variants, two fingerprints; the same variant read again, the same one.
  EXPECT_NE(archive_key(runs[0]), archive_key(runs[1]));
  EXPECT_EQ(archive_key(runs[0]), archive_key(resolve_variants(s)[0]));
}

ResultRow row(const std::string& variant, int k, double peak, double mean_fn) {
  ResultRow r;
  r.name = variant + "_r" + std::to_string(k);
  r.ensemble_of = variant;
  r.realisation = k;
  r.peak_fn = peak;
  r.mean_fn = mean_fn;
  r.status = "done";
  return r;
}

TEST(EnsembleTable, MeansAndStudentIntervalsPerVariant) {
  // Variant a: peaks 1, 2, 3: mean 2, s = 1, half-width t(0.975, 2) s / sqrt 3 = 4.30265273 / 1.7320508 = 2.48414.
  // Variant b: peaks 5, 7 (mean 6, s = sqrt 2, half-width 12.7062047 * sqrt 2 / sqrt 2 = 12.7062047) and a failed
  // third realisation, which counts as planned but not as used.
  std::vector<ResultRow> rows{row("a", 1, 1.0, 0.5), row("a", 2, 2.0, 0.5), row("a", 3, 3.0, 0.5),
                              row("b", 1, 5.0, 1.0), row("b", 2, 7.0, 2.0)};
  ResultRow failed;
  failed.ensemble_of = "b";
  failed.realisation = 3;
  failed.status = "failed";
  rows.push_back(failed);
  const std::vector<EnsembleRow> e = summarise_ensembles(rows);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].variant, "a");
  EXPECT_EQ(e[0].realisations, 3);
  EXPECT_NEAR(*e[0].mean[0], 2.0, 1e-15);
  EXPECT_NEAR(*e[0].ci95[0], 2.48414, 1e-5);
  EXPECT_NEAR(*e[0].ci95[2], 0.0, 1e-15);  // equal means: a zero-width interval
  EXPECT_FALSE(e[0].mean[1]);              // no p95 in these rows
  EXPECT_EQ(e[1].realisations, 2);
  EXPECT_EQ(e[1].planned, 3);
  EXPECT_NEAR(*e[1].mean[0], 6.0, 1e-15);
  EXPECT_NEAR(*e[1].ci95[0], 12.7062047, 1e-6);
  const std::string csv = ensemble_csv({}, e);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "variant,speed_m_per_s,orientation,depth_of_cut_m,realisations,peak_fn_mean_N,peak_fn_ci95_N,"
            "p95_fn_mean_N,p95_fn_ci95_N,mean_fn_mean_N,mean_fn_ci95_N,mean_ft_mean_N,mean_ft_ci95_N,"
            "peak_fn_1mhz_mean_N,peak_fn_1mhz_ci95_N");
  EXPECT_NE(csv.find("\na,,,,3,2,"), std::string::npos);
}

}  // namespace
