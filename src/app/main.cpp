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

int main(int argc, char** argv) {
  using namespace scribesph;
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
    std::fprintf(stderr, "scribesph: error: %s (see '%s --help')\n", e.what(), where.c_str());
    return app::exit_usage;
  } catch (const InputError& e) {
    std::fprintf(stderr, "scribesph: error: %s\n", e.what());
    return app::exit_usage;
  } catch (const app::ChecksFailed& e) {
    std::fprintf(stderr, "scribesph: %s\n", e.what());
    return app::exit_checks_failed;
  } catch (const RunInterrupted& e) {
    std::fprintf(stderr, "scribesph: stopped: %s\n", e.what());
    return app::exit_interrupted;
  } catch (const RunError& e) {
    std::fprintf(stderr, "scribesph: run failed: %s\n", e.what());
    return app::exit_run_failed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scribesph: internal error: %s\n", e.what());
    return 1;
  }
  return app::exit_ok;
}
