#include "verify/report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/edit_distance.hpp"
#include "core/error.hpp"

namespace scribesph::verify {

bool Report::pass() const {
  for (const ProblemOutcome& o : outcomes)
    if (!o.pass) return false;
  return !outcomes.empty();
}

std::size_t Report::checks() const {
  std::size_t n = 0;
  for (const ProblemOutcome& o : outcomes) n += o.checks.size();
  return n;
}

std::size_t Report::failed_checks() const {
  std::size_t n = 0;
  for (const ProblemOutcome& o : outcomes)
    for (const Check& c : o.checks) n += c.pass ? 0 : 1;
  return n;
}

namespace {
bool selects(const std::string& pattern, const std::string& name) {
  return name == pattern || name.rfind(pattern + "_", 0) == 0;
}

std::string valid_names() {
  std::string s;
  for (const Problem& p : problems()) s += (s.empty() ? "" : ", ") + p.name;
  return s;
}
}  // namespace

std::vector<const Problem*> select_problems(const std::vector<std::string>& only) {
  for (const std::string& pattern : only) {
    bool found = false;
    for (const Problem& p : problems()) found = found || selects(pattern, p.name);
    if (found) continue;
    std::string nearest;
    std::size_t best = 3;  // suggest only close names
    for (const Problem& p : problems()) {
      const std::size_t d = edit_distance(pattern, p.name);
      if (d < best) {
        best = d;
        nearest = p.name;
      }
    }
    const std::string hint = nearest.empty() ? "" : fmt::format("did you mean '{}'? ", nearest);
    throw InputError(
        fmt::format("--only: '{}': no such problem ({}valid: {})", pattern, hint, valid_names()));
  }
  std::vector<const Problem*> selection;
  for (const Problem& p : problems()) {
    bool wanted = only.empty();
    for (const std::string& pattern : only) wanted = wanted || selects(pattern, p.name);
    if (wanted) selection.push_back(&p);
  }
  return selection;
}

namespace {

// The problem's checks, or, when it stops with an error (a run that blew up, a file that could not
// be written), one failed check that says so: the other problems still run and the report is written.
std::vector<Check> checks_of(const Problem& problem, bool quick) {
  try {
    return problem.run(quick);
  } catch (const std::exception& e) {
    return {within("ran to its end", std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, "",
                   fmt::format("stopped with an error: {}", e.what()))};
  }
}

}  // namespace

Report run_problems(const std::vector<const Problem*>& selection, const RunSettings& settings) {
  using clock = std::chrono::steady_clock;
  Report report;
  report.quick = settings.quick;
  const auto start = clock::now();
  for (const Problem* problem : selection) {
    const auto t0 = clock::now();
    ProblemOutcome o{problem->name, problem->title, checks_of(*problem, settings.quick), 0.0, false};
    o.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
    if (const auto scale = settings.tolerance_scale.find(problem->name);
        scale != settings.tolerance_scale.end()) {
      for (Check& c : o.checks) {
        if (c.comparison == Comparison::within) c.tolerance *= scale->second;
        if (c.comparison == Comparison::below) c.expected *= scale->second;
        c.evaluate();
      }
    }
    o.pass = all_pass(o.checks);
    if (settings.on_done) settings.on_done(o);
    report.outcomes.push_back(std::move(o));
  }
  report.wall_seconds = std::chrono::duration<double>(clock::now() - start).count();
  return report;
}

std::string format_measured(const Check& c) {
  return std::isnan(c.measured) ? "not measured" : fmt::format("{:.6g}", c.measured);
}

std::string format_expected(const Check& c) {
  switch (c.comparison) {
    case Comparison::below:
      return fmt::format("< {:.6g}", c.expected);
    case Comparison::above:
      return fmt::format("> {:.6g}", c.expected);
    case Comparison::within:
      break;
  }
  return fmt::format("{:.6g}", c.expected);
}

std::string format_tolerance(const Check& c) {
  return c.comparison == Comparison::within ? fmt::format("±{:.3g}", c.tolerance) : "-";
}

namespace {
const char* verdict(bool pass) { return pass ? "pass" : "FAIL"; }

// A Markdown table cell: "|" (as in |e|) escaped.
std::string cell(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

std::string summary_line(const Report& r) {
  const std::size_t failed = r.failed_checks();
  return fmt::format("{} checks in {} problems{}: {} ({:.1f} s, {} thread{})", r.checks(), r.outcomes.size(),
                     r.quick ? " (quick)" : "", failed == 0 ? "all pass" : fmt::format("{} FAILED", failed),
                     r.wall_seconds, r.threads, r.threads == 1 ? "" : "s");
}
}  // namespace

std::string format_table(const Report& r) {
  std::size_t width = 5;  // "check"
  for (const ProblemOutcome& o : r.outcomes)
    for (const Check& c : o.checks) width = std::max(width, c.quantity.size());
  const auto row = [&](const std::string& problem, const std::string& quantity, const std::string& measured,
                       const std::string& expected, const std::string& tolerance, const std::string& unit,
                       const std::string& result) {
    // "±" is two bytes and one column: pad the tolerance by what the terminal shows.
    const std::size_t shown = tolerance.rfind("±", 0) == 0 ? tolerance.size() - 1 : tolerance.size();
    return fmt::format("{:<17} {:<{}} {:>13} {:>13} {}{} {:<5} {}\n", problem, quantity, width, measured,
                       expected, std::string(shown < 10 ? 10 - shown : 0, ' '), tolerance, unit, result);
  };
  std::string out = row("problem", "check", "measured", "expected", "tolerance", "unit", "result");
  for (const ProblemOutcome& o : r.outcomes)
    for (const Check& c : o.checks)
      out += row(o.name, c.quantity, format_measured(c), format_expected(c), format_tolerance(c), c.unit,
                 verdict(c.pass));
  return out + "verify: " + summary_line(r) + "\n";
}

nlohmann::json report_json(const Report& r) {
  nlohmann::json problems_json = nlohmann::json::array();
  for (const ProblemOutcome& o : r.outcomes) {
    nlohmann::json checks = nlohmann::json::array();
    for (const Check& c : o.checks) {
      checks.push_back(
          {{"check", c.quantity},
           {"measured", c.measured},
           {"expected", c.expected},
           {"tolerance", c.comparison == Comparison::within ? nlohmann::json(c.tolerance) : nullptr},
           {"comparison", comparison_name(c.comparison)},
           {"unit", c.unit},
           {"pass", c.pass},
           {"note", c.note}});
    }
    problems_json.push_back({{"name", o.name},
                             {"title", o.title},
                             {"pass", o.pass},
                             {"wall_seconds", o.wall_seconds},
                             {"checks", checks}});
  }
  return {{"pass", r.pass()},
          {"quick", r.quick},
          {"threads", r.threads},
          {"wall_seconds", r.wall_seconds},
          {"command", r.command},
          {"checks", r.checks()},
          {"failed_checks", r.failed_checks()},
          {"problems", problems_json}};
}

std::string report_markdown(const Report& r) {
  std::string md = fmt::format("# scribesph verify{}\n\n", r.quick ? " --quick" : "");
  md += fmt::format("Command: `{}`\n\n", r.command);
  md += fmt::format("Result: **{}** — {}\n\n", r.pass() ? "pass" : "FAIL", summary_line(r));
  md += "| problem | check | measured | expected | tolerance | unit | result |\n";
  md += "|---|---|---|---|---|---|---|\n";
  for (const ProblemOutcome& o : r.outcomes)
    for (const Check& c : o.checks)
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", o.name, cell(c.quantity),
                        format_measured(c), format_expected(c), format_tolerance(c), c.unit, verdict(c.pass));
  md += "\n## Problems\n\n";
  for (const ProblemOutcome& o : r.outcomes) {
    md += fmt::format("- **{}** ({}, {:.1f} s): {}\n", o.name, verdict(o.pass), o.wall_seconds, o.title);
    for (const Check& c : o.checks)
      if (!c.note.empty()) md += fmt::format("  - {}: {}\n", c.quantity, c.note);
  }
  md += "\nThe closed forms, their sources and the tolerances: docs/verify.md in the scribesph sources.\n";
  return md;
}

}  // namespace scribesph::verify
