#include "analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

namespace scribesph::analysis {

namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ln Γ(z) - [(z - 1/2) ln z - z + ln(2π)/2] for z >= 10: the Stirling series
// Σ B_2k / (2k (2k - 1) z^(2k-1)) (A&S 6.1.40); eight terms leave an error below 1e-17.
double stirling_remainder(double z) {
  static constexpr double coefficients[] = {1.0 / 12.0,    -1.0 / 360.0,      1.0 / 1260.0,
                                            -1.0 / 1680.0, 1.0 / 1188.0,      -691.0 / 360360.0,
                                            1.0 / 156.0,   -3617.0 / 122400.0};
  const double inv_z2 = 1.0 / (z * z);
  double sum = 0.0, power = 1.0 / z;
  for (const double c : coefficients) sum += c * power, power *= inv_z2;
  return sum;
}

constexpr double kStirlingFrom = 10.0;

// a ln x0 + b ln y0 - ln B(a, b) with x0 = a / (a + b), y0 = b / (a + b): the logarithm of
// x^a y^b / B(a, b) at its maximum. Written with Stirling's remainders where a or b is large, so that
// the huge ln Γ terms cancel on paper and not in floating point (the idea of DiDonato & Morris 1992,
// ACM TOMS 18, 360).
double log_peak_power_over_beta(double a, double b) {
  const double log_x0 = -std::log1p(b / a), log_y0 = -std::log1p(a / b);
  const bool a_large = a >= kStirlingFrom, b_large = b >= kStirlingFrom;
  if (a_large && b_large) {
    return 0.5 * (std::log(a) + std::log(b) - std::log(a + b) - std::log(2.0 * std::numbers::pi)) -
           stirling_remainder(a) - stirling_remainder(b) + stirling_remainder(a + b);
  }
  if (a_large || b_large) {
    const double big = a_large ? a : b, small = a_large ? b : a;
    const double log_big_share = a_large ? log_x0 : log_y0;
    return 0.5 * log_big_share + small * std::log(small) - small - std::lgamma(small) -
           stirling_remainder(big) + stirling_remainder(big + small);
  }
  return a * log_x0 + b * log_y0 - (std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b));
}

// a [δ - ln(1 + δ)] with 1 + δ = x / x0, which is >= 0: how far a ln x falls below its tangent at x0.
// For small δ the series δ²/2 - δ³/3 + ... avoids the cancellation of the direct form; far below x0
// (δ < -1/2, where x itself is the accurate one of x and 1 - x) the ratio x / x0 is used as it is.
double log_power_deficit(double a, double delta, double x, double x0) {
  if (std::abs(delta) >= 0.25) return a * (delta - (delta > -0.5 ? std::log1p(delta) : std::log(x / x0)));
  double sum = 0.0, power = delta * delta;
  for (int k = 2; k < 60; ++k, power *= -delta) {
    const double term = power / k;
    sum += term;
    if (std::abs(term) <= 1e-17 * sum) break;
  }
  return a * sum;
}

// x^a y^b / B(a, b), y = 1 - x supplied by the caller so that it carries its own digits. The distance
// from the peak, x - x0 = y0 - y, is taken from the smaller of x and y: the larger, near 1, has lost
// digits that x^a would multiply by a.
double beta_power_factor(double a, double b, double x, double y) {
  const double x0 = a / (a + b), y0 = b / (a + b);
  const double shift = x <= y ? x - x0 : y0 - y;
  return std::exp(log_peak_power_over_beta(a, b) - log_power_deficit(a, shift / x0, x, x0) -
                  log_power_deficit(b, -shift / y0, y, y0));
}

bool odd_beta_term(int j) { return j % 2 == 1; }

