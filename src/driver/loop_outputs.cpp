#include "driver/loop_outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "driver/frame_writer.hpp"
#include "driver/stop_request.hpp"
#include "parallel/agree.hpp"
#include "parallel/gather.hpp"

namespace scribesph::driver {
namespace {

// What survives a blow-up: the last frame written and the checkpoint.
std::string last_good_state(const FrameSchedule& frames, const Checkpoints& checkpoints) {
  return fmt::format("the last good frame is {}; {}", frames.last().string(), checkpoints.note());
}

}  // namespace

void LocalOutputs::write_if_due(const RunModel& model, double time) {
  sampler_.sample_if_due(model);
  frames_.write_if_due(model.particles(), time);
}

std::string LocalOutputs::blow_up_note() const {
  return last_good_state(frames_, checkpoints_);
}

std::string LocalOutputs::stop_message(std::uint64_t steps, double time) const {
  return StopRule::message(steps, time, checkpoints_.file(), checkpoints_.folder());
}

std::string LocalOutputs::annotate(const std::string& error) const {
  return fmt::format("{}; {}", error, checkpoints_.note());
}

GatheredOutputs::GatheredOutputs(const parallel::Comm& comm, const parallel::Decomposition& domain,
                                 const setup::OutputSettings& output, const RunModel& model,
                                 const io::OutputBookkeeping* restored, Sampler* sampler, FrameSchedule* frames,
                                 Checkpoints* checkpoints, std::optional<std::filesystem::path> pieces)
    : comm_(comm),
      domain_(domain),
      samples_(1.0 / output.force_sample_rate, restored ? restored->next_sample_time : 0.0),
      frame_times_(output.frame_interval, restored ? restored->next_frame_time : 0.0),
      sampler_(sampler),
      frames_(frames),
      checkpoints_(checkpoints),
      pieces_(std::move(pieces)),
      frames_written_(restored ? restored->frames_written : 0),
      last_frame_time_(restored ? restored->last_frame_time : -1.0) {
  if (comm_.root()) mirror_.resize(model.particle_count());
  for (const std::size_t i : model.probes()) probes_.push_back(static_cast<std::uint32_t>(i));
  std::sort(probes_.begin(), probes_.end());
  probes_.erase(std::unique(probes_.begin(), probes_.end()), probes_.end());
}

bool GatheredOutputs::due(double time) const {
  const bool sample = sampler_ ? sampler_->is_due(time) : !(time < samples_.next());
  return sample || !(time < frame_times_.next());
}

void GatheredOutputs::write_if_due(const RunModel& model, double t) {
  // Rank 0 keeps the Sampler's own schedule (its checkpoints record it); the others an equal one.
  if (sampler_ ? sampler_->due(t) : samples_.take(t)) {
    const sph::EnergyMomentum e =
        parallel::gather_energy_momentum(comm_, model.particles(), owned(), model.particle_count());
    if (!probes_.empty()) parallel::gather_particles(comm_, model.particles(), owned(), probes_, mirror_);
    if (sampler_) sampler_->sample(model, e, mirror_);
  }
  if (frame_times_.take(t)) {
    if (pieces_) {
      if (frames_) frames_->due(t);  // its own schedule, equal to frame_times_
      write_pieces(model, t);
    } else {
      parallel::gather_particles(comm_, model.particles(), owned(), {}, mirror_);
      if (frames_) frames_->write_if_due(mirror_, t);  // its own schedule, equal to frame_times_
    }
  }
}

void GatheredOutputs::write_final(const RunModel& model, double t) {
  if (pieces_) {
    if (frames_written_ == 0 || last_frame_time_ < t) write_pieces(model, t);
    return;
  }
  parallel::gather_particles(comm_, model.particles(), owned(), {}, mirror_);
  if (frames_) frames_->write_final(mirror_, t);
}

// The checkpoint a serial run would write at this point, gathered here and written by rank 0
// (docs/mpi.md, Checkpoints).
GatheredOutputs::GatheredState GatheredOutputs::gather_state(const RunModel& model) {
  const sph::Particles& p = model.particles();
  const std::size_t total = model.particle_count();
  parallel::gather_particles(comm_, p, owned(), {}, mirror_);
  GatheredState s{model.solver().checkpoint(), {}};
  s.solver.neighbour_build_positions =
      parallel::gather_by_id<Vec3>(comm_, p.id, s.solver.neighbour_build_positions, owned(), total);
  s.solver.neighbour_build_active =
      parallel::gather_by_id<std::uint8_t>(comm_, p.id, s.solver.neighbour_build_active, owned(), total);
  s.solver.reaction_impulse = parallel::sum_on_root(comm_, s.solver.reaction_impulse);
  for (std::size_t k = 0; k < model.grain_count(); ++k) {
    const contact::GrainContactState& local = model.grain(k).contact_state();
    contact::GrainContactState& gathered = s.grains.emplace_back(local);  // the scalars: the same everywhere
    gathered.tangential_history = parallel::gather_by_id<Vec3>(comm_, p.id, local.tangential_history, owned(), total);
    gathered.particle_force = parallel::gather_by_id<Vec3>(comm_, p.id, local.particle_force, owned(), total);
  }
  return s;
}

void GatheredOutputs::write_checkpoint(const RunModel& model, const WallClock& clock) {
  const GatheredState s = gather_state(model);
  parallel::agree(comm_, [&] {
    if (checkpoints_) checkpoints_->write(mirror_, s.solver, s.grain_states(), *sampler_, *frames_, clock);
  });
}

void GatheredOutputs::write_final_state(const RunModel& model, const WallClock& clock) {
  const GatheredState s = gather_state(model);
  parallel::agree(comm_, [&] {
    if (checkpoints_) {
      checkpoints_->write_final_state(mirror_, s.solver, s.grain_states(), *sampler_, *frames_, clock);
    }
  });
}

// Every process's piece, then rank 0's .pvtu and frames.pvd entry.
void GatheredOutputs::write_pieces(const RunModel& model, double t) {
  std::vector<io::PointField> fields;
  parallel::agree(comm_, [&] {
    fields = write_frame_piece(*pieces_, model.particles(), owned(), t, frames_written_, comm_.rank());
  });
  parallel::agree(comm_, [&] {
    if (frames_) frames_->add_pieces(t, comm_.size(), fields);
  });
  ++frames_written_;
  last_frame_time_ = t;
}

// From rank 0, which keeps the frames and checkpoints, to every process.
std::string GatheredOutputs::blow_up_note() const {
  std::string note = frames_ ? last_good_state(*frames_, *checkpoints_) : std::string();
  comm_.broadcast(note, 0);
  return note;
}

std::string GatheredOutputs::stop_message(std::uint64_t steps, double time) const {
  std::string message =
      checkpoints_ ? StopRule::message(steps, time, checkpoints_->file(), checkpoints_->folder()) : std::string();
  comm_.broadcast(message, 0);
  return message;
}

}  // namespace scribesph::driver
