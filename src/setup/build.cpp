#include "setup/build.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "geometry/fibers.hpp"
#include "geometry/porosity.hpp"
#include "material/registry.hpp"

namespace scribesph::setup {

std::size_t material_index(const std::vector<std::string>& names, const std::string& name,
                           const std::string& key, const std::string& source) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  throw InputError(fmt::format("{}: {}: material '{}' is not defined under [materials]", source, key, name));
}

std::vector<std::unique_ptr<material::Model>> material_models(const Case& c) {
  std::vector<std::unique_ptr<material::Model>> models;
  for (const MaterialSettings& m : c.materials)
    models.push_back(material::make_model(m.model, m.preset, m.overrides, fmt::format("{}: materials.{}", c.source, m.name)));
  return models;
}

namespace {
bool inside_box(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
}
}  // namespace

Workpiece build_workpiece(const Case& c) {
  Workpiece w;
  const WorkpieceSettings& wp = c.workpiece;
  if (wp.levels() > 1) {
    throw InputError(fmt::format(
        "{}: workpiece.grading.levels: a graded block ({} levels) cannot run yet: the solver has one smoothing "
        "length for all particles (docs/grading.md, \"Order of work\"); `scribesph info` shows its layout; set "
        "levels = 1 to run the uniform block",
        c.source, wp.levels()));
  }

  for (const MaterialSettings& m : c.materials) w.material_names.push_back(m.name);
  w.materials = material_models(c);
  const std::size_t matrix = material_index(w.material_names, wp.material, "workpiece.material", c.source);

  w.lattice = geometry::make_lattice(wp.size, wp.spacing);
  const std::vector<Vec3> points = geometry::positions(w.lattice);
  const std::vector<std::uint8_t> faces = geometry::face_groups(w.lattice);
  const std::uint8_t fixed_mask = geometry::face_mask_from_names(wp.fixed, "workpiece.fixed");

  std::vector<std::uint8_t> in_fiber(points.size(), 0);
  std::size_t fiber_material = matrix;
  std::optional<geometry::FiberLayout> layout;
  if (wp.fibers) {
    fiber_material = material_index(w.material_names, wp.fibers->material, "workpiece.fibers.material", c.source);
    layout = with_source(c.source, [&] { return geometry::make_fiber_layout(*wp.fibers, w.lattice); });
    in_fiber = geometry::fiber_mask(*layout, points);
    w.fiber_ratio = geometry::fiber_ratio(*layout, w.lattice);
  }
  std::vector<std::uint8_t> keep(points.size(), 1);
  if (wp.porosity && wp.porosity->volume_fraction > 0.0) {
    geometry::PorosityResult pores = with_source(
        c.source, [&] { return geometry::make_pores(*wp.porosity, w.lattice, layout ? &*layout : nullptr); });
    keep = std::move(pores.keep);
    w.pores_removed = pores.removed;
  }

  std::size_t n = 0;
  for (std::uint8_t k : keep) n += k;
  sph::Particles& p = w.particles;
  p.resize(n);
  w.particles_per_material.assign(w.materials.size(), 0);
  const double cell_volume = wp.spacing * wp.spacing * wp.spacing;
  std::vector<std::size_t> region_hits(wp.velocity_regions.size(), 0);
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!keep[i]) continue;
    const std::size_t mat = in_fiber[i] ? fiber_material : matrix;
    const material::Model& model = *w.materials[mat];
    p.position[k] = points[i];
    p.velocity[k] = wp.initial_velocity;
    for (std::size_t r = 0; r < wp.velocity_regions.size(); ++r) {
      const VelocityRegion& region = wp.velocity_regions[r];
      if (inside_box(points[i], region.min, region.max)) {
        p.velocity[k] = region.velocity;
        ++region_hits[r];
      }
    }
    p.mass[k] = model.reference_density() * cell_volume;
    p.density[k] = model.reference_density();
    p.reference_density[k] = model.reference_density();
    p.material[k] = static_cast<std::uint16_t>(mat);
    p.state[k] = model.initial_state();
    p.sound_speed[k] = model.reference_sound_speed();
    p.id[k] = static_cast<std::uint32_t>(k);
    p.faces[k] = faces[i];
    p.flags[k] = (faces[i] & fixed_mask) ? sph::flag_fixed : 0;
    if (p.flags[k] & sph::flag_fixed) {
      p.velocity[k] = Vec3{};
      ++w.fixed_particles;
    }
    ++w.particles_per_material[mat];
    ++k;
  }
  for (std::size_t r = 0; r < region_hits.size(); ++r) {
    if (region_hits[r] == 0) {
      throw InputError(fmt::format("{}: workpiece.velocity_region[{}]: the box contains no particle",
                                   c.source, r));
    }
  }
  w.solver = sph::solver_parameters(c.solver, wp.spacing);
  return w;
}

}  // namespace scribesph::setup