// 1 + d_(2m+1), given d = d_(2m+1). When d is near -1 the sum cancels; multiplied out with x = 1 - y it
// is [a (2m + 1 - b) + m (3m + 2 - b) + (a + m)(a + b + m) y] / ((a + 2m)(a + 2m + 1)), which uses the
// digits y has and x = 1 - y lost, but can cancel in its turn (small a, large b). Of the two, the one
// whose terms cancel least is used.
double one_plus_odd_beta_term(double a, double b, double m, double y, double d) {
  const double direct = 1.0 + d, direct_condition = (1.0 + std::abs(d)) / std::abs(direct);
  const double t1 = a * (2.0 * m + 1.0 - b), t2 = m * (3.0 * m + 2.0 - b), t3 = (a + m) * (a + b + m) * y;
  const double sum = t1 + t2 + t3;
  const double expanded_condition = (std::abs(t1) + std::abs(t2) + std::abs(t3)) / std::abs(sum);
  if (!(expanded_condition < direct_condition)) return direct;
  return sum / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
}

// The continued fraction of A&S 26.5.8, I_x(a, b) = x^a y^b / (a B(a, b)) / (1 + d1 / (1 + d2 / ...)),
// with d_(2m+1) = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)) and
// d_(2m) = m (b - m) x / ((a + 2m - 1)(a + 2m)). Returns the denominator 1 + d1 / (1 + ...),
// evaluated forwards by the modified Lentz method (Thompson & Barnett 1986, J. Comput. Phys. 64, 490).
// It converges quickly for x < (a + 1) / (a + b + 2), in O(sqrt(max(a, b))) terms.
//
// For a >> b the odd d_j are close to -1, and 1 + d_j / C with C near 1 would cancel to a few digits.
// So 1 + d_j is formed from y where that is better (above), and C - 1, D - 1 are carried alongside C and D:
// C_j = (1 + d_j) - d_j (C_(j-1) - 1) / C_(j-1), 1 / D_j = (1 + d_j) + d_j (D_(j-1) - 1).
double beta_continued_fraction(double a, double b, double x, double y) {
  constexpr double tiny = 1e-300;
  const int max_terms = 1000 + static_cast<int>(20.0 * std::sqrt(std::max(a, b)));
  double value = 1.0, c = 1.0, c_minus_1 = 0.0, d = 0.0, d_minus_1 = -1.0;
  int settled = 0;
  for (int j = 1; j <= 2 * max_terms; ++j) {
    const double m = static_cast<double>(j / 2);
    const double coefficient = odd_beta_term(j)
                                   ? -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0))
                                   : m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
    const double one_plus =
        odd_beta_term(j) ? one_plus_odd_beta_term(a, b, m, y, coefficient) : 1.0 + coefficient;
    const double c_next = one_plus - coefficient * c_minus_1 / c;
    c_minus_1 = coefficient / c, c = c_next;
    if (std::abs(c) < tiny) c = tiny, c_minus_1 = -1.0;
    const double d_inverse = one_plus + coefficient * d_minus_1;
    const double d_next = 1.0 / (std::abs(d_inverse) < tiny ? tiny : d_inverse);
    d_minus_1 = -coefficient * d * d_next, d = d_next;
    const double step = c * d;
    value *= step;
    // Odd and even steps shrink at different rates: stop only when a pair of them leaves value alone.
    settled = std::abs(step - 1.0) <= kEpsilon ? settled + 1 : 0;
    if (settled == 2) break;
  }
  return value;
}

// I_x(a, b) with y = 1 - x given separately (the t and F distributions compute both ends directly).
// Beyond the fraction's fast region the symmetry I_x(a, b) = 1 - I_y(b, a) (A&S 26.5.2) is used.
double beta_ratio(double a, double b, double x, double y) {
  if (x <= 0.0) return 0.0;
  if (y <= 0.0) return 1.0;
  const double factor = beta_power_factor(a, b, x, y);
  if (x < (a + 1.0) / (a + b + 2.0)) return std::min(1.0, factor / (a * beta_continued_fraction(a, b, x, y)));
  return std::max(0.0, 1.0 - factor / (b * beta_continued_fraction(b, a, y, x)));
}

