// `scribesph info [CASE.toml] [--set key=value]... [--json] [--no-sample] [--sample-steps N]
// [--threads N]`: the resolved model without running it (driver/model_info.hpp). No CASE describes
// the built-in demo.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/command.hpp"
#include "core/error.hpp"
#include "driver/model_info.hpp"
#include "gpu/device_solver.hpp"
#include "io/case_reader.hpp"

namespace scribesph::app {
namespace {

struct InfoArguments {
  std::string case_file;
  std::vector<std::string> set;
  bool json = false;
  std::string device = "cpu";
  bool no_sample = false;
  int sample_steps = 20;
  std::size_t sample_particles = 30000;
  int threads = 0;
  std::vector<int> ranks;
};

// `info --device gpu`: the backend's device memory (gpu::planned_device_bytes, the cell grid taken
// as one cell per particle) and the run time at gpu::assumed_gpu_particle_steps_per_second, with the
// device this machine has, if any.
std::string with_gpu_estimate(const std::string& text, const driver::ModelInfo& info, bool json) {
  const std::size_t pairs = info.particles * info.memory.neighbours_per_particle;
  const double bytes = static_cast<double>(gpu::planned_device_bytes(info.particles, pairs, info.particles, info.has_grain));
  const double rate = gpu::assumed_gpu_particle_steps_per_second;
  const double seconds = static_cast<double>(info.particles) * info.steps / rate;
  const gpu::CudaDeviceInfo device = gpu::cuda_device_info();
  const std::string where = device.name.empty()
                                ? (gpu::cuda_backend_built() ? std::string("no CUDA device on this machine")
                                                             : std::string("this build has no CUDA backend"))
                                : fmt::format("{} with {:.1f} GB", device.name, device.memory_bytes / 1e9);
  if (json) {
    nlohmann::json j = nlohmann::json::parse(text);
    j["gpu"] = {{"device_bytes", bytes},
                {"assumed_particle_steps_per_s", rate},
                {"estimated_wall_s", seconds},
                {"device", device.name},
                {"fits", device.name.empty() ? nlohmann::json() : nlohmann::json(bytes <= device.memory_bytes)}};
    return j.dump(2) + "\n";
  }
  return text + fmt::format("gpu             device memory about {:.1f} MB ({:.0f} B/particle); run time about {:.3g} s at "
                            "an assumed {:.3g} particle-steps/s (issue 16's goal, not measured); {}\n",
                            bytes / 1e6, bytes / static_cast<double>(info.particles ? info.particles : 1), seconds,
                            rate, where);
}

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
  cmd->add_option("--device", args->device,
                  "gpu: also estimate the GPU backend's device memory and run time (at an assumed rate)")
      ->check(CLI::IsMember({"cpu", "gpu"}));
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
    std::string text = args->json ? driver::info_json(info) : driver::format_info(info);
    if (args->device == "gpu") text = with_gpu_estimate(text, info, args->json);
    std::fputs(text.c_str(), stdout);
  });
}

const bool registered = register_command({"info", 15, &add_info});

}  // namespace
}  // namespace scribesph::app
