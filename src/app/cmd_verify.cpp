// `scribesph verify [--quick] [--out DIR] [--threads N] [--only NAME]...`: runs the verification
// problems (src/verify/problems.hpp) from the binary alone — every case is set up in code, nothing is
// read from the source tree — prints the table of checks, writes verify.json and verify.md into
// --out, and exits 0 only if every check passes (1 if one fails, 2 for a bad command line).
// docs/verify.md describes each problem.
#include <omp.h>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/command.hpp"
#include "build_info.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/json_writer.hpp"
#include "verify/report.hpp"

namespace scribesph::app {
namespace {
namespace fs = std::filesystem;

struct VerifyArguments {
  bool quick = false;
  std::string out = "results/verify";
  int threads = 0;
  std::vector<std::string> only;
  std::vector<std::string> scale_tolerance;  // test-only: NAME=FACTOR
};

std::map<std::string, double> parse_tolerance_scales(const std::vector<std::string>& items) {
  std::map<std::string, double> scales;
  for (const std::string& item : items) {
    const std::size_t eq = item.find('=');
    std::size_t used = 0;
    double factor = -1.0;
    if (eq != std::string::npos && eq > 0) {
      try {
        factor = std::stod(item.substr(eq + 1), &used);
      } catch (const std::exception&) {
        used = 0;
      }
    }
    if (eq == std::string::npos || eq == 0 || used == 0 || used != item.size() - eq - 1 || !(factor >= 0.0))
      throw InputError(fmt::format("--scale-tolerance: '{}': expected NAME=FACTOR with FACTOR >= 0", item));
    const std::string name = item.substr(0, eq);
    bool known = false;
    for (const verify::Problem& p : verify::problems()) known = known || p.name == name;
    if (!known) throw InputError(fmt::format("--scale-tolerance: '{}': no such problem", name));
    scales[name] = factor;
  }
  return scales;
}

std::string command_line(const VerifyArguments& a) {
  std::string s =
      fmt::format("scribesph verify{} --threads {} --out {}", a.quick ? " --quick" : "", a.threads, a.out);
  for (const std::string& o : a.only) s += " --only " + o;
  for (const std::string& t : a.scale_tolerance) s += " --scale-tolerance " + t;
  return s;
}

void run_verify(VerifyArguments a) {
  const std::vector<const verify::Problem*> selection = verify::select_problems(a.only);
  verify::RunSettings settings;
  settings.quick = a.quick;
  settings.tolerance_scale = parse_tolerance_scales(a.scale_tolerance);
  if (a.threads == 0) a.threads = omp_get_num_procs() >= 2 ? 2 : 1;
  omp_set_num_threads(a.threads);
  settings.on_done = [](const verify::ProblemOutcome& o) {
    std::fprintf(stderr, "verify: %-17s %s (%.1f s)\n", o.name.c_str(), o.pass ? "pass" : "FAIL",
                 o.wall_seconds);
  };
  std::fprintf(stderr, "verify: %zu problems%s, %d thread%s; %s\n", selection.size(),
               a.quick ? " (quick)" : "", a.threads, a.threads == 1 ? "" : "s", build::version);

  verify::Report report = verify::run_problems(selection, settings);
  report.threads = a.threads;
  report.command = command_line(a);
  nlohmann::json json = verify::report_json(report);
  json["version"] = build::version;
  json["build_type"] = build::build_type;
  json["compiler"] = build::compiler;

  const fs::path out(a.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw RunError(fmt::format("--out: cannot create '{}': {}", out.string(), ec.message()));
  io::write_json(out / "verify.json", json);
  io::write_file_atomically(out / "verify.md", verify::report_markdown(report) +
                                                   fmt::format("\nscribesph {} ({}, {}).\n", build::version,
                                                               build::build_type, build::compiler));
  std::fputs(verify::format_table(report).c_str(), stdout);
  std::fflush(stdout);
  std::fprintf(stderr, "verify: report in %s and %s\n", (out / "verify.md").c_str(),
               (out / "verify.json").c_str());
  if (!report.pass()) {
    throw ChecksFailed(fmt::format("verify: {} of {} checks failed (see {})", report.failed_checks(),
                                   report.checks(), (out / "verify.md").string()));
  }
}

std::string problem_names() {
  std::string names;
  for (const verify::Problem& p : verify::problems()) names += (names.empty() ? "" : ", ") + p.name;
  return names;
}

void add_verify(CLI::App& parent) {
  auto args = std::make_shared<VerifyArguments>();
  CLI::App* cmd = parent.add_subcommand(
      "verify",
      "Check this build and machine: the verification problems against their closed forms (run it first)");
  cmd->footer(
      "Exit codes: 0 every check passed; 1 a check failed (the table, verify.json and verify.md are "
      "still written); 2 bad command line.");
  cmd->callback([args] { run_verify(*args); });
  cmd->add_flag("--quick", args->quick, "The coarser variants (under 2 minutes on two cores)");
  cmd->add_option("--out", args->out, "Folder for verify.json and verify.md")->capture_default_str();
  cmd->add_option("--threads", args->threads, "OpenMP threads (default: 2, or 1 on a single core)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option(
         "--only", args->only,
         "Run only this problem, or a family by prefix (repeatable, or comma-separated): " + problem_names())
      ->delimiter(',');
  // Test-only (tests/python/test_verify.py): multiplies a problem's tolerances by FACTOR, so that 0
  // makes it fail and the failure path can be tested. Hidden from --help.
  cmd->add_option("--scale-tolerance", args->scale_tolerance, "test only")->group("");
}

const bool registered = register_command({"verify", 16, &add_verify});

}  // namespace
}  // namespace scribesph::app