// {s / (1 + s), 1 / (1 + s)} for a ratio s in [0, inf], given also as its reciprocal r = 1 / s (each
// computed by the caller so that neither overflows): no cancellation, and no inf / inf for huge s.
std::pair<double, double> split_unit(double s, double r) {
  if (s <= 1.0) return {s / (1.0 + s), 1.0 / (1.0 + s)};
  return {1.0 / (1.0 + r), r / (1.0 + r)};
}

// x = d1 f / (d1 f + d2) and 1 - x, the argument of the F distribution's incomplete beta (A&S 26.6.2).
std::pair<double, double> f_shares(double f, double d1, double d2) {
  return split_unit(d1 / d2 * f, d2 / d1 / f);
}

// P(T > t) for t >= 0: (1/2) I_x(dof/2, 1/2) with x = dof / (dof + t²) (A&S 26.5.27).
double student_t_upper_tail(double t, double dof) {
  if (std::isinf(dof)) return 0.5 * std::erfc(t / std::numbers::sqrt2);
  const double scaled = t / std::sqrt(dof);
  const auto [t2_share, dof_share] = split_unit(scaled * scaled, 1.0 / scaled / scaled);
  return 0.5 * beta_ratio(0.5 * dof, 0.5, dof_share, t2_share);
}

double student_t_density(double t, double dof) {
  if (std::isinf(dof)) return std::exp(-0.5 * t * t) / std::sqrt(2.0 * std::numbers::pi);
  const double log_beta = std::lgamma(0.5 * dof) + std::lgamma(0.5) - std::lgamma(0.5 * dof + 0.5);
  return std::exp(-0.5 * (dof + 1.0) * std::log1p(t * t / dof) - log_beta) / std::sqrt(dof);
}

// The t >= 0 with P(T > t) = tail, tail in (0, 1/2]: a bracket by doubling, then Newton's method
// kept inside the bracket (bisection where a step would leave it). The tail is convex in t, so Newton
// from the bracket's lower end approaches the root from below.
double student_t_upper_quantile(double tail, double dof) {
  double low = 0.0, high = 1.0;
  while (student_t_upper_tail(high, dof) > tail) {
    low = high, high *= 2.0;
    if (std::isinf(high)) return kInf;
  }
  double t = low;
  for (int iteration = 0; iteration < 300; ++iteration) {
    const double excess = student_t_upper_tail(t, dof) - tail;
    if (excess == 0.0) return t;
    (excess > 0.0 ? low : high) = t;
    double next = t + excess / student_t_density(t, dof);
    if (!(next > low && next < high)) next = 0.5 * (low + high);
    if (std::abs(next - t) <= 2.0 * kEpsilon * std::max(1.0, std::abs(t))) return next;
    t = next;
  }
  return t;
}

bool all_finite(std::span<const double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

// The two-sided Student-t critical value for `confidence` with `dof` degrees of freedom.
double two_sided_critical(double confidence, double dof) {
  return student_t_upper_quantile(0.5 * (1.0 - confidence), dof);
}

std::vector<double> differences(std::span<const double> a, std::span<const double> b) {
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = b[i] - a[i];
  return d;
}

}  // namespace

Sample describe(std::span<const double> values) {
  Sample s;
  s.n = static_cast<int>(values.size());
  if (values.empty()) return s;
  // Sums about the first value: an ensemble of equal results has exactly that mean and sd = 0.
  const double origin = values[0];
  double sum = 0.0;
  for (const double v : values) sum += v - origin;
  s.mean = origin + sum / static_cast<double>(values.size());
  if (values.size() < 2) return s;
  double squares = 0.0;
  for (const double v : values) squares += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(squares / static_cast<double>(values.size() - 1));
  return s;
}

