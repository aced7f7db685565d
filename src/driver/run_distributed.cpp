#include "driver/run_distributed.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <array>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "driver/frame_writer.hpp"
#include "driver/model_memory.hpp"
#include "driver/progress.hpp"
#include "driver/run_checkpoints.hpp"
#include "driver/run_folder.hpp"
#include "driver/run_model.hpp"
#include "driver/run_outputs.hpp"
#include "driver/run_summary.hpp"
#include "driver/time_loop.hpp"
#include "driver/stop_request.hpp"
#include "parallel/agree.hpp"
#include "parallel/decomposition.hpp"
#include "parallel/gather.hpp"
#include "setup/census.hpp"

namespace scribesph::driver {
namespace {

constexpr std::uint64_t no_particle = std::numeric_limits<std::uint64_t>::max();

void check_rank_count(const setup::Case& c, std::size_t particles, int ranks) {
  if (particles < static_cast<std::size_t>(ranks)) {
    throw InputError(fmt::format("{}: workpiece: {} particles (workpiece.size, workpiece.spacing) cannot be shared "
                                 "among {} MPI ranks; use at most {} ranks",
                                 c.source, particles, ranks, particles));
  }
}

// The local index of the owned particle with this id, if this process owns it (owned particles are
// sorted by id).
std::optional<std::size_t> owned_index(const sph::Particles& p, std::size_t owned, std::uint64_t id) {
  const auto first = p.id.begin(), last = p.id.begin() + static_cast<std::ptrdiff_t>(owned);
  const auto at = std::lower_bound(first, last, id, [](std::uint32_t a, std::uint64_t b) { return a < b; });
  if (at == last || *at != id) return std::nullopt;
  return static_cast<std::size_t>(at - first);
}

// The tables and frames: gathered to rank 0 at the times a serial run writes them and written there
// by the serial writers, from a mirror of the particles indexed by id.
class GatheredOutputs {
 public:
  // With `pieces` (the output folder, on every process) frames are written as one piece per
  // process and a .pvtu instead of being gathered (RunOptions::frame_pieces).
  GatheredOutputs(const parallel::Comm& comm, const setup::OutputSettings& output, const RunModel& model,
                  const io::OutputBookkeeping* restored, Sampler* sampler, FrameSchedule* frames,
                  std::optional<std::filesystem::path> pieces)
      : comm_(comm),
        samples_(1.0 / output.force_sample_rate, restored ? restored->next_sample_time : 0.0),
        frame_times_(output.frame_interval, restored ? restored->next_frame_time : 0.0),
        sampler_(sampler),
        frames_(frames),
        pieces_(std::move(pieces)),
        frames_written_(restored ? restored->frames_written : 0),
        last_frame_time_(restored ? restored->last_frame_time : -1.0) {
    if (comm_.root()) mirror_.resize(model.particle_count());
    for (const std::size_t i : model.probes()) probes_.push_back(static_cast<std::uint32_t>(i));
    std::sort(probes_.begin(), probes_.end());
    probes_.erase(std::unique(probes_.begin(), probes_.end()), probes_.end());
  }

  // The same schedules as Sampler's and FrameSchedule's, on every process.
  void write_if_due(const RunModel& model, std::size_t owned) {
    const double t = model.solver().time();
    // Rank 0 keeps the Sampler's own schedule (its checkpoints record it); the others an equal one.
    if (sampler_ ? sampler_->due(t) : samples_.take(t)) {
      const sph::EnergyMomentum e =
          parallel::gather_energy_momentum(comm_, model.particles(), owned, model.particle_count());
      if (!probes_.empty()) parallel::gather_particles(comm_, model.particles(), owned, probes_, mirror_);
      if (sampler_) sampler_->sample(model, e, mirror_);
    }
    if (frame_times_.take(t)) {
      if (pieces_) {
        if (frames_) frames_->due(t);  // its own schedule, equal to frame_times_
        write_pieces(model, owned, t);
      } else {
        parallel::gather_particles(comm_, model.particles(), owned, {}, mirror_);
        if (frames_) frames_->write_if_due(mirror_, t);  // its own schedule, equal to frame_times_
      }
    }
  }

  void write_final(const RunModel& model, std::size_t owned) {
    const double t = model.solver().time();
    if (pieces_) {
      if (frames_written_ == 0 || last_frame_time_ < t) write_pieces(model, owned, t);
      return;
    }
    parallel::gather_particles(comm_, model.particles(), owned, {}, mirror_);
    if (frames_) frames_->write_final(mirror_, t);
  }

