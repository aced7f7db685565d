// The ensemble statistics against closed forms and printed tables: the incomplete beta where it is
// elementary, Student-t quantiles from the standard table (to the seven decimals printed there), the
// Cauchy and two-degree-of-freedom t, the F distribution with d1 = 2, and intervals, slope fits and
// equivalence tests worked by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "analysis/statistics.hpp"

namespace {
using scribesph::analysis::describe;
using scribesph::analysis::f_cdf;
using scribesph::analysis::fit_line_with_interval;
using scribesph::analysis::mean_interval;
using scribesph::analysis::paired_difference;
using scribesph::analysis::paired_equivalence;
using scribesph::analysis::regularized_incomplete_beta;
using scribesph::analysis::student_t_cdf;
using scribesph::analysis::student_t_quantile;

constexpr double kTable = 5e-8;  // half a unit in the seventh decimal of the printed tables
constexpr double kInf = std::numeric_limits<double>::infinity();

// The t distribution with two degrees of freedom: F(t) = 1/2 + t / (2 sqrt(2 + t²)).
double t2_cdf(double t) { return 0.5 + t / (2.0 * std::sqrt(2.0 + t * t)); }

TEST(Statistics, DescribeMeanAndSampleDeviation) {
  // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, squared deviations 9 + 1 + 1 + 1 + 0 + 0 + 4 + 16 = 32.
  const std::vector<double> v{2, 4, 4, 4, 5, 5, 7, 9};
  const auto s = describe(v);
  EXPECT_EQ(s.n, 8);
  EXPECT_NEAR(s.mean, 5.0, 1e-15);
  EXPECT_NEAR(s.sd, std::sqrt(32.0 / 7.0), 1e-15);
  EXPECT_EQ(describe(std::vector<double>{}).n, 0);
  const auto one = describe(std::vector<double>{3.5});
  EXPECT_EQ(one.mean, 3.5);
  EXPECT_EQ(one.sd, 0.0);
  const auto equal = describe(std::vector<double>{0.1, 0.1, 0.1});
  EXPECT_EQ(equal.mean, 0.1);  // exactly: the sums are taken about the first value
  EXPECT_EQ(equal.sd, 0.0);
}

TEST(Statistics, IncompleteBetaElementaryCases) {
  for (const double x : {0.0, 1e-8, 0.1, 0.37, 0.5, 0.83, 0.999, 1.0}) {
    EXPECT_NEAR(regularized_incomplete_beta(1.0, 1.0, x), x, 1e-15) << x;
    for (const double a : {0.3, 2.5, 7.0, 40.0}) {
      const double xa = std::pow(x, a), tail = -std::expm1(a * std::log1p(-x));  // 1 - (1 - x)^a
      EXPECT_NEAR(regularized_incomplete_beta(a, 1.0, x), xa, 1e-12 * xa + 1e-300) << a << " " << x;
      EXPECT_NEAR(regularized_incomplete_beta(1.0, a, x), tail, 1e-12 * tail + 1e-300) << a << " " << x;
    }
    // The arcsine law: I_x(1/2, 1/2) = (2 / pi) asin(sqrt(x)).
    const double arcsine = 2.0 / std::numbers::pi * std::asin(std::sqrt(x));
    EXPECT_NEAR(regularized_incomplete_beta(0.5, 0.5, x), arcsine, 1e-12 * arcsine + 1e-300) << x;
  }
  for (const double a : {0.5, 1.0, 3.7, 50.0, 1e4, 1e6}) {
    EXPECT_NEAR(regularized_incomplete_beta(a, a, 0.5), 0.5, 1e-12) << a;
  }
  EXPECT_EQ(regularized_incomplete_beta(2.0, 3.0, 0.0), 0.0);
  EXPECT_EQ(regularized_incomplete_beta(2.0, 3.0, 1.0), 1.0);
}

TEST(Statistics, IncompleteBetaSymmetryAndDomain) {
  // I_x(a, b) = 1 - I_(1-x)(b, a), on both sides of the continued fraction's switch-over.
  for (const double x : {0.05, 0.3, 0.6, 0.95}) {
    const double forward = regularized_incomplete_beta(2.5, 8.0, x);
    EXPECT_NEAR(forward, 1.0 - regularized_incomplete_beta(8.0, 2.5, 1.0 - x), 1e-14) << x;
  }
  EXPECT_TRUE(std::isnan(regularized_incomplete_beta(0.0, 1.0, 0.5)));
  EXPECT_TRUE(std::isnan(regularized_incomplete_beta(1.0, -1.0, 0.5)));
  EXPECT_TRUE(std::isnan(regularized_incomplete_beta(1.0, 1.0, 1.5)));
}

TEST(Statistics, StudentTQuantilesFromTheTable) {
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.7062047, kTable);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.3026527, kTable);
  EXPECT_NEAR(student_t_quantile(0.975, 3), 3.1824463, kTable);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.7764451, kTable);
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.2621572, kTable);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.0422725, kTable);
  EXPECT_NEAR(student_t_quantile(0.95, 9), 1.8331129, kTable);
  EXPECT_NEAR(student_t_quantile(0.95, 2), 2.9199856, kTable);
  // Large dof: z + (z³ + z) / (4 dof) (A&S 26.7.5, next term ~3e-12 here), z = 1.959963984540054.
  const double z = 1.959963984540054;
  EXPECT_NEAR(student_t_quantile(0.975, 1e6), z + (z * z * z + z) / 4e6, 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, kInf), z, 1e-14);
  EXPECT_NEAR(student_t_cdf(z, kInf), 0.975, 1e-15);
}

