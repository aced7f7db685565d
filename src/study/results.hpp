#pragma once
// The study's tables: one row per variant (study.csv, study.md) and, when the study varies the depth
// of cut, a straight line F_n = slope d_c + intercept for each group of the other varied values
// (regression.csv and a section of study.md), as in the paper's Fig. 5.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "analysis/linear_fit.hpp"
#include "study/runner.hpp"

namespace scribesph::study {

struct ResultRow {
  std::string name;
  std::vector<std::string> values;      // per column
  std::optional<double> speed;          // m/s (from the resolved case's [tool])
  std::string orientation;              // fibre orientation, "" without fibres
  std::optional<double> depth_of_cut;   // m
  std::optional<double> peak_fn, mean_fn, peak_ft, mean_ft, p95_fn, peak_fn_1mhz;  // N
  std::vector<std::size_t> level;       // per Study::axes (Variant::level)
  std::string ensemble_of;              // the variant a realisation belongs to ("" without [ensemble])
  int realisation = 0;                  // k from 1, 0 without [ensemble]
  std::optional<double> wall_seconds;
  std::optional<double> particles;
  std::string status;
};

// The force figures that ensembles and trends report, in the order of ensemble.csv's columns.
struct Quantity {
  std::string_view name;   // "peak_fn": the column prefix
  std::string_view label;  // "peak F_n": in tables
  std::optional<double> ResultRow::*member;
};
inline constexpr std::array<Quantity, 5> quantities{{{"peak_fn", "peak F_n", &ResultRow::peak_fn},
                                                    {"p95_fn", "p95 F_n", &ResultRow::p95_fn},
                                                    {"mean_fn", "mean F_n", &ResultRow::mean_fn},
                                                    {"mean_ft", "mean F_t", &ResultRow::mean_ft},
                                                    {"peak_fn_1mhz", "peak F_n at 1 MHz", &ResultRow::peak_fn_1mhz}}};

struct GroupRegression {
  std::string group;           // "tool.speed=20 m/s, orientation=normal": what the rows share
  std::optional<double> speed;
  std::string orientation;
  analysis::LinearFit fit;     // slope N/m, intercept N
};

struct StudyTable {
  std::vector<std::string> columns;
  std::vector<ResultRow> rows;
  std::vector<GroupRegression> regressions;  // empty unless the depth of cut varies
};

// The key whose values are the regression's x.
inline constexpr std::string_view depth_key = "tool.depth_of_cut";

ResultRow make_row(const ResolvedVariant& variant, const VariantResult& result);

// Groups rows by every column other than the depth of cut (and by speed and orientation), and fits
// peak F_n against d_c in each group with two or more distinct depths and a peak for every row.
std::vector<GroupRegression> regress_on_depth(const std::vector<std::string>& columns,
                                              const std::vector<ResultRow>& rows);

// The study's CSV tables' cells (study.csv, ensemble.csv, trends.csv): a number in its shortest
// round-trip form, empty when there is none; a text with no commas ("[1, 0, 0]" -> "[1; 0; 0]").
std::string cell(const std::optional<double>& v);
std::string csv_safe(std::string s);

std::string study_csv(const StudyTable& table);
std::string regression_csv(const StudyTable& table);
std::string study_markdown(const StudyTable& table, const std::string& title, const std::string& description);

}  // namespace scribesph::study
