#include "driver/stop_request.hpp"

#include <fmt/format.h>

#include <csignal>

namespace scribesph::driver {
namespace {

// Only async-signal-safe work in the handler: set a sig_atomic_t.
volatile std::sig_atomic_t stop_flag = 0;
volatile std::sig_atomic_t stop_signal_number = 0;

extern "C" void on_stop_signal(int signal) {
  stop_signal_number = signal;
  stop_flag = 1;
}

}  // namespace

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // interrupted write(2)s resume: a checkpoint in progress finishes
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // OpenMPI's mpirun passes SIGINT and SIGTERM on as SIGTERM with a SIGKILL a second later, but
  // forwards SIGUSR1 without a timer: the way to stop a large distributed run (docs/mpi.md, Stopping).
  sigaction(SIGUSR1, &action, nullptr);
}

bool stop_requested() { return stop_flag != 0; }
void request_stop() { stop_flag = 1; }
void clear_stop_request() {
  stop_flag = 0;
  stop_signal_number = 0;
}
int stop_signal() { return stop_signal_number; }

std::string StopRule::message(std::uint64_t steps, double time, const std::filesystem::path& checkpoint,
                              const std::filesystem::path& dir) {
  const int signal = stop_signal();
  return fmt::format(
      "{} at step {}, t = {:.6g} s; checkpoint written to {}; continue with: scribesph run --restart {}",
      signal == SIGINT    ? "interrupted (SIGINT)"
      : signal == SIGTERM ? "terminated (SIGTERM)"
      : signal == SIGUSR1 ? "stop requested (SIGUSR1)"
                          : "stopped",
      steps,
      time, checkpoint.string(), dir.string());
}

}  // namespace scribesph::driver
