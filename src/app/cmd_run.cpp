// `scribesph run [CASE.toml] [--out DIR] [--set key=value]... [--threads N] [--force] [--quiet] [--no-plot]
//  [--restart DIR-or-FILE] [--checkpoint-every MIN] [--stop-after-steps N]
//  [--frame-pieces]`
// No CASE runs the built-in demo.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>

#include "app/command.hpp"
#include "driver/continuation.hpp"
#include "driver/run_case.hpp"
#include "driver/stop_request.hpp"
#include "io/case_reader.hpp"
#include "parallel/agree.hpp"
#include "parallel/comm.hpp"

namespace scribesph::app {
namespace {

struct RunArguments {
  std::string case_file;
  std::string out;
  std::vector<std::string> set;
  int threads = 0;
  bool force = false;
  bool quiet = false;
  bool no_plot = false;
  std::string restart;
  std::string continue_from;
  double checkpoint_minutes = 30.0;
  std::optional<std::uint64_t> stop_after_steps;
  std::string device = "cpu";
  bool frame_pieces = false;
};

// The command's options, bound to args (which outlives the command: add_run's shared_ptr).
void add_run_options(CLI::App* cmd, RunArguments& args) {
  cmd->add_option("case", args.case_file, "Case file (TOML)")->check(CLI::ExistingFile);
  cmd->add_option("--out", args.out, "Output folder (overrides output.directory)");
  cmd->add_option("--set", args.set, "Override a case key: section.key=value (repeatable)");
  cmd->add_option("--threads", args.threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 4096));
  cmd->add_flag("--force", args.force,
                "Write into an output folder that already holds files, and run a model larger than the "
                "memory available");
  cmd->add_flag("--quiet", args.quiet, "No progress line");
  cmd->add_flag("--no-plot", args.no_plot, "Do not draw forces.png at the end");
  cmd->add_flag("--frame-pieces", args.frame_pieces,
                "Under mpirun: write each frame as one .vtu piece per rank and a .pvtu joining them, "
                "instead of gathering it to rank 0");
  cmd->add_option("--restart", args.restart,
                  "Continue the run of a checkpoint: its file, or the run's output folder (checkpoint.bin)");
  cmd->add_option("--continue-from", args.continue_from,
                  "Start from the end state of another run (its folder, with final_state.bin): another pass "
                  "of the grain on the workpiece it left; the case may differ in [tool], [run] and [output] "
                  "only (docs/grinding.md)")
      ->excludes("--restart");
  cmd->add_option("--checkpoint-every", args.checkpoint_minutes,
                  "Wall-clock minutes between checkpoints (default 30; 0: only output.checkpoint_interval "
                  "and on SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--stop-after-steps", args.stop_after_steps,
                  "Write a checkpoint and stop after this many steps in total (for batch jobs)");
  cmd->add_option("--device", args.device,
                  "Where the time loop runs: cpu (default), gpu (the CUDA backend, docs/gpu.md), or gpu-on-host "
                  "(the CUDA backend's code on the CPU: slow, to check it without a GPU)")
      ->check(CLI::IsMember({"cpu", "gpu", "gpu-on-host"}));
}

driver::RunOptions run_options(const RunArguments& args) {
  driver::RunOptions options;
  options.checkpoint_wall_seconds = 60.0 * args.checkpoint_minutes;
  options.stop_after_steps = args.stop_after_steps;
  options.output_directory = args.out;
  options.threads = args.threads;
  options.force = args.force;
  options.quiet = args.quiet;
  options.plot = !args.no_plot;
  options.frame_pieces = args.frame_pieces;
  options.continued_from = args.continue_from;
  options.device = args.device == "gpu"           ? driver::RunOptions::Device::gpu
                   : args.device == "gpu-on-host" ? driver::RunOptions::Device::gpu_on_host
                                                   : driver::RunOptions::Device::cpu;
  return options;
}

// The lines on stderr at the end of a run: why it ended early, the indentation's results, the
// run's size and speed, and the forces.
void report_run(const driver::RunSummary& s, bool plot) {
  if (s.grain_left) {
    const std::string text =
        s.indentation
            ? fmt::format("the indenter has lost contact while unloading, after {:.4g} um of travel", s.travel * 1e6)
            : fmt::format("the grain has left the workpiece after {:.4g} um of travel (no particle can meet it again)",
                          s.travel * 1e6);
    std::fprintf(stderr, "scribesph: %s; the run ends there\n", text.c_str());
  }
  if (s.indentation) {
    std::fprintf(stderr, "%s\n",
                 fmt::format("scribesph: indentation: max load {:.4g} N, max depth {:.4g} um, unloading stiffness {}; "
                             "summary.json and indentation.png",
                             s.max_load, s.max_depth * 1e6,
                             s.unloading_stiffness ? fmt::format("{:.4g} N/m", *s.unloading_stiffness)
                                                   : std::string("- (no unloading)"))
                     .c_str());
  }
  std::fprintf(stderr, "%s\n",
               fmt::format("scribesph: {} particles, {} steps, {:.3g} s simulated in {:.1f} s "
                           "({:.3g} particle-steps/s); results in {}",
                           s.particles, s.steps, s.simulated_time, s.wall_seconds,
                           s.particle_steps_per_second, s.output_directory.string())
                   .c_str());
  if (s.peak_fn) {
    const auto show = [](const std::optional<double>& v) { return v ? fmt::format("{:.4g} N", *v) : std::string("-"); };
    std::fprintf(stderr, "%s\n",
                 fmt::format("scribesph: peak F_n {}, mean F_n {} (second half of the travel), peak F_t {}, "
                             "mean F_t {}; forces in {}",
                             show(s.peak_fn), show(s.mean_fn), show(s.peak_ft), show(s.mean_ft),
                             (s.output_directory / "forces.csv").string())
                     .c_str());
    if (!s.plot_message.empty()) std::fprintf(stderr, "scribesph: no forces.png: %s\n", s.plot_message.c_str());
    else if (plot) std::fprintf(stderr, "scribesph: force plot %s\n", (s.output_directory / "forces.png").c_str());
  }
  if (s.debris.fast > 0) {
    std::fprintf(stderr, "%s\n",
                 fmt::format("scribesph: warning: {} particles end faster than {:.4g} m/s, the fastest at {:.4g} m/s: "
                             "debris thrown off faster than a fragment should be (summary.json debris, "
                             "docs/robustness.md)",
                             s.debris.fast, s.debris.speed_bound, s.debris.fastest)
                     .c_str());
  }
  if (s.coarse_damage.total_damaged() > 0) {
    std::uint64_t eroded = 0;
    for (const std::uint64_t n : s.coarse_damage.eroded) eroded += n;
    double most = 0.0;
    for (const double d : s.coarse_damage.max_damage) most = std::max(most, d);
    std::fprintf(stderr, "%s\n",
                 fmt::format("scribesph: warning: {} particles on the coarser levels of the graded block are damaged "
                             "({} eroded, the largest damage {:.3g}): the fine box is too small for the cut; widen "
                             "workpiece.grading.fine_min and fine_max, or the margin (summary.json "
                             "damage_outside_fine, docs/grading.md)",
                             s.coarse_damage.total_damaged(), eroded, most)
                     .c_str());
  }
  if (s.coarse_damage.total_damaged() == 0 && s.coarse_damage.damaged_at_fine_edge > 0) {
    std::fprintf(stderr, "%s\n",
                 fmt::format("scribesph: note: {} damaged fine particles border the coarse cubes of the graded "
                             "block: the damage reaches the edge of the fine box, beyond which the coarse cubes may "
                             "not damage as fine particles would; a wider fine box shows whether that changes the "
                             "forces (summary.json damage_outside_fine, docs/grading.md)",
                             s.coarse_damage.damaged_at_fine_edge)
                     .c_str());
  }
  if (!s.energy_valid) {
    std::fprintf(stderr, "scribesph: note: the energy account is no check of this run: %s (docs/stability.md)\n",
                 s.energy_invalid_reason.c_str());
  }
}

// Reads the case (or the checkpoint's), runs it, and reports on rank 0.
void run(const RunArguments& args) {
  std::optional<driver::RestartPoint> restart;
  std::optional<driver::Continuation> continuation;
  std::optional<setup::Case> c;
  const auto read = [&] {
    if (!args.restart.empty()) restart = driver::load_restart(args.restart, args.case_file, args.set);
    c = restart ? restart->c : io::load_case(args.case_file, args.set);
    if (!args.continue_from.empty()) continuation = driver::load_continuation(args.continue_from, *c, args.threads);
    else if (!restart) driver::check_not_continued(*c);
  };
  // Every process of a distributed run reads the files; an error on any is every process's.
  if (parallel::distributed()) parallel::agree(parallel::Comm::world(), read);
  else read();
  // Every rank of a distributed run takes part in the stop (docs/mpi.md, Stopping).
  driver::install_stop_handlers();
  driver::RunOptions options = run_options(args);
  if (continuation) options.continuation = continuation->record();
  const driver::RunSummary s =
      driver::run_case(*c, options, restart ? &*restart : nullptr, continuation ? &*continuation : nullptr);
  if (!parallel::Comm::world().root()) return;  // rank 0 reports a distributed run
  report_run(s, options.plot);
}

void add_run(CLI::App& parent) {
  auto args = std::make_shared<RunArguments>();
  CLI::App* cmd = parent.add_subcommand("run", "Run a case (no CASE: the built-in demo)");
  add_run_options(cmd, *args);
  cmd->callback([args] { run(*args); });
}

const bool registered = register_command({"run", 10, &add_run});

}  // namespace
}  // namespace scribesph::app