double regularized_incomplete_beta(double a, double b, double x) {
  if (!(a > 0.0 && b > 0.0 && x >= 0.0 && x <= 1.0)) return kNaN;
  return beta_ratio(a, b, x, 1.0 - x);
}

double student_t_cdf(double t, double dof) {
  if (!(dof > 0.0) || std::isnan(t)) return kNaN;
  const double upper = student_t_upper_tail(std::abs(t), dof);
  return t >= 0.0 ? 1.0 - upper : upper;
}

double student_t_quantile(double p, double dof) {
  if (!(dof > 0.0) || !(p >= 0.0 && p <= 1.0)) return kNaN;
  if (p == 0.0 || p == 1.0) return p == 0.0 ? -kInf : kInf;
  if (p == 0.5) return 0.0;
  // Invert the smaller tail, so that p near 0 and p near 1 keep their digits alike.
  const double t = student_t_upper_quantile(p < 0.5 ? p : 1.0 - p, dof);
  return p < 0.5 ? -t : t;
}

double f_cdf(double f, double d1, double d2) {
  if (!(d1 > 0.0 && d2 > 0.0) || std::isnan(f)) return kNaN;
  if (f <= 0.0) return 0.0;
  // F(f) = I_x(d1/2, d2/2) with x = d1 f / (d1 f + d2) (A&S 26.6.2).
  const auto [x, y] = f_shares(f, d1, d2);
  return beta_ratio(0.5 * d1, 0.5 * d2, x, y);
}

std::optional<Interval> mean_interval(std::span<const double> values, double confidence) {
  if (values.size() < 2 || !all_finite(values) || !(confidence > 0.0 && confidence < 1.0)) {
    return std::nullopt;
  }
  const Sample s = describe(values);
  const double half = two_sided_critical(confidence, s.n - 1.0) * s.sd / std::sqrt(static_cast<double>(s.n));
  return Interval{s.mean, s.mean - half, s.mean + half, s.n};
}

std::optional<Interval> paired_difference(std::span<const double> a, std::span<const double> b,
                                          double confidence) {
  if (a.size() != b.size()) return std::nullopt;
  const std::vector<double> d = differences(a, b);
  return mean_interval(d, confidence);
}

namespace {

struct ReplicateSums {
  int distinct = 0;
  double pure_error = 0.0;   // Σ (y - ȳ_group)², the scatter of replicates about their group mean
  double lack_of_fit = 0.0;  // Σ n_group (ȳ_group - ŷ(x_group))²
};

// Groups the points by equal x. SS_lof is summed directly rather than as SS_res - SS_pe (the two are
// equal, the cross term vanishing within each group), so an exact fit does not leave rounding noise.
ReplicateSums replicate_sums(std::span<const double> x, std::span<const double> y, const LinearFit& fit) {
  std::vector<std::size_t> order(x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return x[i] < x[j]; });
  ReplicateSums sums;
  for (std::size_t begin = 0; begin < order.size();) {
    std::size_t end = begin;
    std::vector<double> group;
    while (end < order.size() && x[order[end]] == x[order[begin]]) group.push_back(y[order[end++]]);
    const Sample s = describe(group);
    const double misfit = s.mean - (fit.slope * x[order[begin]] + fit.intercept);
    sums.pure_error += s.sd * s.sd * (s.n - 1.0);
    sums.lack_of_fit += s.n * misfit * misfit;
    ++sums.distinct;
    begin = end;
  }
  return sums;
}

// Sums of squares below this are rounding of the data and the fitted line, not scatter: n squared
// residuals of a few ulps of the largest term of y = slope x + intercept.
double rounding_floor(std::span<const double> x, std::span<const double> y, const LinearFit& fit) {
  double largest = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    largest = std::max(largest, std::abs(y[i]) + std::abs(fit.slope * x[i]) + std::abs(fit.intercept));
  }
  const double ulps = 16.0 * kEpsilon * largest;
  return static_cast<double>(x.size()) * ulps * ulps;
}

