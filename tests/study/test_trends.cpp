// Trend verdicts (study/trends.hpp) on synthetic rows whose statistics are worked out by hand:
// paired differences, a linear axis with replicates, equivalence, and the groups of other axes.
#include <gtest/gtest.h>

#include <cmath>

#include "study/trends.hpp"

namespace {
using namespace scribesph::study;

ResultRow run(std::vector<std::size_t> level, int k, double peak) {
  ResultRow r;
  r.level = std::move(level);
  r.realisation = k;
  r.peak_fn = peak;
  r.status = "done";
  return r;
}

std::vector<Trend> of(const std::vector<Trend>& all, const std::string& quantity) {
  std::vector<Trend> out;
  for (const Trend& t : all) {
    if (t.quantity == quantity) out.push_back(t);
  }
  return out;
}

TEST(Trends, PairedDifferenceHoldsReversesOrIsUndecided) {
  Study s;
  s.axes = {{"tool.speed", {"20 m/s", "40 m/s"}}};
  // Pairs (1.0, 1.5), (1.2, 1.6), (0.9, 1.5): d = 0.5, 0.4, 0.6, mean 0.5, s = 0.1,
  // half-width t(0.975, 2) 0.1 / sqrt 3 = 0.248414: [0.251586, 0.748414] > 0: holds.
  std::vector<ResultRow> rows{run({0}, 1, 1.0), run({0}, 2, 1.2), run({0}, 3, 0.9),
                              run({1}, 1, 1.5), run({1}, 2, 1.6), run({1}, 3, 1.5)};
  std::vector<Trend> t = of(evaluate_trends(s, rows, 0.1), "peak_fn");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].kind, TrendKind::difference);
  EXPECT_EQ(t[0].from, "20 m/s");
  EXPECT_EQ(t[0].to, "40 m/s");
  EXPECT_EQ(t[0].n, 3);
  EXPECT_NEAR(*t[0].estimate, 0.5, 1e-12);
  EXPECT_NEAR(*t[0].low, 0.251586, 1e-6);
  EXPECT_NEAR(*t[0].high, 0.748414, 1e-6);
  EXPECT_EQ(t[0].verdict, "holds");
  // Expected to fall: the same interval is a reversal.
  s.trends.decreasing = {"tool.speed"};
  EXPECT_EQ(of(evaluate_trends(s, rows, 0.1), "peak_fn")[0].verdict, "reversed");
  s.trends.decreasing.clear();
  // d = 0.5, -0.4, 0.6: the interval straddles zero.
  rows[4].peak_fn = 0.8;
  EXPECT_EQ(of(evaluate_trends(s, rows, 0.1), "peak_fn")[0].verdict, "undecided");
  // Without the pairing (realisation 3 of 40 m/s failed) two pairs remain.
  rows[5].status = "failed";
  EXPECT_EQ(of(evaluate_trends(s, rows, 0.1), "peak_fn")[0].n, 2);
}

TEST(Trends, OneRunPerValueIsUndecided) {
  Study s;
  s.axes = {{"workpiece.fibers.orientation", {"transversal", "normal"}}};
  const std::vector<Trend> t = of(evaluate_trends(s, {run({0}, 0, 1.0), run({1}, 0, 2.0)}, 0.1), "peak_fn");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].n, 1);
  EXPECT_NEAR(*t[0].estimate, 1.0, 1e-15);
  EXPECT_FALSE(t[0].low);
  EXPECT_EQ(t[0].verdict, "undecided");
}