TEST(Statistics, StudentTClosedFormsAndSymmetry) {
  for (const double t : {-50.0, -3.0, -0.4, 0.0, 0.7, 2.0, 12.7062047, 1e6}) {
    // One degree of freedom is the Cauchy distribution; two have the elementary form above.
    EXPECT_NEAR(student_t_cdf(t, 1), 0.5 + std::atan(t) / std::numbers::pi, 1e-14) << t;
    EXPECT_NEAR(student_t_cdf(t, 2), t2_cdf(t), 1e-14) << t;
  }
  EXPECT_NEAR(student_t_cdf(12.7062047, 1), 0.975, 1e-9);
  for (const double dof : {0.5, 1.0, 2.0, 3.5, 30.0, 1e3, 1e6}) {
    EXPECT_EQ(student_t_cdf(0.0, dof), 0.5) << dof;
    EXPECT_EQ(student_t_quantile(0.5, dof), 0.0) << dof;
    for (const double p : {1e-12, 1e-4, 0.025, 0.3, 0.6, 0.9, 0.995}) {
      const double t = student_t_quantile(p, dof);
      EXPECT_NEAR(student_t_cdf(t, dof), p, 1e-12 * std::min(p, 1.0 - p) + 2e-16) << dof << " " << p;
      // 1 - p is rounded; compare the quantiles of a complementary pair that is exact.
      const double upper = 1.0 - p, lower = 1.0 - upper;
      EXPECT_NEAR(student_t_quantile(upper, dof), -student_t_quantile(lower, dof), 1e-12 * std::abs(t))
          << dof << " " << p;
    }
  }
  EXPECT_EQ(student_t_quantile(0.0, 5), -kInf);
  EXPECT_EQ(student_t_quantile(1.0, 5), kInf);
  EXPECT_TRUE(std::isnan(student_t_quantile(1.5, 5)));
  EXPECT_TRUE(std::isnan(student_t_cdf(1.0, 0.0)));
}

TEST(Statistics, FDistribution) {
  EXPECT_NEAR(f_cdf(4.1028, 2, 10), 0.95, 1e-4);  // the table's F_0.95(2, 10) = 4.10
  for (const double d2 : {1.0, 3.0, 10.0, 47.5}) {
    for (const double f : {0.01, 0.5, 1.0, 4.1028, 30.0}) {
      // d1 = 2: F(f) = 1 - (1 + 2 f / d2)^(-d2 / 2).
      EXPECT_NEAR(f_cdf(f, 2, d2), 1.0 - std::pow(1.0 + 2.0 * f / d2, -0.5 * d2), 1e-14) << d2 << " " << f;
    }
  }
  // The median of F(d, d) is 1; and F(1, dof) is T(dof)²: F(t²) = 2 T(t) - 1 = 1 - 2 T(-t).
  for (const double d : {0.7, 4.0, 25.0}) EXPECT_NEAR(f_cdf(1.0, d, d), 0.5, 1e-14) << d;
  EXPECT_NEAR(f_cdf(1.5 * 1.5, 1, 2), 1.0 - 2.0 * t2_cdf(-1.5), 1e-14);
  EXPECT_EQ(f_cdf(0.0, 3, 4), 0.0);
  EXPECT_EQ(f_cdf(-1.0, 3, 4), 0.0);
  EXPECT_EQ(f_cdf(kInf, 3, 4), 1.0);
}