// P(F > f) for the lack-of-fit statistic, as I_y(d2/2, d1/2) with y = d2 / (d1 f + d2): the upper tail
// directly, so that a small p keeps its digits.
double f_upper_tail(double f, double d1, double d2) {
  const auto [x, y] = f_shares(f, d1, d2);
  return beta_ratio(0.5 * d2, 0.5 * d1, y, x);
}

// The lack-of-fit F test (Draper & Smith, Applied Regression Analysis, 3rd ed., sec. 2.1):
// F = (SS_lof / (c - 2)) / (SS_pe / (n - c)) against F(c - 2, n - c). It needs c >= 3 distinct x and
// at least one replicate. Without scatter among the replicates the verdict is certain either way.
std::optional<double> lack_of_fit_test(const ReplicateSums& sums, int n, double floor) {
  const int c = sums.distinct;
  if (c < 3 || n <= c) return std::nullopt;
  const double pure_error = sums.pure_error <= floor ? 0.0 : sums.pure_error;
  const double lack_of_fit = sums.lack_of_fit <= floor ? 0.0 : sums.lack_of_fit;
  if (pure_error == 0.0) return lack_of_fit == 0.0 ? 1.0 : 0.0;
  const double d1 = c - 2.0, d2 = static_cast<double>(n - c);
  return f_upper_tail((lack_of_fit / d1) / (pure_error / d2), d1, d2);
}

}  // namespace

std::optional<SlopeFit> fit_line_with_interval(std::span<const double> x, std::span<const double> y,
                                               double confidence) {
  const std::size_t n = x.size();
  if (n < 3 || y.size() != n || !all_finite(x) || !all_finite(y) || !(confidence > 0.0 && confidence < 1.0)) {
    return std::nullopt;
  }
  const auto fit = fit_line(x, y);
  if (!fit) return std::nullopt;
  const double mean_x = describe(x).mean, floor = rounding_floor(x, y, *fit);
  double sxx = 0.0, ss_res = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - (fit->slope * x[i] + fit->intercept);
    sxx += (x[i] - mean_x) * (x[i] - mean_x), ss_res += r * r;
  }
  if (ss_res <= floor) ss_res = 0.0;
  const double dof = static_cast<double>(n) - 2.0;
  const double half = two_sided_critical(confidence, dof) * std::sqrt(ss_res / dof / sxx);
  SlopeFit result{*fit, fit->slope - half, fit->slope + half, 0, std::nullopt};
  const ReplicateSums sums = replicate_sums(x, y, *fit);
  result.distinct_x = sums.distinct;
  result.lack_of_fit_p = lack_of_fit_test(sums, static_cast<int>(n), floor);
  return result;
}

std::optional<Equivalence> paired_equivalence(std::span<const double> a, std::span<const double> b,
                                              double margin, double alpha) {
  if (a.size() != b.size() || !(margin > 0.0) || !(alpha > 0.0 && alpha < 0.5)) return std::nullopt;
  const std::vector<double> differences_b_a = differences(a, b);
  const auto difference = mean_interval(differences_b_a, 1.0 - 2.0 * alpha);
  if (!difference) return std::nullopt;
  Equivalence result;
  result.difference = *difference;
  result.margin = margin;
  result.equivalent = difference->low > -margin && difference->high < margin;
  const Sample d = describe(differences_b_a);
  const double se = d.sd / std::sqrt(static_cast<double>(d.n));
  if (se == 0.0) {
    result.p = result.equivalent ? 0.0 : 1.0;
    return result;
  }
  // H0: mean <= -margin is rejected for large (mean + margin) / se; H0: mean >= margin for small
  // (mean - margin) / se.
  const double dof = d.n - 1.0;
  const double p_low = student_t_cdf(-(d.mean + margin) / se, dof);
  const double p_high = student_t_cdf((d.mean - margin) / se, dof);
  result.p = std::max(p_low, p_high);
  return result;
}

}  // namespace scribesph::analysis
