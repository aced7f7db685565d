// `scribesph study STUDY.toml [--out DIR] [--jobs N] [--threads N] [--set key=value]... [--dry-run]
//  [--rerun] [--runner PROGRAM] [--no-plot] [--trends [--margin F]]`
// Runs every variant of a study (docs/studies.md) and writes study.csv, study.md, regression.csv,
// with [ensemble] ensemble.csv, and the figures. Finished variants are skipped, so the same command
// resumes an interrupted study. --trends runs nothing: it reads a finished study's runs and writes
// trends.md and trends.csv (study/trends.hpp).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>

#include "app/command.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "study/archive.hpp"
#include "study/ensemble_table.hpp"
#include "study/plot_scripts.hpp"
#include "study/results.hpp"
#include "study/runner.hpp"
#include "study/study_file.hpp"
#include "study/trends.hpp"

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
  bool trends = false;
  double margin = 0.0;  // 0: [trends] margin
  std::string runner;
};

void write_figures(const fs::path& out, const study::StudyTable& table, bool ensemble, const fs::path& measured) {
  std::vector<std::string> study_args{(out / (ensemble ? "ensemble.csv" : "study.csv")).string(), "-o",
                                      (out / "study.png").string(), "--svg"};
  if (!measured.empty()) study_args.insert(study_args.end(), {"--measured", measured.string()});
  study::run_plot_script("plot_study.py", study_args, out / "logs" / "plot_study.log");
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

// The rows of a finished study's runs, read from their folders; RunError naming the runs that are
// not finished (a trend on a partial study would pair what is there and hide what is missing).
std::vector<study::ResultRow> finished_rows(const study::Study& s, const std::vector<study::ResolvedVariant>& variants) {
  std::vector<study::ResultRow> rows;
  std::vector<std::string> missing;
  for (const study::ResolvedVariant& v : variants) {
    study::VariantResult r;
    r.name = v.variant.name;
    r.directory = s.output / v.variant.name;
    if (study::is_finished(r.directory, v.variant)) {
      r.status = study::VariantStatus::skipped;
      r.summary = study::read_summary(r.directory);
    } else if (!s.archive.empty() && study::is_archived(s.archive, v)) {
      r.status = study::VariantStatus::skipped;
      r.summary = study::read_summary(s.archive / v.variant.name);
    } else {
      missing.push_back(v.variant.name);
    }
    rows.push_back(study::make_row(v, r));
  }
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 8; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 8) list += fmt::format(" and {} more", missing.size() - 8);
    throw RunError(fmt::format("--trends needs a finished study: {} of {} runs in {} are not finished ({}); run "
                               "`scribesph study {}` first",
                               missing.size(), variants.size(), s.output.string(), list, s.source));
  }
  return rows;
}

void write_trends(const study::Study& s, const std::vector<study::ResolvedVariant>& variants, double margin_option) {
  const double margin = margin_option > 0.0 ? margin_option : s.trends.margin;
  const std::vector<study::Trend> trends = study::evaluate_trends(s, finished_rows(s, variants), margin);
  fs::create_directories(s.output);  // a study read from its archive alone has no output folder yet
  io::write_file_atomically(s.output / "trends.csv", study::trends_csv(trends));
  io::write_file_atomically(s.output / "trends.md", study::trends_markdown(trends, s.name, margin));
  std::fprintf(stderr, "scribesph study: %zu trend verdicts in %s\n", trends.size(), (s.output / "trends.md").c_str());
}

void run_study(const StudyArguments& a) {
  study::Study s = study::read_study(a.file, a.set);
  if (!a.out.empty()) s.output = a.out;
  const std::vector<study::ResolvedVariant> variants = study::resolve_variants(s);
  if (a.trends) {
    write_trends(s, variants, a.margin);
    return;
  }
  if (a.dry_run) {
    std::printf("study '%s': %zu variants into %s\n", s.name.c_str(), variants.size(), s.output.c_str());
    for (const study::ResolvedVariant& v : variants) {
      const bool finished = study::is_finished(s.output / v.variant.name, v.variant);
      const bool archived = !finished && !s.archive.empty() && study::is_archived(s.archive, v);
      const bool resume = !finished && !archived && study::can_resume(s.output / v.variant.name, v);
      std::printf("%s  %s  %s", v.variant.name.c_str(),
                  finished ? "finished" : archived ? "archived" : resume ? "to resume" : "to run", v.variant.base.c_str());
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
  options.archive = s.archive;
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
  std::string markdown = study::study_markdown(table, s.name, s.description);
  if (s.ensemble) {
    const std::vector<study::EnsembleRow> ensembles = study::summarise_ensembles(table.rows);
    io::write_file_atomically(s.output / "ensemble.csv", study::ensemble_csv(table.columns, ensembles));
    markdown += study::ensemble_markdown(table.columns, ensembles);
  }
  io::write_file_atomically(s.output / "study.md", markdown);
  if (!a.no_plot) write_figures(s.output, table, s.ensemble.has_value(), s.measured);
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
  cmd->add_flag("--trends", args->trends,
               "Run nothing: write trends.md and trends.csv, the verdicts on the finished study's trends");
  cmd->add_option("--margin", args->margin,
                  "Equivalence margin of --trends, a fraction of the reference mean (default [trends] margin, 0.1)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->callback([args] { run_study(*args); });
}

const bool registered = register_command({"study", 30, &add_study});

}  // namespace
}  // namespace scribesph::app
