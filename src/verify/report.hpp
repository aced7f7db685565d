#pragma once
// Running a selection of the verification problems and reporting them: the table on the terminal,
// verify.json and verify.md (`scribesph verify`, src/app/cmd_verify.cpp).
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "verify/problems.hpp"

namespace scribesph::verify {

struct ProblemOutcome {
  std::string name;
  std::string title;
  std::vector<Check> checks;
  double wall_seconds = 0.0;
  bool pass = false;
};

struct Report {
  std::vector<ProblemOutcome> outcomes;
  bool quick = false;
  int threads = 1;
  double wall_seconds = 0.0;
  std::string command;  // as typed, for the record

  bool pass() const;
  std::size_t checks() const;
  std::size_t failed_checks() const;
};

// The problems named in `only` (a name, or a family prefix: "momentum" selects momentum_free and
// momentum_grain), in the table's order; all of them when `only` is empty. Throws InputError for a
// name that selects nothing, listing the valid ones.
std::vector<const Problem*> select_problems(const std::vector<std::string>& only);

struct RunSettings {
  bool quick = false;
  // Test-only: a problem's within-tolerances and below-bounds multiplied by a factor (0 makes it
  // fail), so that the failure path of `scribesph verify` can be tested.
  std::map<std::string, double> tolerance_scale;
  // Called after each problem (progress on the terminal).
  std::function<void(const ProblemOutcome&)> on_done;
};

// Runs the problems one after the other with the current OpenMP thread count.
Report run_problems(const std::vector<const Problem*>& selection, const RunSettings& settings);

// Fixed-width text: problem, check, measured, expected, tolerance, unit, result; and a last line.
std::string format_table(const Report& report);
nlohmann::json report_json(const Report& report);
std::string report_markdown(const Report& report);

// How the table writes a check's numbers ("not measured" for NaN; "< 1e-13" for a bound).
std::string format_measured(const Check& c);
std::string format_expected(const Check& c);
std::string format_tolerance(const Check& c);

}  // namespace scribesph::verify
