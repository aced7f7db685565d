// scribesph: SPH simulation of single-grain diamond scribing of ceramics and ceramic composites.
// This file only wires the sub-commands (src/app/cmd_*.cpp) into one command line and maps errors to
// exit codes: 1 for failed verification checks, 2 for bad input (nothing written), 3 for a run that
// failed, 4 for an interrupted run.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <string>

#include "app/command.hpp"
#include "build_info.hpp"
#include "core/error.hpp"
#include "parallel/agree.hpp"
#include "parallel/comm.hpp"

namespace {

// Prints the one line of a failure and gives its exit code. In a run over several MPI processes
// (docs/mpi.md, Faults) an error every process threw alike (`shared`) is printed once, by rank 0;
// one thrown on a single process is printed there and ends every process (MPI_Abort), which
// would otherwise wait for it in a collective.
int fail(int code, const std::string& line, bool shared = false) {
  using namespace scribesph;
  const parallel::Comm& world = parallel::Comm::world();
  if (!parallel::distributed()) {
    std::fprintf(stderr, "%s\n", line.c_str());
    return code;
  }
  if (shared || parallel::error_is_shared()) {
    if (world.root()) std::fprintf(stderr, "%s\n", line.c_str());
    return code;
  }
  std::fprintf(stderr, "%s (MPI rank %d of %d)\n", line.c_str(), world.rank(), world.size());
  std::fflush(stderr);
  world.abort(code);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace scribesph;
  const parallel::Session mpi(argc, argv);
  CLI::App cli{"scribesph: SPH simulation of single-grain diamond scribing of brittle ceramics and "
               "ceramic composites (SiCf/SiC)",
               "scribesph"};
  cli.set_version_flag("--version", fmt::format("scribesph {} ({}, {})", build::version,
                                                build::build_type, build::compiler));
  cli.require_subcommand(1);
  for (const app::Command& c : app::commands()) c.add(cli);

  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line naming the problem and where the usage is: every bad input gives one line, which
    // scripts can match and users can read without scrolling past the whole help.
    std::string where = "scribesph";
    for (const CLI::App* sub : cli.get_subcommands()) where += " " + sub->get_name();
    // The same command line on every process: the same error.
    return fail(app::exit_usage, fmt::format("scribesph: error: {} (see '{} --help')", e.what(), where), true);
  } catch (const InputError& e) {
    return fail(app::exit_usage, fmt::format("scribesph: error: {}", e.what()));
  } catch (const app::ChecksFailed& e) {
    return fail(app::exit_checks_failed, fmt::format("scribesph: {}", e.what()));
  } catch (const RunInterrupted& e) {
    return fail(app::exit_interrupted, fmt::format("scribesph: stopped: {}", e.what()));
  } catch (const RunError& e) {
    return fail(app::exit_run_failed, fmt::format("scribesph: run failed: {}", e.what()));
  } catch (const std::exception& e) {
    return fail(1, fmt::format("scribesph: internal error: {}", e.what()));
  }
  return app::exit_ok;
}
