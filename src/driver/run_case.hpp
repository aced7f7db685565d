#pragma once
// Runs a case from set-up to outputs: the one place where the solver meets the files. Data flows one
// way: Case -> setup::build_workpiece, setup::build_grain -> sph::Solver time loop -> io writers.
// run_case is the sequence of steps, each in its own file: the model built or restored
// (run_model), the output folder prepared (run_folder), the tables and frames (run_outputs), the
// checkpoints (run_checkpoints), stop requests (stop_request), the loop (time_loop) and the summary
// (run_summary).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "driver/continuation.hpp"
#include "driver/force_history.hpp"
#include "driver/groove.hpp"
#include "io/checkpoint.hpp"
#include "setup/case.hpp"

namespace scribesph::driver {

// A run to continue: the checkpoint and the case it was written for.
struct RestartPoint {
  std::filesystem::path file;  // the checkpoint; the run's outputs are in its folder
  io::Checkpoint checkpoint;
  setup::Case c;               // the checkpoint's case, with --set applied to run.* if any
};

// Reads the checkpoint at `dir_or_file` (a checkpoint file, or a run's output folder holding
// io::checkpoint_file_name) and the case it continues. `case_file`, when given, must resolve to the
// same case; `set_args` may change only run.end_time and run.travel (a run may be made longer; any
// other change would not continue the same run). InputError (exit code 2, nothing written) for a
// missing, corrupt or foreign checkpoint and for a case that does not match.
RestartPoint load_restart(const std::filesystem::path& dir_or_file, const std::filesystem::path& case_file,
                          const std::vector<std::string>& set_args);

struct RunOptions {
  std::filesystem::path output_directory;  // overrides case.output.directory when not empty
  int threads = 0;                         // 0: OpenMP's default
  bool force = false;                      // write into a non-empty output folder; skip the memory check
  bool quiet = false;                      // no progress line
  bool plot = true;                        // draw forces.png at the end (runs with a grain)
  // Checkpoints (io/checkpoint) go to <output>/checkpoint.bin: every output.checkpoint_interval of
  // simulated time if the case sets one, every checkpoint_wall_seconds of wall time (0: never), and
  // when a stop is requested (SIGINT/SIGTERM, driver/stop_request), after which the run throws
  // RunInterrupted saying how to continue.
  double checkpoint_wall_seconds = 1800.0;
  // Write a checkpoint and stop (RunInterrupted) once the solver has made this many steps in total:
  // splits a run into jobs of a fixed length (batch queues) and makes restarts testable.
  std::optional<std::uint64_t> stop_after_steps;
  // Where the time loop runs (`run --device`): the CPU solver, the CUDA backend (docs/gpu.md), or
  // the CUDA backend's code on the CPU's host executor (slow; a check of the backend without a GPU).
  enum class Device { cpu, gpu, gpu_on_host };
  Device device = Device::cpu;
  // A distributed run writes each frame as one .vtu piece per rank and a .pvtu joining them,
  // instead of gathering it to rank 0 (docs/mpi.md, Frames). No effect on a serial run.
  bool frame_pieces = false;
  // The run folder a continued pass starts from (`--continue-from`, for summary.json); empty else.
  std::filesystem::path continued_from;
  nlohmann::json continuation;  // Continuation::record() of a continued pass, for summary.json; null else
};

// The debris check of a run (docs/robustness.md): particles, eroded or not, faster than
// `speed_bound`, the bound a physical fragment should stay under, 2 (v_grain + 0.03 c_max): twice the
// grain's speed plus the particle velocity behind a plane wave of 3 % strain in the stiffest material
// (u = eps c; SiC's HEL is at 2.6 %), about 760 m/s for SiC at 20 m/s, not the wave speed.
struct DebrisFigures {
  double speed_bound = 0.0;      // m/s
  std::uint64_t fast = 0;        // particles faster than it
  double fastest = 0.0;          // m/s, the fastest particle's speed
};

// Damage outside the fine level of a graded block (docs/grading.md, "Damage stays fine"): per level
// from 1 (the first coarse one), the particles with damage D > 0 and the eroded ones at the end. A
// uniform block has no entries. Any count above zero means the fine box is too small for the cut.
struct CoarseDamage {
  std::vector<std::uint64_t> damaged, eroded;  // index l - 1 for level l
  // The largest damage D (0..1) of the level's particles, eroded ones included: whether a damaged
  // coarse level holds a crack (D near 1) or only the faint damage of passing waves (D << 1).
  std::vector<double> max_damage;
  // Damaged fine particles with a coarser particle in their neighbour list: the damage zone reaches
  // the edge of the fine level, where the coarse cubes (their stress smoothed over a larger h) may
  // not damage as fine particles would (docs/grading.md, "Damage stays fine").
  std::uint64_t damaged_at_fine_edge = 0;
  std::uint64_t total_damaged() const;
};

// What the end of a run is checked for, reduced over the processes: summary.json's debris and
// damage_outside_fine.
struct EndChecks {
  DebrisFigures debris;
  CoarseDamage coarse_damage;
  std::vector<GrooveBins> groove;  // driver/groove.hpp; empty without a grain
};

struct RunSummary {
  std::optional<GrooveFigures> groove;  // the means over the groove's stations (no grain: none)
  std::size_t particles = 0;
  std::uint64_t steps = 0;
  double simulated_time = 0.0;
  double wall_seconds = 0.0;
  double particle_steps_per_second = 0.0;
  std::filesystem::path output_directory;
  std::filesystem::path continued_from;  // the run a continued pass starts from (empty: none)
  nlohmann::json continuation;           // RunOptions::continuation
  // Runs with a grain (N): see driver/force_history.hpp for the definitions.
  // With several grains ([[tools]]) these are of the total force, over the first grain's travel.
  std::optional<double> peak_fn, mean_fn, peak_ft, mean_ft, p95_fn, peak_fn_1mhz;
  // With several grains, each grain's figures over its own travel, in the case's order (else empty).
  struct GrainFigures {
    ForceFigures forces;
    double travel = 0.0;             // m, at the end
    double contact_work = 0.0;       // J
    double peak_penetration = 0.0;   // m
  };
  std::vector<GrainFigures> grains;
  std::string plot_message;  // why there is no forces.png (empty when there is one or no grain)
  bool grain_left = false;   // the run ended because the grain can meet no particle again
  double travel = 0.0;       // m, the grain's travel at the end
  // Indentations (the path goes into the surface): the Oliver-Pharr figures of summary.json.
  bool indentation = false;
  double max_load = 0.0, max_depth = 0.0;         // N, m
  std::optional<double> unloading_stiffness;      // N/m, when the run unloaded
  // The debris check (RunModel::debris): particles faster than the bound at the end.
  DebrisFigures debris;
  CoarseDamage coarse_damage;
  // The energy account (summary.json energy_balance): whether it is a check for this case, and if
  // not why; its largest drift over the scale of the run's energy, and the largest energy the grain's
  // interface gave back (negative friction heat) over it.
  bool energy_valid = true;
  std::string energy_invalid_reason;
  double energy_relative_drift = 0.0;
  double energy_relative_interface_gain = 0.0;
};

// Runs `c` and writes its outputs. Throws InputError before writing anything when the input or the
// output folder is unusable (also: not enough free space for the first frames and checkpoints);
// RunError when the run blows up or an output cannot be written (after keeping the last good frame
// and checkpoint, which the message names); RunInterrupted after a checkpoint on a stop request.
// With `restart`, continues the run of the checkpoint bit for bit: its particles, solver, grain
// and outputs (the tables cut back to the checkpoint's rows, frames.pvd to its frames); `c` is then
// restart->c and options.output_directory must be empty or the checkpoint's folder. With
// `continuation` (load_continuation), starts from the end state of another run with this case's
// grain, run and outputs (docs/grinding.md), in a new output folder.
RunSummary run_case(const setup::Case& c, const RunOptions& options, RestartPoint* restart = nullptr,
                    Continuation* continuation = nullptr);

}  // namespace scribesph::driver