  // The checkpoint a serial run would write at this point, gathered here and written by rank 0
  // (docs/mpi.md, Checkpoints). Collective.
  void write_checkpoint(const RunModel& model, std::size_t owned, Checkpoints* checkpoints, const WallClock& clock) {
    const sph::Particles& p = model.particles();
    const std::size_t total = model.particle_count();
    parallel::gather_particles(comm_, p, owned, {}, mirror_);
    sph::SolverCheckpoint solver = model.solver().checkpoint();
    solver.neighbour_build_positions =
        parallel::gather_by_id<Vec3>(comm_, p.id, solver.neighbour_build_positions, owned, total);
    solver.neighbour_build_active =
        parallel::gather_by_id<std::uint8_t>(comm_, p.id, solver.neighbour_build_active, owned, total);
    solver.reaction_impulse = parallel::sum_on_root(comm_, solver.reaction_impulse);
    std::optional<contact::GrainContactState> grain;
    if (const contact::GrainContact* g = model.grain()) {
      const contact::GrainContactState& local = g->contact_state();
      grain.emplace(local);  // the scalars are the same on every process
      grain->tangential_history =
          parallel::gather_by_id<Vec3>(comm_, p.id, local.tangential_history, owned, total);
      grain->particle_force = parallel::gather_by_id<Vec3>(comm_, p.id, local.particle_force, owned, total);
    }
    parallel::agree(comm_, [&] {
      if (checkpoints) {
        checkpoints->write(mirror_, solver, grain ? &*grain : nullptr, *sampler_, *frames_, clock);
      }
    });
  }

 private:
  // Every process's piece, then rank 0's .pvtu and frames.pvd entry. Collective.
  void write_pieces(const RunModel& model, std::size_t owned, double t) {
    std::vector<io::PointField> fields;
    parallel::agree(comm_, [&] {
      fields = write_frame_piece(*pieces_, model.particles(), owned, t, frames_written_, comm_.rank());
    });
    parallel::agree(comm_, [&] {
      if (frames_) frames_->add_pieces(t, comm_.size(), fields);
    });
    ++frames_written_;
    last_frame_time_ = t;
  }

  const parallel::Comm& comm_;
  Every samples_, frame_times_;
  Sampler* sampler_;       // rank 0 only
  FrameSchedule* frames_;  // rank 0 only
  sph::Particles mirror_;  // rank 0: every particle at index = id (what was gathered last)
  std::vector<std::uint32_t> probes_;
  std::optional<std::filesystem::path> pieces_;
  std::size_t frames_written_;  // the same count as rank 0's FrameSchedule, on every process
  double last_frame_time_;
};

// Whether the grain can meet no particle again, alike on every process: GrainContact decides from
// the bounding box and velocity range of the active particles, so two particles at the corners of
// the reduced bounds give it exactly the answer all of them would.
bool grain_has_left(const RunModel& model, const parallel::Comm& comm, std::size_t owned) {
  const contact::GrainContact* grain = model.grain();
  if (!grain) return false;
  const double t = model.solver().time();
  if (grain->withdrawn(t)) return true;  // the grain's state is the same on every process
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<double, 6> lo{inf, inf, inf, inf, inf, inf}, hi{-inf, -inf, -inf, -inf, -inf, -inf};
  const sph::Particles& p = model.particles();
  for (std::size_t i = 0; i < owned; ++i) {
    if (p.is_eroded(i)) continue;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p.position[i][k]);
      hi[k] = std::max(hi[k], p.position[i][k]);
      lo[k + 3] = std::min(lo[k + 3], p.velocity[i][k]);
      hi[k + 3] = std::max(hi[k + 3], p.velocity[i][k]);
    }
  }
  comm.min(lo);
  comm.max(hi);
  sph::Particles corners;
  if (lo[0] <= hi[0]) {
    corners.resize(2);
    corners.position[0] = {lo[0], lo[1], lo[2]};
    corners.velocity[0] = {lo[3], lo[4], lo[5]};
    corners.position[1] = {hi[0], hi[1], hi[2]};
    corners.velocity[1] = {hi[3], hi[4], hi[5]};
  }
  return grain->can_meet_no_particle(corners, t, model.workpiece().lattice.spacing);
}

