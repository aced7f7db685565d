#include "driver/run_outputs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "driver/run_model.hpp"
#include "io/output_columns.hpp"

namespace scribesph::driver {
namespace fs = std::filesystem;
namespace {

io::CsvWriter open_table(const fs::path& file, std::span<const std::string_view> columns,
                         const io::OutputBookkeeping* restored, std::uint64_t restored_rows) {
  return restored ? io::CsvWriter::append(file, columns, restored_rows) : io::CsvWriter::create(file, columns);
}

// The force history of the rows of forces.csv before a checkpoint (`rows` of them), read back from
// the file: the shortest decimal form written there reads back to the same doubles, so the peaks
// and means of a restarted run are those of the uninterrupted one.
void reload_force_history(const fs::path& csv, std::size_t rows, const RunModel& model, ForceHistory& history) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header, checked by CsvWriter::append
  for (std::size_t k = 0; k < rows && std::getline(in, line); ++k) {
    const std::vector<double> cells = io::read_numbers(line);
    if (cells.size() != io::forces_columns.size()) {
      throw RunError(fmt::format("cannot continue '{}': row {} has {} cells", csv.string(), k + 1, cells.size()));
    }
    history.add({cells[0], model.travel_at(cells[0]), cells[7], cells[8]});
  }
}

}  // namespace

Sampler::Sampler(const fs::path& dir, const setup::OutputSettings& output, const RunModel& model,
                 const io::OutputBookkeeping* restored)
    : schedule_(1.0 / output.force_sample_rate, restored ? restored->next_sample_time : 0.0),
      energy_(open_table(dir / "energy.csv", io::energy_columns, restored, restored ? restored->energy_rows : 0)),
      history_(model.grain_setup() ? model.grain_setup()->travel_to_block : 0.0,
               model.grain_setup() ? model.grain_setup()->travel_through_block : 0.0) {
  if (!model.probes().empty()) {
    probes_ = open_table(dir / "probes.csv", io::probes_columns, restored, restored ? restored->probe_rows : 0);
  }
  if (model.grain()) {
    forces_ = open_table(dir / "forces.csv", io::forces_columns, restored, restored ? restored->force_rows : 0);
    if (restored) reload_force_history(dir / "forces.csv", restored->force_rows, model, history_);
  }
}

void Sampler::sample_if_due(const RunModel& model) {
  if (schedule_.take(model.solver().time())) sample(model);
}

void Sampler::sample(const RunModel& model) {
  sample(model, model.solver().energy_momentum(), model.particles());
}

void Sampler::sample(const RunModel& model, const sph::EnergyMomentum& e, const sph::Particles& particles) {
  const contact::GrainContact* grain = model.grain();
  const double t = model.solver().time();
  // The penalty springs hold part of the grain's work (a fifth of it in a frictionless indentation):
  // the balance counts it, so total_J stays constant up to the time integration's error.
  // Friction turns the rest of the interface's share into heat; erosion carries energy out of the
  // model (docs/outputs.md, energy.csv).
  const double work = grain ? grain->contact_work() : 0.0;
  const double spring = grain ? grain->spring_energy() : 0.0;
  const double heat = grain ? grain->friction_heat() : 0.0;
  const double total = e.total_kinetic() + e.total_internal() + spring + heat - work;
  energy_.row(t, e.kinetic, e.internal, work, total, e.momentum.x, e.momentum.y, e.momentum.z, spring, heat,
              e.eroded_kinetic, e.eroded_internal);
  const std::vector<std::size_t>& probes = model.probes();
  for (std::size_t k = 0; k < probes.size(); ++k) {
    const std::size_t i = probes[k];
    const material::PointState& s = particles.state[i];
    const Vec3 x = particles.position[i], v = particles.velocity[i];
    probes_->row(t, static_cast<std::int64_t>(k), x.x, x.y, x.z, v.x, v.y, v.z, s.pressure,
                 std::sqrt(1.5 * ddot(s.deviatoric_stress, s.deviatoric_stress)), s.effective_plastic_strain,
                 s.damage);
  }
  if (grain) {
    const Vec3 r = grain->position(t), f = grain->force_on_grain();
    const double fn = normal_force(f), ft = tangential_force(f, model.travel_direction());
    const contact::GrainPath& path = grain->path();
    const double fn_path = dot(f, path.normal(t)) + 0.0, ft_path = tangential_force(f, path.tangent(t));
    forces_->row(t, r.x, r.y, r.z, f.x, f.y, f.z, fn, ft, path.penetration(t), fn_path, ft_path);
    history_.add({t, model.travel_at(t), fn, ft});
  }
}

void Sampler::flush() {
  energy_.flush();
  if (probes_) probes_->flush();
  if (forces_) forces_->flush();
}

void Sampler::sync() {
  energy_.sync();
  if (probes_) probes_->sync();
  if (forces_) forces_->sync();
}

void Sampler::close() {
  energy_.close();
  if (probes_) probes_->close();
  if (forces_) forces_->close();
}

void Sampler::record(io::OutputBookkeeping& book) const {
  book.next_sample_time = schedule_.next();
  book.energy_rows = energy_.rows();
  book.probe_rows = probes_ ? probes_->rows() : 0;
  book.force_rows = forces_ ? forces_->rows() : 0;
}

FrameSchedule::FrameSchedule(const fs::path& dir, double interval, const io::OutputBookkeeping* restored)
    : schedule_(interval, restored ? restored->next_frame_time : 0.0),
      frames_(restored ? FrameWriter(dir, restored->frames_written, restored->last_frame_time) : FrameWriter(dir)) {}

void FrameSchedule::write_if_due(const sph::Particles& particles, double time) {
  if (schedule_.take(time)) frames_.write(particles, time);
}

void FrameSchedule::write_final(const sph::Particles& particles, double time) {
  if (frames_.count() == 0 || frames_.last_time() < time) frames_.write(particles, time);
}

void FrameSchedule::record(io::OutputBookkeeping& book) const {
  book.frames_written = frames_.count();
  book.last_frame_time = frames_.last_time();
  book.next_frame_time = schedule_.next();
}

}  // namespace scribesph::driver
