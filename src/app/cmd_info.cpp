// `scribesph info [CASE.toml] [--set key=value]... [--json] [--no-sample] [--sample-steps N]
// [--threads N]`: the resolved model without running it (driver/model_info.hpp). No CASE describes
// the built-in demo.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/command.hpp"
#include "core/error.hpp"
#include "driver/model_info.hpp"
#include "io/case_reader.hpp"

namespace scribesph::app {
namespace {

struct InfoArguments {
  std::string case_file;
  std::vector<std::string> set;
  bool json = false;
  bool no_sample = false;
  int sample_steps = 20;
  std::size_t sample_particles = 30000;
  int threads = 0;
  std::vector<int> ranks;
};

void add_info(CLI::App& parent) {
  auto args = std::make_shared<InfoArguments>();
  CLI::App* cmd = parent.add_subcommand(
      "info", "Describe the model a case resolves to, with time-step, memory and run-time estimates");
  cmd->add_option("case", args->case_file, "Case file (TOML); none: the built-in demo")->check(CLI::ExistingFile);
  cmd->add_option("--set", args->set, "Override a case key: section.key=value (repeatable)");
  cmd->add_flag("--json", args->json, "Print JSON instead of text");
  cmd->add_flag("--no-sample", args->no_sample, "Skip the timed sample (no memory or run-time estimate)");
  cmd->add_option("--sample-steps", args->sample_steps, "Steps of the timed sample")->check(CLI::PositiveNumber);
  cmd->add_option("--sample-particles", args->sample_particles, "Largest sample block")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", args->threads, "OpenMP threads for the sample")->check(CLI::PositiveNumber);
  cmd->add_option("--ranks", args->ranks,
                  "Estimate a run on these numbers of MPI ranks, each with the sample's threads (e.g. 16,64,256)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  cmd->callback([args] {
    const setup::Case c = io::load_case(args->case_file, args->set);
    driver::InfoOptions options;
    options.sample = !args->no_sample;
    options.sample_steps = args->sample_steps;
    options.sample_particles = args->sample_particles;
    options.threads = args->threads;
    options.ranks = args->ranks;
    if (!options.ranks.empty() && !options.sample) {
      throw InputError("--ranks: the estimate for MPI ranks needs the timed sample (drop --no-sample)");
    }
    const driver::ModelInfo info = driver::describe_case(c, options);
    const std::string text = args->json ? driver::info_json(info) : driver::format_info(info);
    std::fputs(text.c_str(), stdout);
  });
}

const bool registered = register_command({"info", 15, &add_info});

}  // namespace
}  // namespace scribesph::app
