#pragma once
// `scribesph study STUDY --trends` (docs/studies.md, "Trends"): a verdict on each trend the study's
// axes allow, for each force figure (results.hpp, `quantities`), in each group of runs that share the
// values of every other axis. Realisation k of one level is paired with realisation k of another
// (common random numbers, study/ensemble.hpp).
//
//   difference   an axis's neighbouring values a -> b (in the file's order): the paired mean
//                difference y_b - y_a with its two-sided 95 % Student-t interval; "holds" when the
//                interval lies wholly on the expected side (b larger, or smaller for an axis listed in
//                [trends] decreasing), "reversed" when wholly on the other, else "undecided"
//   linear       a numeric axis with three or more values: the least-squares slope over every run,
//                its 95 % interval, R², and where the realisations replicate each value the
//                lack-of-fit F test: "holds" (the slope's interval on the expected side, no lack of
//                fit at 5 %), "holds, not linear", "reversed", "undecided"
//   equivalence  an axis listed in [trends] insensitive: each value against the first by two one-sided
//                tests on the paired differences at 5 % against ± margin × |mean of the first|:
//                "equivalent" when the 90 % interval lies inside the margin, else "not shown"
#include <optional>
#include <string>
#include <vector>

#include "study/results.hpp"
#include "study/study_file.hpp"

namespace scribesph::study {

enum class TrendKind { difference, linear, equivalence };
std::string_view trend_kind_name(TrendKind k);

struct Trend {
  TrendKind kind = TrendKind::difference;
  std::string axis;
  std::string group;        // the other axes' values ("" when the study has one axis)
  std::string quantity;     // Quantity::name
  std::string from, to;     // the values compared (linear: the first and last)
  int n = 0;                // pairs (difference, equivalence) or runs (linear)
  std::optional<double> estimate, low, high;  // mean difference (N) or slope (N per SI unit of the axis)
  std::optional<double> r_squared, lack_of_fit_p;  // linear
  std::optional<double> margin, p;                 // equivalence: the margin (N) and the TOST p-value
  std::string verdict;
};

// The trends of a finished study's rows (one per run, Variant::level set). `margin` is the
// equivalence margin as a fraction of the reference mean (TrendSettings::margin or --margin).
std::vector<Trend> evaluate_trends(const Study& study, const std::vector<ResultRow>& rows, double margin);

std::string trends_csv(const std::vector<Trend>& trends);
std::string trends_markdown(const std::vector<Trend>& trends, const std::string& title, double margin);

}  // namespace scribesph::study
