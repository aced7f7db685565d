// `scribesph study STUDY.toml [--out DIR] [--jobs N] [--threads N] [--set key=value]... [--dry-run]
//  [--rerun] [--runner PROGRAM] [--no-plot]`
// Runs every variant of a study (docs/studies.md) and writes study.csv, study.md, regression.csv and
// the figures. Finished variants are skipped, so the same command resumes an interrupted study.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>

#include "app/command.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "study/plot_scripts.hpp"
#include "study/results.hpp"
#include "study/runner.hpp"
#include "study/study_file.hpp"

namespace scribesph::app {
namespace {
namespace fs = std::filesystem;

struct StudyArguments {
  std::string file;
  std::string out;
  std::vector<std::string> set;
  int jobs = 0;
  int threads = 0;
  bool dry_run = false;
  bool rerun = false;
  bool no_plot = false;
  bool quiet = false;
  std::string runner;
};

void write_figures(const fs::path& out, const study::StudyTable& table) {
  study::run_plot_script("plot_study.py", {(out / "study.csv").string(), "-o", (out / "study.png").string(), "--svg"},
                         out / "logs" / "plot_study.log");
  std::vector<std::string> args;
  std::vector<std::string> labels;
  for (const study::ResultRow& r : table.rows) {
    const fs::path forces = out / r.name / "forces.csv";
    if (r.status != "failed" && fs::exists(forces)) {
      args.push_back(forces.string());
      labels.push_back(r.name);
    }
  }
  if (args.empty()) return;
  args.insert(args.end(), {"-o", (out / "forces.png").string(), "--svg", "--labels"});
  args.insert(args.end(), labels.begin(), labels.end());
  study::run_plot_script("plot_forces.py", args, out / "logs" / "plot_forces.log");
}

void run_study(const StudyArguments& a) {
  study::Study s = study::read_study(a.file, a.set);
  if (!a.out.empty()) s.output = a.out;
  const std::vector<study::ResolvedVariant> variants = study::resolve_variants(s);
  if (a.dry_run) {
    std::printf("study '%s': %zu variants into %s\n", s.name.c_str(), variants.size(), s.output.c_str());
    for (const study::ResolvedVariant& v : variants) {
      const bool finished = study::is_finished(s.output / v.variant.name, v.variant);
      const bool resume = !finished && study::can_resume(s.output / v.variant.name, v);
      std::printf("%s  %s  %s", v.variant.name.c_str(), finished ? "finished" : resume ? "to resume" : "to run",
                  v.variant.base.c_str());
      for (const std::string& set : v.variant.set) std::printf(" --set %s", set.c_str());
      std::printf("\n");
    }
    return;
  }
  study::RunnerOptions options;
  options.program = a.runner;
  options.jobs = a.jobs > 0 ? a.jobs : s.jobs;
  options.threads = a.threads > 0 ? a.threads : s.threads;
  options.rerun = a.rerun;
  options.quiet = a.quiet;
  options.plot_runs = !a.no_plot;
  const std::vector<study::VariantResult> results = study::run_variants(variants, s.output, options);

  study::StudyTable table;
  table.columns = s.columns;
  std::size_t failed = 0;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    table.rows.push_back(study::make_row(variants[i], results[i]));
    if (results[i].status == study::VariantStatus::failed) ++failed;
  }
  table.regressions = study::regress_on_depth(table.columns, table.rows);
  io::write_file_atomically(s.output / "study.csv", study::study_csv(table));
  io::write_file_atomically(s.output / "regression.csv", study::regression_csv(table));
  io::write_file_atomically(s.output / "study.md", study::study_markdown(table, s.name, s.description));
  if (!a.no_plot) write_figures(s.output, table);
  std::fprintf(stderr, "scribesph study: %zu variants (%zu failed); results in %s\n", variants.size(), failed,
               (s.output / "study.md").c_str());
  if (failed > 0) {
    throw RunError(fmt::format("{} of {} variants failed; their logs are in {}; run the study again to "
                               "retry them", failed, variants.size(), (s.output / "logs").string()));
  }
}

void add_study(CLI::App& parent) {
  auto args = std::make_shared<StudyArguments>();
  CLI::App* cmd = parent.add_subcommand("study", "Run a parameter study: a base case and sweeps or variants");
  cmd->add_option("study", args->file, "Study file (TOML, docs/studies.md)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Output folder (overrides study.output)");
  cmd->add_option("--set", args->set, "Override a case key in every variant: section.key=value (repeatable)");
  cmd->add_option("--jobs", args->jobs, "Variants run at once (overrides study.jobs)")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", args->threads, "OpenMP threads per variant (overrides study.threads)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--dry-run", args->dry_run, "List the variants and whether each is finished; run nothing");
  cmd->add_flag("--rerun", args->rerun, "Run every variant again, also the finished ones");
  cmd->add_flag("--no-plot", args->no_plot, "Write the tables only, no figures (also no forces.png per run)");
  cmd->add_flag("--quiet", args->quiet, "No line per variant");
  cmd->add_option("--runner", args->runner,
                  "Program run as PROGRAM run CASE --out DIR --threads N --quiet --set ... (default: this "
                  "scribesph; a wrapper script can hand runs to a batch system)");
  cmd->callback([args] { run_study(*args); });
}

const bool registered = register_command({"study", 30, &add_study});

}  // namespace
}  // namespace scribesph::app