TEST(Statistics, MeanIntervalOfFiveValues) {
  // 1..5: mean 3, s² = (4 + 1 + 0 + 1 + 4) / 4 = 2.5, half-width t(0.975, 4) sqrt(2.5) / sqrt(5) = 1.9632.
  const auto ci = mean_interval(std::vector<double>{1, 2, 3, 4, 5});
  ASSERT_TRUE(ci);
  EXPECT_EQ(ci->n, 5);
  EXPECT_NEAR(ci->estimate, 3.0, 1e-15);
  EXPECT_NEAR(ci->half_width(), 2.7764451 * std::sqrt(2.5) / std::sqrt(5.0), 1e-7);
  EXPECT_NEAR(ci->low + ci->high, 6.0, 1e-14);
  // 90 %: t(0.95, 4) = 2.1318468.
  const auto ci90 = mean_interval(std::vector<double>{1, 2, 3, 4, 5}, 0.90);
  ASSERT_TRUE(ci90);
  EXPECT_NEAR(ci90->half_width(), 2.1318468 * std::sqrt(0.5), 1e-7);
}

TEST(Statistics, MeanIntervalDegenerateInputs) {
  EXPECT_FALSE(mean_interval(std::vector<double>{}));
  EXPECT_FALSE(mean_interval(std::vector<double>{4.0}));
  EXPECT_FALSE(mean_interval(std::vector<double>{1.0, std::nan(""), 2.0}));
  EXPECT_FALSE(mean_interval(std::vector<double>{1.0, kInf}));
  EXPECT_FALSE(mean_interval(std::vector<double>{1.0, 2.0}, 1.0));
  EXPECT_FALSE(mean_interval(std::vector<double>{1.0, 2.0}, 0.0));
  const auto flat = mean_interval(std::vector<double>{2.5, 2.5, 2.5});
  ASSERT_TRUE(flat);
  EXPECT_EQ(flat->low, 2.5);
  EXPECT_EQ(flat->high, 2.5);
}

TEST(Statistics, PairedDifferenceByHand) {
  // d = b - a = 1, 2, 0, 2: mean 5/4; deviations -1/4, 3/4, -5/4, 3/4, squares sum 11/4, s² = 11/12;
  // half-width t(0.975, 3) sqrt(11/12) / 2.
  const std::vector<double> a{10, 12, 9, 11}, b{11, 14, 9, 13};
  const auto ci = paired_difference(a, b);
  ASSERT_TRUE(ci);
  EXPECT_EQ(ci->n, 4);
  EXPECT_NEAR(ci->estimate, 1.25, 1e-15);
  EXPECT_NEAR(ci->half_width(), 3.1824463 * std::sqrt(11.0 / 12.0) / 2.0, 1e-7);
  EXPECT_FALSE(paired_difference(a, std::vector<double>{1, 2, 3}));
  EXPECT_FALSE(paired_difference(std::vector<double>{1}, std::vector<double>{2}));
}

// x = 1, 1, 2, 2, 3, 3; y = 1.0, 1.2, 2.1, 1.9, 3.2, 2.8.
//   mean x = 2, mean y = 12.2 / 6; Sxx = 4; Sxy = Σ (x - 2) y = -(1.0 + 1.2) + (3.2 + 2.8) = 3.8;
//   slope = 0.95, intercept = 12.2 / 6 - 1.9 = 2/15; fitted 65/60, 122/60, 179/60.
//   Residuals (in 1/60): -5, 7, 4, -8, 13, -11: SS_res = 444 / 3600 = 37/300.
//   se = sqrt(SS_res / 4 / Sxx) = sqrt(37/4800); half-width t(0.975, 4) se.
//   Group means 1.1, 2.0, 3.0: SS_pe = 0.02 + 0.02 + 0.08 = 0.12; SS_lof = 37/300 - 0.12 = 1/300.
//   c = 3, n = 6: F = (1/300 / 1) / (0.12 / 3) = 1/12 on (1, 3) dof. F(1, 3) = T(3)², so
//   p = P(|T_3| > sqrt(1/12)); with T_3's cdf 1/2 + (θ + sin θ cos θ) / π, θ = atan(t / sqrt 3),
//   here tan θ = 1/6 and sin θ cos θ = tan θ / (1 + tan² θ) = 6/37: p = 1 - (2/π)(atan(1/6) + 6/37).
TEST(Statistics, SlopeIntervalAndLackOfFitByHand) {
  const std::vector<double> x{1, 1, 2, 2, 3, 3}, y{1.0, 1.2, 2.1, 1.9, 3.2, 2.8};
  const auto s = fit_line_with_interval(x, y);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->fit.slope, 0.95, 1e-14);
  EXPECT_NEAR(s->fit.intercept, 2.0 / 15.0, 1e-14);
  const double half = 2.7764451 * std::sqrt(37.0 / 4800.0);
  EXPECT_NEAR(s->slope_low, 0.95 - half, 1e-7);
  EXPECT_NEAR(s->slope_high, 0.95 + half, 1e-7);
  EXPECT_EQ(s->distinct_x, 3);
  ASSERT_TRUE(s->lack_of_fit_p);
  EXPECT_NEAR(*s->lack_of_fit_p, 1.0 - 2.0 / std::numbers::pi * (std::atan(1.0 / 6.0) + 6.0 / 37.0), 1e-12);
}