// The blow-up a serial run reports (the first bad particle by id, else a collapsed time step, told
// with particle 0 as the serial run tells it), described by the particle's owner; the same message
// on every process.
std::optional<std::string> blow_up(const RunModel& model, const parallel::Comm& comm, std::size_t owned) {
  const sph::Solver& solver = model.solver();
  const sph::Particles& p = model.particles();
  std::optional<sph::BlowUp> bad = solver.first_particle_problem();
  const std::uint64_t first = comm.min(bad ? std::uint64_t{p.id[bad->particle]} : no_particle);
  if (first == no_particle) {
    bad = solver.time_step_problem();  // the same on every process
    if (!bad) return std::nullopt;
  }
  const std::uint64_t id = first == no_particle ? 0 : first;
  const std::optional<std::size_t> here = owned_index(p, owned, id);
  const int owner = static_cast<int>(comm.min(here ? static_cast<std::uint64_t>(comm.rank()) : no_particle));
  std::string message;
  if (comm.rank() == owner) {
    const Vec3 x = p.position[*here];
    message = fmt::format("{} at step {}, t = {:.6g} s: particle {} (material '{}') at ({:.4g}, {:.4g}, {:.4g}) um",
                          bad->quantity, solver.steps(), solver.time(), id,
                          model.workpiece().material_names[p.material[*here]], x.x * 1e6, x.y * 1e6, x.z * 1e6);
  }
  comm.broadcast(message, owner);
  return message;
}

// For the fault test (tests/mpi/run_identity.py): SCRIBESPH_FAULT_INJECTION="R:S" makes rank R
// throw after step S, as a process failing on its own would.
struct InjectedFault {
  int rank = -1;
  std::uint64_t step = 0;
};

InjectedFault injected_fault() {
  InjectedFault f;
  if (const char* v = std::getenv("SCRIBESPH_FAULT_INJECTION")) {
    unsigned long long step = 0;
    if (std::sscanf(v, "%d:%llu", &f.rank, &step) == 2) f.step = step;
    else f.rank = -1;
  }
  return f;
}

// Every process's share and what its exchanges cost, on rank 0 for summary.json's "mpi" (null
// elsewhere). Collective.
nlohmann::json communication_figures(const parallel::Comm& comm, const parallel::Decomposition& domain,
                                     double loop_seconds) {
  struct Figures {
    std::uint64_t owned, halo;
    parallel::CommStats stats;
    double loop_seconds;
  };
  const Figures mine{domain.owned(), domain.halo_size(), domain.stats(), loop_seconds};
  std::vector<parallel::Bytes> all;
  comm.gather_to_root(std::as_bytes(std::span(&mine, 1)), all);
  if (!comm.root()) return nullptr;
  nlohmann::json j;
  j["ranks"] = comm.size();
  const char* names[] = {"owned",          "halo",       "loop_s",          "halo_s",       "migration_s",
                         "grain_gather_s", "halo_bytes", "migration_bytes", "halo_updates", "migrations",
                         "rebalances"};
  for (const char* name : names) j[name] = nlohmann::json::array();
  for (const parallel::Bytes& part : all) {
    Figures f;
    std::memcpy(&f, part.data(), sizeof f);
    j["owned"].push_back(f.owned);
    j["halo"].push_back(f.halo);
    j["loop_s"].push_back(f.loop_seconds);
    j["halo_s"].push_back(f.stats.halo_seconds);
    j["migration_s"].push_back(f.stats.migration_seconds);
    j["grain_gather_s"].push_back(f.stats.gather_seconds);
    j["halo_bytes"].push_back(f.stats.halo_bytes);
    j["migration_bytes"].push_back(f.stats.migration_bytes);
    j["halo_updates"].push_back(f.stats.halo_updates);
    j["migrations"].push_back(f.stats.migrations);
    j["rebalances"].push_back(f.stats.rebalances);
  }
  return j;
}

ProgressState progress_state(const RunModel& model) {
  const sph::Solver& solver = model.solver();
  return driver::progress_state(model, solver.steps(), solver.time(), solver.dt());
}

}  // namespace

