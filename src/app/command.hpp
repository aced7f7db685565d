#pragma once
// Sub-commands of `scribesph`. Each lives in its own file (cmd_*.cpp) and registers itself:
//   const bool registered = scribesph::app::register_command({"material", 20, &add_material});
// `add` attaches the sub-command to the CLI11 app and sets its callback.
#include <stdexcept>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace scribesph::app {

struct Command {
  std::string name;
  int order = 0;                  // position in --help
  void (*add)(CLI::App& parent);  // creates the sub-command and its callback
};

bool register_command(Command command);
std::vector<Command> commands();  // sorted by order

// Exit codes shared by every command.
inline constexpr int exit_ok = 0;
inline constexpr int exit_checks_failed = 1;  // verify: a check failed (its report is written)
inline constexpr int exit_usage = 2;          // bad command line or bad input: nothing was written
inline constexpr int exit_run_failed = 3;     // the run stopped (blow-up, I/O); last good state kept
inline constexpr int exit_interrupted = 4;    // stopped by a signal after writing a checkpoint

// A command that ran to its end and wrote its report, whose outcome is a failure (`verify` with a
// failing check): main prints the message and exits with exit_checks_failed.
class ChecksFailed : public std::runtime_error {
 public:
  explicit ChecksFailed(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace scribesph::app