TEST(Statistics, ExactLineHasZeroWidthAndNoLackOfFit) {
  // 0.1 x + 0.3 is not exact in binary: the residuals are rounding, and count as zero.
  const std::vector<double> x{0, 1, 2, 3, 4}, y{0.3, 0.4, 0.5, 0.6, 0.7};
  const auto s = fit_line_with_interval(x, y);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->fit.slope, 0.1, 1e-15);
  EXPECT_EQ(s->slope_low, s->fit.slope);
  EXPECT_EQ(s->slope_high, s->fit.slope);
  EXPECT_FALSE(s->lack_of_fit_p);  // no replicates
  EXPECT_EQ(s->distinct_x, 5);
  // Replicated and exact: no pure error and no lack of fit, so nothing speaks against the line.
  const std::vector<double> xr{1, 1, 2, 2, 3, 3}, yr{2.1, 2.1, 4.1, 4.1, 6.1, 6.1};
  const auto r = fit_line_with_interval(xr, yr);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->slope_low, r->slope_high);
  ASSERT_TRUE(r->lack_of_fit_p);
  EXPECT_EQ(*r->lack_of_fit_p, 1.0);
}

// y = x² ± 0.01 at x = 1..4, two replicates each: group means 1, 4, 9, 16 exactly.
//   mean x = 2.5, Sxx = 10, Sxy = 2 (-1.5 - 2 + 4.5 + 24) = 50: slope 5, intercept 7.5 - 12.5 = -5;
//   fitted 0, 5, 10, 15, group misfits 1, -1, -1, 1: SS_lof = 2 * 4 = 8. SS_pe = 8 * 0.0001 = 0.0008.
//   c = 4, n = 8: F = (8 / 2) / (0.0008 / 4) = 20000 on (2, 4) dof; with d1 = 2 the upper tail is
//   (1 + 2 F / 4)^(-2) = 1 / 10001².
TEST(Statistics, QuadraticWithReplicatesFailsLackOfFit) {
  const std::vector<double> x{1, 1, 2, 2, 3, 3, 4, 4}, y{0.99, 1.01, 3.99, 4.01, 8.99, 9.01, 15.99, 16.01};
  const auto s = fit_line_with_interval(x, y);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->fit.slope, 5.0, 1e-13);
  EXPECT_EQ(s->distinct_x, 4);
  ASSERT_TRUE(s->lack_of_fit_p);
  EXPECT_NEAR(*s->lack_of_fit_p, 1.0 / (10001.0 * 10001.0), 1e-6 / (10001.0 * 10001.0));
  // The same line without pure error left to compare against: certainly not a line.
  const std::vector<double> exact{1, 1, 4, 4, 9, 9, 16, 16};
  const auto e = fit_line_with_interval(x, exact);
  ASSERT_TRUE(e && e->lack_of_fit_p);
  EXPECT_EQ(*e->lack_of_fit_p, 0.0);
}

TEST(Statistics, SlopeFitDegenerateInputs) {
  EXPECT_FALSE(fit_line_with_interval(std::vector<double>{1, 2}, std::vector<double>{1, 2}));
  EXPECT_FALSE(fit_line_with_interval(std::vector<double>{1, 2, 3}, std::vector<double>{1, 2}));
  EXPECT_FALSE(fit_line_with_interval(std::vector<double>{2, 2, 2}, std::vector<double>{1, 2, 3}));
  EXPECT_FALSE(fit_line_with_interval(std::vector<double>{1, 2, 3}, std::vector<double>{1, kInf, 3}));
  // Replicates at only two distinct x: the lack-of-fit test has no degrees of freedom.
  const auto two = fit_line_with_interval(std::vector<double>{1, 1, 2, 2}, std::vector<double>{1, 2, 3, 5});
  ASSERT_TRUE(two);
  EXPECT_EQ(two->distinct_x, 2);
  EXPECT_FALSE(two->lack_of_fit_p);
}