RunSummary run_distributed(const setup::Case& input, const RunOptions& options, RestartPoint* restart) {
  const parallel::Comm& comm = parallel::Comm::world();
  std::optional<setup::Case> c;
  std::optional<ModelParts> parts;
  // Everything that can fail on input, before anything is written: alike on every process. Each
  // process builds the whole model (docs/mpi.md, Limits), so each needs the serial run's memory.
  parallel::agree(comm, [&] {
    c = case_to_run(input, options, restart);
    if (!restart) check_memory(*c, estimate_memory(*c, setup::census_workpiece(*c)), available_memory(), options.force);
    parts.emplace(build_model(*c, restart));
    check_rank_count(*c, parts->workpiece.particles.size(), comm.size());
  });
  if (options.threads > 0) omp_set_num_threads(options.threads);
  std::optional<RunFolder> folder;
  parallel::agree(comm, [&] {
    if (comm.root()) folder.emplace(prepare_output(*c, options, parts->workpiece.particles.size(), restart));
  });
  // A restart cuts the model at the checkpoint's last list build, the state its lists were built from.
  const std::vector<Vec3>& cut_at =
      restart ? restart->checkpoint.solver.neighbour_build_positions : parts->workpiece.particles.position;
  parallel::Decomposition domain(comm, parallel::Partition::bisect(cut_at, comm.size()),
                                 sph::list_radius(parts->workpiece.solver));
  if (const char* threshold = std::getenv("SCRIBESPH_REBALANCE_THRESHOLD")) {
    domain.set_rebalance_threshold(std::strtod(threshold, nullptr));  // a test hook (docs/mpi.md)
  }
  RunModel model(std::move(*parts), restart, &domain);
  const io::OutputBookkeeping* restored = restart ? &restart->checkpoint.output : nullptr;
  std::optional<Sampler> sampler;
  std::optional<FrameSchedule> frames;
  std::optional<Checkpoints> checkpoints;
  parallel::agree(comm, [&] {
    if (!comm.root()) return;
    sampler.emplace(folder->dir, c->output, model, restored);
    frames.emplace(folder->dir, c->output.frame_interval, restored);
    checkpoints.emplace(*folder, c->output.checkpoint_interval, options.checkpoint_wall_seconds, restart);
  });
  const WallClock clock(restart);
  model.start(restart);
  std::optional<std::filesystem::path> pieces;
  if (options.frame_pieces) {
    std::string dir = folder ? folder->dir.string() : std::string();
    comm.broadcast(dir, 0);
    pieces = dir;
  }
  GatheredOutputs outputs(comm, c->output, model, restored, sampler ? &*sampler : nullptr, frames ? &*frames : nullptr,
                          pieces);
  const StopRule stop(options.stop_after_steps);
  Progress progress(options.quiet || !comm.root(), model.end_time());
  sph::Solver& solver = model.solver();
  const InjectedFault fault = injected_fault();
  // The end of an error message, from rank 0 (which keeps the checkpoints) to every process.
  const auto checkpoint_note = [&] {
    std::string note = checkpoints ? checkpoints->note() : std::string();
    comm.broadcast(note, 0);
    return note;
  };
  while (true) {
    outputs.write_if_due(model, domain.owned());
    if (solver.time() >= model.end_time()) break;
    if (solver.steps() % grain_check_interval == 0 && grain_has_left(model, comm, domain.owned())) {
      model.mark_grain_left();
      break;
    }
    // As the serial loop: checkpoints between steps. A signal may reach the processes at different
    // steps, and only rank 0 keeps the schedule: the decisions are theirs together.
    const bool stopping = comm.any(stop.due(solver.steps()));
    const bool due = comm.any(checkpoints && checkpoints->due(solver.time(), clock.seconds()));
    if (due || stopping) outputs.write_checkpoint(model, domain.owned(), checkpoints ? &*checkpoints : nullptr, clock);
    if (stopping) {
      progress.update(progress_state(model), clock.seconds(), true);
      std::string message =
          checkpoints ? StopRule::message(solver.steps(), solver.time(), checkpoints->file(), checkpoints->folder())
                      : std::string();
      comm.broadcast(message, 0);
      parallel::throw_shared(parallel::ErrorKind::interrupted, message);
    }
    solver.step();
    if (fault.rank == comm.rank() && solver.steps() == fault.step) {
      throw RunError(fmt::format("injected fault at step {} (SCRIBESPH_FAULT_INJECTION)", fault.step));
    }
    if (const std::optional<std::string> bad = blow_up(model, comm, domain.owned())) {
      if (sampler) sampler->flush();
      const std::string frame = frames ? frames->last().string() : std::string();
      const std::string note = checkpoint_note();
      parallel::throw_shared(parallel::ErrorKind::run,
                             fmt::format("{}; the last good frame is {}; {}", *bad, frame, note));
    }
    progress.update(progress_state(model), clock.seconds());
  }
  outputs.write_final(model, domain.owned());
  progress.update(progress_state(model), clock.seconds(), true);
  const nlohmann::json figures = communication_figures(comm, domain, clock.seconds());
  if (!comm.root()) return {};
  sampler->close();
  return summarise_run(*c, options, model, *sampler, *frames, clock, folder->dir, restart != nullptr, &figures);
}

}  // namespace scribesph::driver
