#include "driver/run_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "core/error.hpp"
#include "parallel/decomposition.hpp"
#include "setup/fixed_faces.hpp"
#include "setup/grading.hpp"

namespace scribesph::driver {

ModelParts build_model(const setup::Case& c, const RestartPoint* restart) {
  ModelParts parts;
  parts.workpiece = setup::build_workpiece(c);
  parts.grains = setup::build_grains(c, parts.workpiece);
  const std::vector<const contact::GrainContact*> grains = setup::grain_contacts(parts.grains);
  const std::size_t n = parts.workpiece.particles.size();
  if (restart) {
    const io::Checkpoint& ck = restart->checkpoint;
    if (ck.particles.size() != n || ck.grains.size() != grains.size()) {
      auto grains_text = [](std::size_t k) {
        return k == 0 ? std::string() : k == 1 ? std::string(" and a grain") : fmt::format(" and {} grains", k);
      };
      throw InputError(fmt::format("{}: the checkpoint holds {} particles{}, the case builds {}{}",
                                   restart->file.string(), ck.particles.size(), grains_text(ck.grains.size()), n,
                                   grains_text(grains.size())));
    }
  }
  parts.end_time = setup::run_end_time(c, grains);
  parts.levels = c.workpiece.levels();
  for (const contact::GrainContact* g : grains) setup::check_fixed_faces(c, parts.workpiece.lattice, *g, parts.end_time);
  for (const Vec3& x : c.output.probes) parts.probes.push_back(sph::nearest_particle(parts.workpiece.particles, x));
  return parts;
}

RunModel::RunModel(ModelParts parts, io::Checkpoint* state, parallel::Decomposition* decomposition)
    : workpiece_(std::move(parts.workpiece)),
      grains_(std::move(parts.grains)),
      probes_(std::move(parts.probes)),
      end_time_(parts.end_time),
      levels_(parts.levels) {
  travel_direction_ = setup::horizontal_travel_direction(grain());
  if (state) {
    workpiece_.particles = std::move(state->particles);
    for (std::size_t k = 0; k < std::min(grains_.size(), state->grains.size()); ++k) {
      grains_[k].contact->restore(std::move(state->grains[k]));
    }
  }
  sph::ExternalForce* external = grain();
  if (grains_.size() > 1) {
    std::vector<contact::GrainContact*> all;
    for (setup::Grain& g : grains_) all.push_back(g.contact.get());
    external = &grain_set_.emplace(std::move(all));
  }
  particle_count_ = workpiece_.particles.size();
  if (decomposition) {
    // A graded block's halos follow each particle's list radius (docs/mpi.md).
    std::vector<double> radii = sph::list_radii(workpiece_.solver, workpiece_.particles.smoothing_length);
    sph::SolverCheckpoint* saved = state ? &state->solver : nullptr;
    decomposition->distribute(workpiece_.particles, external, std::move(radii),
                              saved ? &saved->neighbour_build_positions : nullptr,
                              saved ? &saved->neighbour_build_active : nullptr);
  }
  solver_.emplace(workpiece_.particles, std::move(workpiece_.materials), workpiece_.solver, external, decomposition);
}

void RunModel::start(const io::Checkpoint* state) {
  if (state) {
    solver_->restore(state->solver);
  } else {
    solver_->initialise();
  }
}

namespace {
// The first grain's figure, then the others' added in order (so one grain's is its own, bits and all).
template <class Figure, class Add>
double over_grains(const std::vector<setup::Grain>& grains, Figure figure, Add add) {
  if (grains.empty()) return 0.0;
  double total = figure(*grains.front().contact);
  for (std::size_t k = 1; k < grains.size(); ++k) total = add(total, figure(*grains[k].contact));
  return total;
}
}  // namespace

double RunModel::contact_work() const {
  return over_grains(grains_, [](const contact::GrainContact& g) { return g.contact_work(); }, std::plus<>());
}

double RunModel::spring_energy() const {
  return over_grains(grains_, [](const contact::GrainContact& g) { return g.spring_energy(); }, std::plus<>());
}

double RunModel::peak_penetration() const {
  return over_grains(grains_, [](const contact::GrainContact& g) { return g.peak_penetration(); },
                     [](double a, double b) { return std::max(a, b); });
}

bool RunModel::grain_has_left(std::size_t count) const {
  if (grains_.empty()) return false;
  const double time = solver_->time();
  return std::all_of(grains_.begin(), grains_.end(), [&](const setup::Grain& grain) {
    const contact::GrainContact& g = *grain.contact;
    return g.released() || g.can_meet_no_particle(particles(), count, time, workpiece_.lattice.spacing);
  });
}

DebrisFigures RunModel::debris(std::size_t count) const {
  DebrisFigures d;
  double c_max = 0.0;
  for (std::size_t m = 0; m < solver_->material_count(); ++m)
    c_max = std::max(c_max, solver_->material(m).reference_sound_speed());
  double v_grain = 0.0;  // the fastest grain's
  for (const setup::Grain& g : grains_) v_grain = std::max(v_grain, norm(g.contact->velocity(0.0)));
  constexpr double strain = 0.03, factor = 2.0;
  d.speed_bound = factor * (v_grain + strain * c_max);
  const sph::Particles& p = particles();
  for (std::size_t i = 0; i < count; ++i) {
    const double speed = norm(p.velocity[i]);
    d.fastest = std::max(d.fastest, speed);
    if (speed > d.speed_bound) ++d.fast;
  }
  return d;
}

std::uint64_t CoarseDamage::total_damaged() const {
  std::uint64_t n = 0;
  for (const std::uint64_t d : damaged) n += d;
  return n;
}

std::vector<GrooveBins> RunModel::groove(std::size_t count) const {
  const contact::GrainContact* g = grain();
  if (!g) return {};
  const geometry::Lattice& l = workpiece_.lattice;
  const double lx = static_cast<double>(l.nx) * l.spacing, ly = static_cast<double>(l.ny) * l.spacing;
  std::vector<GrooveBins> out;
  for (const GrooveStation& s : groove_stations(g->position(0.0), g->position(solver_->time()), lx, ly)) {
    out.push_back(groove_bins(particles(), count, s, l.spacing, solver_->kernel().h(), std::hypot(lx, ly)));
  }
  return out;
}

CoarseDamage RunModel::coarse_damage(std::size_t count) const {
  CoarseDamage d;
  const int levels = levels_;
  if (levels <= 1) return d;
  d.damaged.assign(static_cast<std::size_t>(levels - 1), 0);
  d.eroded.assign(static_cast<std::size_t>(levels - 1), 0);
  d.max_damage.assign(static_cast<std::size_t>(levels - 1), 0.0);
  const sph::Particles& p = particles();
  const double fine_h = solver_->kernel().h();
  const sph::NeighbourList& lists = solver_->neighbours();
  for (std::size_t i = 0; i < count; ++i) {
    const int level = setup::level_of(p.smoothing_length[i], fine_h);
    if (level == 0 && p.state[i].damage > 0.0 && !p.is_eroded(i)) {
      const std::span<const std::uint32_t> js = lists.of(i);
      d.damaged_at_fine_edge += std::any_of(js.begin(), js.end(), [&](std::uint32_t j) {
        return p.smoothing_length[j] != p.smoothing_length[i];
      });
    }
    if (level < 1 || level >= levels) continue;
    const auto l = static_cast<std::size_t>(level - 1);
    if (p.state[i].damage > 0.0) ++d.damaged[l];
    d.max_damage[l] = std::max(d.max_damage[l], p.state[i].damage);
    if (p.is_eroded(i)) ++d.eroded[l];
  }
  return d;
}

}  // namespace scribesph::driver