TEST(Statistics, EquivalenceClearCases) {
  const std::vector<double> a{10.0, 10.5, 9.8, 10.2, 10.1};
  const std::vector<double> close{10.01, 10.48, 9.815, 10.2, 10.095}, shifted{11.0, 11.7, 10.7, 11.3, 11.1};
  const auto same = paired_equivalence(a, close, 0.5);
  ASSERT_TRUE(same);
  EXPECT_TRUE(same->equivalent);
  EXPECT_LT(same->p, 1e-6);
  EXPECT_EQ(same->margin, 0.5);
  const auto moved = paired_equivalence(a, shifted, 0.5);  // mean difference 1.04 > 0.5
  ASSERT_TRUE(moved);
  EXPECT_FALSE(moved->equivalent);
  EXPECT_GT(moved->p, 0.99);
  EXPECT_GT(moved->difference.low, 0.5);
}

// d = 0, 1, 2 (n = 3, dof 2): mean 1, s = 1, se = 1 / sqrt 3. Margin 2:
//   H0 mean >= 2: t = (1 - 2) sqrt 3 = -sqrt 3, p = F2(-sqrt 3) = 1/2 - sqrt 3 / (2 sqrt 5) = 0.1127;
//   H0 mean <= -2: t = 3 sqrt 3, p = 1/2 - 3 sqrt 3 / (2 sqrt 29) = 0.0175. p = 0.1127.
//   alpha = 0.05: the 90 % interval 1 ± 2.9199856 / sqrt 3 reaches 2.686 > 2, not equivalent.
//   alpha = 0.15: t(0.85, 2) = 0.7 sqrt(2 / 0.51) (from F2), interval top 1.800 < 2, equivalent.
TEST(Statistics, EquivalenceBorderlineByHand) {
  const std::vector<double> a{5, 5, 5}, b{5, 6, 7};
  const double p_upper = 0.5 - std::sqrt(3.0) / (2.0 * std::sqrt(5.0));
  const auto strict = paired_equivalence(a, b, 2.0, 0.05);
  ASSERT_TRUE(strict);
  EXPECT_NEAR(strict->p, p_upper, 1e-13);
  EXPECT_FALSE(strict->equivalent);
  EXPECT_NEAR(strict->difference.high, 1.0 + 2.9199856 / std::sqrt(3.0), 1e-7);
  const auto loose = paired_equivalence(a, b, 2.0, 0.15);
  ASSERT_TRUE(loose);
  EXPECT_NEAR(loose->p, p_upper, 1e-13);
  EXPECT_TRUE(loose->equivalent);
  EXPECT_NEAR(loose->difference.high, 1.0 + 0.7 * std::sqrt(2.0 / 0.51) / std::sqrt(3.0), 1e-12);
}

TEST(Statistics, EquivalenceWithoutScatterAndDegenerateInputs) {
  // b - a = 0.25 exactly in every pair: sd = 0, so the verdict is |0.25| < margin, with p 0 or 1.
  const std::vector<double> a{1, 2, 3}, b{1.25, 2.25, 3.25};
  const auto inside = paired_equivalence(a, b, 0.5);
  ASSERT_TRUE(inside);
  EXPECT_TRUE(inside->equivalent);
  EXPECT_EQ(inside->p, 0.0);
  const auto edge = paired_equivalence(a, b, 0.25);
  ASSERT_TRUE(edge);
  EXPECT_FALSE(edge->equivalent);
  EXPECT_EQ(edge->p, 1.0);
  EXPECT_FALSE(paired_equivalence(a, b, 0.0));
  EXPECT_FALSE(paired_equivalence(a, b, -1.0));
  EXPECT_FALSE(paired_equivalence(a, b, 0.5, 0.5));
  EXPECT_FALSE(paired_equivalence(a, std::vector<double>{1, 2}, 0.5));
  EXPECT_FALSE(paired_equivalence(std::vector<double>{1}, std::vector<double>{2}, 0.5));
}

}  // namespace
