#pragma once
// Small-sample statistics for study ensembles: the mean of repeated runs with a Student-t confidence
// interval, paired differences between two variants run on the same seeds, the slope of a trend
// (peak F_n against depth of cut, say) with its interval and a lack-of-fit test where depths are
// repeated, and an equivalence verdict (two one-sided tests) for "this change does not move the
// result by more than a margin".
//
// The distributions are computed here rather than taken from a library: the Student-t and F
// distribution functions are both regularized incomplete beta functions (Abramowitz & Stegun 26.5.27
// and 26.6.2), evaluated by their continued fraction (A&S 26.5.8) with the modified Lentz method.
#include <optional>
#include <span>

#include "analysis/linear_fit.hpp"

namespace scribesph::analysis {

struct Sample {
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (divisor n - 1); 0 for n < 2
  int n = 0;
};

// Mean and sample standard deviation; all zero for an empty span.
Sample describe(std::span<const double> values);

// I_x(a, b) = B(x; a, b) / B(a, b) for a, b > 0 and x in [0, 1], to a relative accuracy of about
// 1e-12 (1e-15 typically). NaN outside that domain.
double regularized_incomplete_beta(double a, double b, double x);

// Student's t distribution with `dof` > 0 degrees of freedom (real; infinity gives the normal).
double student_t_cdf(double t, double dof);
// The t with student_t_cdf(t, dof) = p for p in (0, 1), to about 1e-10 or better; -inf / +inf at
// p = 0 / 1; NaN outside [0, 1] or for dof <= 0.
double student_t_quantile(double p, double dof);

// Fisher's F distribution with (d1, d2) degrees of freedom; 0 for f <= 0.
double f_cdf(double f, double d1, double d2);

struct Interval {
  double estimate = 0.0;
  double low = 0.0;
  double high = 0.0;
  int n = 0;
  double half_width() const { return 0.5 * (high - low); }
};

// Two-sided Student-t interval of the mean with n - 1 degrees of freedom: mean +- t sd / sqrt(n).
// Nothing for n < 2, a non-finite value, or confidence outside (0, 1). Zero width when sd = 0.
std::optional<Interval> mean_interval(std::span<const double> values, double confidence = 0.95);

// The interval of the mean of b[i] - a[i] (b's change against a, pair by pair). Nothing when the
// sizes differ, n < 2, or as mean_interval.
std::optional<Interval> paired_difference(std::span<const double> a, std::span<const double> b,
                                          double confidence = 0.95);

struct SlopeFit {
  LinearFit fit;
  double slope_low = 0.0;
  double slope_high = 0.0;
  int distinct_x = 0;
  // p-value of the lack-of-fit F test; only where some x is repeated (n > c) and c >= 3 distinct x.
  std::optional<double> lack_of_fit_p;
};

// The least-squares line over all points with the slope's two-sided interval, t(n - 2) degrees of
// freedom and se = sqrt(SS_res / (n - 2) / Sxx). Nothing for n < 3, a size mismatch, a non-finite
// value, confidence outside (0, 1), or when fit_line gives nothing (every x equal).
std::optional<SlopeFit> fit_line_with_interval(std::span<const double> x, std::span<const double> y,
                                               double confidence = 0.95);

struct Equivalence {
  Interval difference;  // the (1 - 2 alpha) interval of the mean of b - a
  double margin = 0.0;
  double p = 1.0;  // the larger of the two one-sided p-values
  bool equivalent = false;
};

// Two one-sided tests (Schuirmann 1987) of |mean(b - a)| < margin, margin > 0 in the data's units:
// equivalent when the (1 - 2 alpha) interval of the mean difference lies strictly inside
// (-margin, margin), which is p < alpha. Nothing when the sizes differ, n < 2, margin <= 0, alpha
// outside (0, 0.5) or a value is not finite.
std::optional<Equivalence> paired_equivalence(std::span<const double> a, std::span<const double> b,
                                              double margin, double alpha = 0.05);

}  // namespace scribesph::analysis
