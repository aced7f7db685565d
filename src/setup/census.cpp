#include "setup/census.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "core/error.hpp"
#include "geometry/fibers.hpp"
#include "geometry/porosity.hpp"

namespace scribesph::setup {

std::size_t WorkpieceCensus::on_face(std::uint8_t bit) const {
  std::size_t n = 0;
  for (std::size_t bits = 0; bits < by_faces.size(); ++bits)
    if (bits & bit) n += by_faces[bits];
  return n;
}

namespace {

// The fastest initial speed a particle can have, after checking that every velocity region holds
// particles (build_workpiece's error, the same words).
double fastest_initial_speed(const Case& c, const geometry::Lattice& lattice) {
  double fastest = norm(c.workpiece.initial_velocity);
  for (std::size_t r = 0; r < c.workpiece.velocity_regions.size(); ++r) {
    const VelocityRegion& region = c.workpiece.velocity_regions[r];
    if (geometry::count_in_box(lattice, region.min, region.max) == 0) {
      throw InputError(fmt::format("{}: workpiece.velocity_region[{}]: the box contains no particle", c.source, r));
    }
    fastest = std::max(fastest, norm(region.velocity));
  }
  return fastest;
}

}  // namespace

WorkpieceCensus census_workpiece(const Case& c) {
  WorkpieceCensus w;
  const WorkpieceSettings& wp = c.workpiece;
  for (const MaterialSettings& m : c.materials) w.material_names.push_back(m.name);
  const std::vector<std::unique_ptr<material::Model>> models = material_models(c);
  const std::size_t matrix = material_index(w.material_names, wp.material, "workpiece.material", c.source);

  w.lattice = geometry::make_lattice(wp.size, wp.spacing);
  w.by_faces = geometry::face_bit_counts(w.lattice);
  const std::uint8_t fixed_mask = geometry::face_mask_from_names(wp.fixed, "workpiece.fixed");

  std::size_t in_fibers = 0;
  std::size_t fiber_material = matrix;
  std::optional<geometry::FiberLayout> layout;
  if (wp.fibers) {
    fiber_material = material_index(w.material_names, wp.fibers->material, "workpiece.fibers.material", c.source);
    layout = with_source(c.source, [&] { return geometry::make_fiber_layout(*wp.fibers, w.lattice); });
    in_fibers = geometry::count_in_fibers(*layout, w.lattice);
    w.fiber_ratio = static_cast<double>(in_fibers) / static_cast<double>(w.lattice.size());
  }
  if (wp.porosity && wp.porosity->volume_fraction > 0.0) {
    const geometry::PoreCensus pores = with_source(
        c.source, [&] { return geometry::census_pores(*wp.porosity, w.lattice, layout ? &*layout : nullptr); });
    w.pores_removed = pores.removed;
    w.exact = pores.exact;
    in_fibers -= std::min(in_fibers, pores.removed_in_fibers);
    for (std::size_t bits = 0; bits < w.by_faces.size(); ++bits)
      w.by_faces[bits] -= std::min(w.by_faces[bits], pores.removed_by_faces[bits]);
  }
  w.particles = w.lattice.size() - std::min(w.lattice.size(), w.pores_removed);
  w.particles_per_material.assign(c.materials.size(), 0);
  w.particles_per_material[fiber_material] += in_fibers;
  w.particles_per_material[matrix] += w.particles - in_fibers;
  w.fixed_particles = w.on_face(fixed_mask);

  const double fastest = fastest_initial_speed(c, w.lattice);
  double sound = 0.0, lightest = std::numeric_limits<double>::infinity();
  for (std::size_t m = 0; m < models.size(); ++m) {
    if (w.particles_per_material[m] == 0) continue;
    sound = std::max(sound, models[m]->reference_sound_speed());
    lightest = std::min(lightest, models[m]->reference_density());
  }
  w.max_signal_speed = sound + fastest;
  w.min_particle_mass = std::isfinite(lightest) ? lightest * wp.spacing * wp.spacing * wp.spacing : 0.0;
  return w;
}

Workpiece stand_in_workpiece(const Case& c, const WorkpieceCensus& census) {
  Workpiece w;
  w.material_names = census.material_names;
  w.materials = material_models(c);
  w.particles_per_material = census.particles_per_material;
  w.lattice = census.lattice;
  w.fiber_ratio = census.fiber_ratio;
  w.pores_removed = census.pores_removed;
  w.fixed_particles = census.fixed_particles;
  w.solver = sph::solver_parameters(c.solver, c.workpiece.spacing);

  std::size_t lightest = 0;
  for (std::size_t m = 0; m < w.materials.size(); ++m) {
    const bool present = w.particles_per_material[m] > 0;
    if (present && (w.particles_per_material[lightest] == 0 ||
                    w.materials[m]->reference_density() < w.materials[lightest]->reference_density()))
      lightest = m;
  }
  const geometry::Lattice& l = census.lattice;
  sph::Particles& p = w.particles;
  p.resize(8);
  for (std::size_t corner = 0; corner < 8; ++corner) {
    p.position[corner] = l.position((corner & 1) ? l.nx - 1 : 0, (corner & 2) ? l.ny - 1 : 0, (corner & 4) ? l.nz - 1 : 0);
    p.mass[corner] = census.min_particle_mass;
    p.density[corner] = p.reference_density[corner] = w.materials[lightest]->reference_density();
    p.material[corner] = static_cast<std::uint16_t>(lightest);
    p.state[corner] = w.materials[lightest]->initial_state();
    p.sound_speed[corner] = w.materials[lightest]->reference_sound_speed();
    p.id[corner] = static_cast<std::uint32_t>(corner);
  }
  return w;
}

}  // namespace scribesph::setup
