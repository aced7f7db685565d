#include "driver/run_case.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <utility>

#include "core/error.hpp"
#include "driver/device_stepper.hpp"
#include "driver/loop_outputs.hpp"
#include "driver/model_memory.hpp"
#include "driver/progress.hpp"
#include "driver/run_checkpoints.hpp"
#include "driver/solver_stepper.hpp"
#include "driver/run_folder.hpp"
#include "driver/run_model.hpp"
#include "driver/run_outputs.hpp"
#include "driver/run_summary.hpp"
#include "driver/stop_request.hpp"
#include "driver/time_loop.hpp"
#include "gpu/device_setup.hpp"
#include "io/case_reader.hpp"
#include "io/checkpoint.hpp"
#include "parallel/agree.hpp"
#include "parallel/comm.hpp"
#include "parallel/decomposition.hpp"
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

const char* device_name(RunOptions::Device device) {
  return device == RunOptions::Device::gpu ? "gpu" : device == RunOptions::Device::gpu_on_host ? "gpu-on-host" : "cpu";
}

// Before anything is written: whether a GPU is there (before the model is built, which may take a
// while), and that the device runs on one process.
void check_device_request(RunOptions::Device device) {
  if (device == RunOptions::Device::gpu) {
    const std::string problem = gpu::cuda_device_problem();
    if (!problem.empty()) throw InputError(fmt::format("--device gpu: {}", problem));
  }
  if (device != RunOptions::Device::cpu && parallel::distributed()) {
    throw InputError("--device: a run on several MPI ranks runs on the CPU only (docs/gpu.md)");
  }
}

// What the GPU backend cannot do with this model, naming the key.
void check_device(const ModelParts& parts, RunOptions::Device device) {
  if (device == RunOptions::Device::cpu) return;
  if (parts.grains.size() > 1) {
    throw InputError(fmt::format("--device {}: tools: the GPU backend runs one grain, this case has {} ([[tools]]); "
                                 "run it on the CPU (docs/gpu.md)",
                                 device_name(device), parts.grains.size()));
  }
  const contact::GrainContact* grain = parts.grains.empty() ? nullptr : parts.grains.front().contact.get();
  const std::string why = gpu::unsupported_on_device(parts.workpiece.materials, parts.workpiece.material_names, grain);
  if (!why.empty()) throw InputError(fmt::format("--device {}: {}", device_name(device), why));
}

void check_rank_count(const setup::Case& c, std::size_t particles, int ranks) {
  if (particles < static_cast<std::size_t>(ranks)) {
    throw InputError(fmt::format("{}: workpiece: {} particles (workpiece.size, workpiece.spacing) cannot be shared "
                                 "among {} MPI ranks; use at most {} ranks",
                                 c.source, particles, ranks, particles));
  }
}

// A distributed run's cut of the model into the processes' parts (docs/mpi.md); none on one process.
// A restart cuts the model at the checkpoint's last list build, the state its lists were built from.
std::optional<parallel::Decomposition> decompose(const parallel::Comm& comm, const ModelParts& parts,
                                                 const io::Checkpoint* state) {
  if (comm.size() == 1) return std::nullopt;
  const std::vector<Vec3>& cut_at = state ? state->solver.neighbour_build_positions : parts.workpiece.particles.position;
  std::optional<parallel::Decomposition> domain(
      std::in_place, comm, parallel::Partition::bisect(cut_at, comm.size()),
      sph::list_radius(parts.workpiece.solver, parts.workpiece.particles.smoothing_length));
  if (const char* threshold = std::getenv("SCRIBESPH_REBALANCE_THRESHOLD")) {
    domain->set_rebalance_threshold(std::strtod(threshold, nullptr));  // a test hook (docs/mpi.md)
  }
  return domain;
}

// The writers of the run's files, on rank 0 (the only process of a serial run).
struct Writers {
  std::optional<Sampler> sampler;
  std::optional<FrameSchedule> frames;
  std::optional<Checkpoints> checkpoints;
};

std::unique_ptr<LoopOutputs> loop_outputs(const parallel::Comm& comm, const parallel::Decomposition* domain,
                                          const setup::Case& c, const RunOptions& options, const RunModel& model,
                                          const io::OutputBookkeeping* restored, const std::optional<RunFolder>& folder,
                                          Writers& w) {
  if (!domain) return std::make_unique<LocalOutputs>(*w.sampler, *w.frames, *w.checkpoints);
  std::optional<fs::path> pieces;
  if (options.frame_pieces) {
    std::string dir = folder ? folder->dir.string() : std::string();
    comm.broadcast(dir, 0);
    pieces = dir;
  }
  return std::make_unique<GatheredOutputs>(comm, *domain, c.output, model, restored, w.sampler ? &*w.sampler : nullptr,
                                           w.frames ? &*w.frames : nullptr,
                                           w.checkpoints ? &*w.checkpoints : nullptr, std::move(pieces));
}

