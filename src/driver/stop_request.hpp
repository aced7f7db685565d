#pragma once
// A request to stop a run cleanly: SIGINT (Ctrl-C), SIGTERM (a batch system's time limit) or SIGUSR1
// (what mpirun forwards to every rank; docs/mpi.md) sets a
// flag that the time loop checks between steps; the run then writes a checkpoint and exits with a
// message saying how to continue. A second signal while the checkpoint is written is not lost but
// does not interrupt the write either (the handlers stay installed, the flag is simply set again).
// StopRule is a run's test for a stop between steps: a signal, or the step limit of
// RunOptions::stop_after_steps; and the message the run then stops with.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace scribesph::driver {

// Installs the handlers for SIGINT, SIGTERM and SIGUSR1 (idempotent). The command line calls it before a run.
void install_stop_handlers();
// True once a stop has been requested (by a signal or request_stop()).
bool stop_requested();
// Sets or clears the flag from the program itself (tests, a step limit).
void request_stop();
void clear_stop_request();
// The signal that asked for the stop (0 when none or when requested from the program).
int stop_signal();

class StopRule {
 public:
  explicit StopRule(std::optional<std::uint64_t> after_steps) : after_steps_(after_steps) {}
  // True when the run should stop now, having made `steps` steps in total.
  bool due(std::uint64_t steps) const { return stop_requested() || (after_steps_ && steps >= *after_steps_); }
  // The RunInterrupted message of a stop at `steps` and `time` after the checkpoint `checkpoint`
  // of the run in `dir`: why it stopped and how to continue.
  static std::string message(std::uint64_t steps, double time, const std::filesystem::path& checkpoint,
                             const std::filesystem::path& dir);

 private:
  std::optional<std::uint64_t> after_steps_;
};

}  // namespace scribesph::driver
