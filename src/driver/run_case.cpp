#include "driver/run_case.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <system_error>
#include <utility>

#include "core/error.hpp"
#include "driver/device_loop.hpp"
#include "driver/model_memory.hpp"
#include "driver/progress.hpp"
#include "driver/run_checkpoints.hpp"
#include "driver/run_distributed.hpp"
#include "driver/run_folder.hpp"
#include "driver/run_model.hpp"
#include "driver/run_outputs.hpp"
#include "driver/run_summary.hpp"
#include "driver/stop_request.hpp"
#include "driver/time_loop.hpp"
#include "gpu/device_setup.hpp"
#include "io/case_reader.hpp"
#include "io/checkpoint.hpp"
#include "parallel/comm.hpp"
#include "setup/census.hpp"

namespace scribesph::driver {
namespace fs = std::filesystem;

RestartPoint load_restart(const fs::path& dir_or_file, const fs::path& case_file,
                          const std::vector<std::string>& set_args) {
  RestartPoint r;
  std::error_code ec;
  r.file = fs::is_directory(dir_or_file, ec) ? dir_or_file / io::checkpoint_file_name : dir_or_file;
  if (!fs::exists(r.file, ec)) {
    throw InputError(fmt::format("--restart {}: no checkpoint '{}' (a run writes {} into its output folder)",
                                 dir_or_file.string(), r.file.string(), io::checkpoint_file_name));
  }
  r.checkpoint = io::read_checkpoint(r.file);
  const fs::path folder = r.file.has_parent_path() ? r.file.parent_path() : fs::path(".");
  const std::string source = (folder / "case.toml").string();
  for (const std::string& set : set_args) {
    if (set.rfind("run.", 0) != 0) {
      throw InputError(fmt::format("{}: --set {}: a restart continues the same run; only run.end_time and "
                                   "run.travel may change",
                                   r.file.string(), set));
    }
  }
  toml::table table = io::parse_case_text(r.checkpoint.case_text, source);
  io::apply_overrides(table, set_args, source);
  r.c = io::read_case(table, source);
  io::check_materials(table, r.c);
  r.c.output.directory = folder.string();
  if (!case_file.empty()) {
    setup::Case given = io::load_case(case_file, {});
    given.source = r.c.source;
    given.run = r.c.run;
    given.output.directory = r.c.output.directory;
    if (!(given == r.c)) {
      throw InputError(fmt::format("{}: --restart {}: the case is not the one the checkpoint was written for "
                                   "(compare with {}); restart without a case file to continue as it was",
                                   case_file.string(), r.file.string(), source));
    }
  }
  return r;
}

namespace {

// Before anything is written: what the GPU backend cannot do, and whether a GPU is there.
const char* device_name(RunOptions::Device device) {
  return device == RunOptions::Device::gpu ? "gpu" : device == RunOptions::Device::gpu_on_host ? "gpu-on-host" : "cpu";
}

// Before anything is written: whether a GPU is there (before the model is built, which may take a
// while), then what the GPU backend cannot do.
void check_gpu(RunOptions::Device device) {
  if (device != RunOptions::Device::gpu) return;
  const std::string problem = gpu::cuda_device_problem();
  if (!problem.empty()) throw InputError(fmt::format("--device gpu: {}", problem));
}

void check_device(const ModelParts& parts, RunOptions::Device device) {
  const contact::GrainContact* grain = parts.tool ? parts.tool->contact.get() : nullptr;
  const std::string why = gpu::unsupported_on_device(parts.workpiece.materials, parts.workpiece.material_names, grain);
  if (!why.empty()) throw InputError(fmt::format("--device {}: {}", device_name(device), why));
}

void run_on_device(RunModel& model, RunOptions::Device device, Sampler& sampler, FrameSchedule& frames,
                   Checkpoints& checkpoints, const StopRule& stop, Progress& progress, const WallClock& clock) {
  std::optional<gpu::HostGrain> grain;
  if (model.grain()) grain.emplace(*model.grain());
  gpu::BackendInput input = gpu::backend_input(model.solver(), model.particles(), model.grain());
  gpu::GrainHooks* hooks = grain ? &*grain : nullptr;
  const std::unique_ptr<gpu::DeviceSolver> solver = device == RunOptions::Device::gpu
                                                        ? gpu::make_cuda_backend(std::move(input), hooks)
                                                        : gpu::make_host_backend(std::move(input), hooks);
  DeviceTimeLoop(model, *solver, sampler, frames, checkpoints, stop, progress, clock).run_to_end();
}

}  // namespace

RunSummary run_case(const setup::Case& input, const RunOptions& options, RestartPoint* restart) {
  check_gpu(options.device);
  if (parallel::distributed()) {
    if (options.device != RunOptions::Device::cpu) {
      throw InputError("--device: a run on several MPI ranks runs on the CPU only (docs/gpu.md)");
    }
    return run_distributed(input, options, restart);
  }
  const setup::Case c = case_to_run(input, options, restart);
  if (options.threads > 0) omp_set_num_threads(options.threads);
  // Everything that can fail on input is done before the first file is written, and a model that
  // cannot fit in memory is refused before a particle is allocated (a restart's model has run before).
  if (!restart) check_memory(c, estimate_memory(c, setup::census_workpiece(c)), available_memory(), options.force);
  ModelParts parts = build_model(c, restart);
  if (options.device != RunOptions::Device::cpu) check_device(parts, options.device);
  const RunFolder folder = prepare_output(c, options, parts.workpiece.particles.size(), restart);
  RunModel model(std::move(parts), restart);

  const io::OutputBookkeeping* restored = restart ? &restart->checkpoint.output : nullptr;
  Sampler sampler(folder.dir, c.output, model, restored);
  FrameSchedule frames(folder.dir, c.output.frame_interval, restored);
  const WallClock clock(restart);
  model.start(restart);
  Checkpoints checkpoints(folder, c.output.checkpoint_interval, options.checkpoint_wall_seconds, restart);
  const StopRule stop(options.stop_after_steps);
  Progress progress(options.quiet, model.end_time());

  if (options.device == RunOptions::Device::cpu) {
    TimeLoop(model, sampler, frames, checkpoints, stop, progress, clock).run_to_end();
  } else {
    run_on_device(model, options.device, sampler, frames, checkpoints, stop, progress, clock);
  }
  return summarise_run(c, options, model, sampler, frames, clock, folder.dir, restart != nullptr);
}

}  // namespace scribesph::driver