std::unique_ptr<Stepper> make_stepper(RunModel& model, RunOptions::Device device, const parallel::Comm& comm,
                                      const parallel::Decomposition* domain) {
  if (device == RunOptions::Device::cpu) return std::make_unique<SolverStepper>(model, comm, domain);
  return std::make_unique<DeviceStepper>(model, device == RunOptions::Device::gpu_on_host);
}

// A continued pass's state must be of this case's workpiece (load_continuation compared the cases).
void check_continuation(const setup::Case& c, const ModelParts& parts, const Continuation& continuation) {
  if (continuation.state.particles.size() != parts.workpiece.particles.size()) {
    throw InputError(fmt::format("{}: --continue-from {}: its end state has {} particles, this case's workpiece {}",
                                 c.source, continuation.from.string(), continuation.state.particles.size(),
                                 parts.workpiece.particles.size()));
  }
}

}  // namespace

// One path for every run: on one process or several (each builds the whole model and steps its
// part, docs/mpi.md), on the CPU or the GPU. Every step that can fail on input runs before the first
// file is written, alike on every process (parallel::agree), and a model that cannot fit in memory
// is refused before a particle is allocated (a restart's model has run before).
RunSummary run_case(const setup::Case& input, const RunOptions& options, RestartPoint* restart,
                    Continuation* continuation) {
  const parallel::Comm& comm = parallel::Comm::world();
  check_device_request(options.device);
  std::optional<setup::Case> c;
  std::optional<ModelParts> parts;
  parallel::agree(comm, [&] {
    c = case_to_run(input, options, restart);
    if (options.threads > 0) omp_set_num_threads(options.threads);
    if (!restart) check_memory(*c, estimate_memory(*c, setup::census_workpiece(*c)), available_memory(), options.force);
    parts.emplace(build_model(*c, restart));
    if (continuation) check_continuation(*c, *parts, *continuation);
    check_device(*parts, options.device);
    if (comm.size() > 1) check_rank_count(*c, parts->workpiece.particles.size(), comm.size());
  });
  std::optional<RunFolder> folder;
  parallel::agree(comm, [&] {
    if (comm.root()) folder.emplace(prepare_output(*c, options, parts->workpiece.particles.size(), restart));
  });
  // Where the particles start from: a checkpoint, another run's end state, or the set-up.
  io::Checkpoint* state = restart ? &restart->checkpoint : continuation ? &continuation->state : nullptr;
  std::optional<parallel::Decomposition> domain = decompose(comm, *parts, state);
  RunModel model(std::move(*parts), state, domain ? &*domain : nullptr);

  const io::OutputBookkeeping* restored = restart ? &restart->checkpoint.output : nullptr;
  Writers w;
  parallel::agree(comm, [&] {
    if (!comm.root()) return;
    w.sampler.emplace(folder->dir, c->output, model, restored);
    w.frames.emplace(folder->dir, c->output.frame_interval, restored);
  });
  const WallClock clock(restart);
  model.start(state);
  parallel::agree(comm, [&] {
    if (comm.root()) w.checkpoints.emplace(*folder, c->output.checkpoint_interval, options.checkpoint_wall_seconds, restart);
  });
  const std::unique_ptr<LoopOutputs> outputs =
      loop_outputs(comm, domain ? &*domain : nullptr, *c, options, model, restored, folder, w);
  const std::unique_ptr<Stepper> stepper = make_stepper(model, options.device, comm, domain ? &*domain : nullptr);
  const StopRule stop(options.stop_after_steps);
  Progress progress(options.quiet || !comm.root(), model.end_time());
  TimeLoop(model, *stepper, *outputs, stop, progress, clock, comm, c->output.final_state).run_to_end();

  const nlohmann::json figures = stepper->communication_figures(clock.seconds());
  // The loop ended on synced fields (its end or the grain check syncs them): the debris check reads
  // the final particles.
  DebrisFigures debris = model.debris(domain ? domain->owned() : model.particles().size());
  debris.fast = comm.sum(debris.fast);
  debris.fastest = comm.max(debris.fastest);
  CoarseDamage damage = model.coarse_damage(domain ? domain->owned() : model.particles().size());
  for (std::uint64_t& n : damage.damaged) n = comm.sum(n);
  for (std::uint64_t& n : damage.eroded) n = comm.sum(n);
  for (double& d : damage.max_damage) d = comm.max(d);
  damage.damaged_at_fine_edge = comm.sum(damage.damaged_at_fine_edge);
  std::vector<GrooveBins> groove = model.groove(domain ? domain->owned() : model.particles().size());
  for (GrooveBins& b : groove) {
    comm.max(b.surface);
    comm.max(b.damaged);
  }
  if (!comm.root()) return {};
  return summarise_run(*c, options, model, *w.sampler, *w.frames, clock, folder->dir, restart != nullptr,
                       {debris, damage, std::move(groove)}, figures.is_null() ? nullptr : &figures);
}

}  // namespace scribesph::driver