TEST(Trends, NumericAxisWithThreeValuesIsALineWithItsIntervalAndLackOfFit) {
  Study s;
  s.axes = {{"tool.depth_of_cut", {"5 um", "10 um", "15 um"}}};
  // x = 5, 10, 15 um twice; y = 1.0, 1.2 / 2.1, 1.9 / 3.2, 2.8: Sxx = 2 (5 um)^2 2, Sxy = 3.8 (5 um),
  // slope 0.95 per 5 um = 1.9e5 N/m. Group means 1.1, 2.0, 3.0 against the line 1.0833, 2.0333,
  // 2.9833: SS_lof = 0.003333 (1 dof), SS_pe = 0.12 (3 dof), F = 0.083: no lack of fit.
  std::vector<ResultRow> rows{run({0}, 1, 1.0), run({0}, 2, 1.2), run({1}, 1, 2.1),
                              run({1}, 2, 1.9), run({2}, 1, 3.2), run({2}, 2, 2.8)};
  const std::vector<Trend> t = of(evaluate_trends(s, rows, 0.1), "peak_fn");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].kind, TrendKind::linear);
  EXPECT_EQ(t[0].n, 6);
  EXPECT_NEAR(*t[0].estimate, 1.9e5, 1e-6);
  EXPECT_LT(*t[0].low, 1.9e5);
  EXPECT_GT(*t[0].low, 0.0);
  ASSERT_TRUE(t[0].lack_of_fit_p);
  EXPECT_GT(*t[0].lack_of_fit_p, 0.05);
  EXPECT_EQ(t[0].verdict, "holds");
  // A bend that the replicates resolve: group means 1, 3, 3.2 (each +-0.05): slope 1.1 per 5 um with
  // the interval [0.37, 1.83] (SS_res 1.095, 4 dof), SS_lof 1.08 against SS_pe 0.015: F = 216.
  std::vector<ResultRow> bent{run({0}, 1, 0.95), run({0}, 2, 1.05), run({1}, 1, 2.95),
                              run({1}, 2, 3.05), run({2}, 1, 3.15), run({2}, 2, 3.25)};
  EXPECT_EQ(of(evaluate_trends(s, bent, 0.1), "peak_fn")[0].verdict, "holds, not linear");
}

TEST(Trends, InsensitiveAxisIsTestedForEquivalenceAgainstTheFirstValue) {
  Study s;
  s.axes = {{"workpiece.spacing", {"2 um", "1.5 um", "1 um"}}};
  s.trends.insensitive = {"workpiece.spacing"};
  // Reference mean 1.0 -> margin 0.1 N. 1.5 um: d = 0.01, -0.01, 0.02 (mean 0.00667, s 0.01528, 90 %
  // half-width t(0.95, 2) s / sqrt 3 = 2.919986 * 0.008819 = 0.02575): inside +-0.1: equivalent.
  // 1 um: d = 0.15, 0.2, 0.12: outside: not shown.
  std::vector<ResultRow> rows{run({0}, 1, 1.0),  run({0}, 2, 0.95), run({0}, 3, 1.05),
                              run({1}, 1, 1.01), run({1}, 2, 0.94), run({1}, 3, 1.07),
                              run({2}, 1, 1.15), run({2}, 2, 1.15), run({2}, 3, 1.17)};
  const std::vector<Trend> t = of(evaluate_trends(s, rows, 0.1), "peak_fn");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].kind, TrendKind::equivalence);
  EXPECT_EQ(t[0].to, "1.5 um");
  EXPECT_NEAR(*t[0].margin, 0.1, 1e-12);
  EXPECT_NEAR(*t[0].estimate, 0.02 / 3.0, 1e-12);
  EXPECT_NEAR(*t[0].high - *t[0].estimate, 0.02575, 1e-4);
  EXPECT_EQ(t[0].verdict, "equivalent");
  EXPECT_EQ(t[1].to, "1 um");
  EXPECT_EQ(t[1].verdict, "not shown");
}

TEST(Trends, EachGroupOfTheOtherAxesHasItsOwnVerdict) {
  Study s;
  s.axes = {{"tool.speed", {"20 m/s", "40 m/s"}}, {"workpiece.fibers.orientation", {"transversal", "normal"}}};
  std::vector<ResultRow> rows;
  for (int k = 1; k <= 2; ++k) {
    const double e = 0.01 * k;
    rows.push_back(run({0, 0}, k, 1.0 + e));
    rows.push_back(run({0, 1}, k, 2.0 - e));
    rows.push_back(run({1, 0}, k, 1.5 + 2 * e));
    rows.push_back(run({1, 1}, k, 2.5));
  }
  const std::vector<Trend> t = of(evaluate_trends(s, rows, 0.1), "peak_fn");
  ASSERT_EQ(t.size(), 4u);  // speed in two orientation groups, orientation in two speed groups
  EXPECT_EQ(t[0].axis, "tool.speed");
  EXPECT_EQ(t[0].group, "workpiece.fibers.orientation=transversal");
  EXPECT_EQ(t[1].group, "workpiece.fibers.orientation=normal");
  EXPECT_EQ(t[2].axis, "workpiece.fibers.orientation");
  EXPECT_EQ(t[2].group, "tool.speed=20 m/s");
  for (const Trend& x : t) {
    EXPECT_EQ(x.n, 2);
    EXPECT_EQ(x.verdict, "holds") << x.axis << " " << x.group;
  }
  const std::string csv = trends_csv(t);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "kind,axis,group,quantity,from,to,n,estimate,ci_low,ci_high,r_squared,lack_of_fit_p,margin_N,p_value,verdict");
}

}  // namespace
