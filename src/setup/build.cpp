#include "setup/build.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "geometry/fibers.hpp"
#include "geometry/porosity.hpp"
#include "material/registry.hpp"
#include "setup/census.hpp"
#include "setup/grading.hpp"
#include "setup/grain.hpp"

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

// The face bits of a graded cube: those of the fine cells at its corners (a cube on a face has its
// corners there; one reaching into the front face's lower half counts as on it).
std::uint8_t cube_faces(const geometry::GradedLattice& g, const geometry::GradedCell& cell) {
  const std::size_t side = std::size_t{1} << cell.level;
  const std::size_t k0 = g.fine.nz - cell.d - side;  // the lowest fine layer, counted from the bottom
  std::uint8_t bits = 0;
  for (const std::size_t i : {std::size_t{cell.i}, cell.i + side - 1})
    for (const std::size_t j : {std::size_t{cell.j}, cell.j + side - 1})
      for (const std::size_t k : {k0, k0 + side - 1}) bits |= geometry::face_bits(g.fine, i, j, k);
  return bits;
}

// A graded block's particles (docs/grading.md): the cubes' centres, face bits and levels. The grain
// sets the default fine box, so it is built here against a stand-in of the block's corners.
void graded_points(const Case& c, std::vector<Vec3>& points,
                   std::vector<std::uint8_t>& faces, std::vector<std::uint8_t>& levels) {
  const WorkpieceSettings& wp = c.workpiece;
  if (wp.fibers || (wp.porosity && wp.porosity->volume_fraction > 0.0)) {
    throw InputError(fmt::format("{}: workpiece.grading.levels: a graded block has one material for now: fibres "
                                 "and pores on the levels (and the homogenised material of the coarse ones) come "
                                 "next (docs/grading.md, \"Order of work\", step 4)",
                                 c.source));
  }
  std::optional<Grain> grain;
  double end = 0.0;
  if (c.grain && !(wp.grading->fine_min && wp.grading->fine_max)) {  // the default box: the grain's cut
    grain.emplace(build_grain(c, stand_in_workpiece(c, census_workpiece(c))));
    end = run_end_time(c, grain->contact.get());
  }
  const FineBox box = fine_box(c, grain ? &grain->geometry : nullptr, grain ? grain->contact.get() : nullptr, end);
  const geometry::GradedLattice g = graded_lattice(c, box);
  points.reserve(g.size());
  faces.reserve(g.size());
  levels.reserve(g.size());
  for (const geometry::GradedCell& cell : g.cells) {
    points.push_back(g.centre(cell));
    faces.push_back(cube_faces(g, cell));
    levels.push_back(cell.level);
  }
}
// The particles' positions, face bits and (graded) levels of the block.
void block_points(const Case& c, const geometry::Lattice& lattice, std::vector<Vec3>& points,
                  std::vector<std::uint8_t>& faces, std::vector<std::uint8_t>& levels) {
  if (c.workpiece.levels() > 1) {
    graded_points(c, points, faces, levels);
    return;
  }
  points = geometry::positions(lattice);
  faces = geometry::face_groups(lattice);
}

// workpiece.initial_velocity, or that of the last velocity region holding x (counted in `hits`).
Vec3 initial_velocity(const WorkpieceSettings& wp, const Vec3& x, std::vector<std::size_t>& hits) {
  Vec3 v = wp.initial_velocity;
  for (std::size_t r = 0; r < wp.velocity_regions.size(); ++r) {
    const VelocityRegion& region = wp.velocity_regions[r];
    if (inside_box(x, region.min, region.max)) {
      v = region.velocity;
      ++hits[r];
    }
  }
  return v;
}
}  // namespace

Workpiece build_workpiece(const Case& c) {
  Workpiece w;
  const WorkpieceSettings& wp = c.workpiece;

  for (const MaterialSettings& m : c.materials) w.material_names.push_back(m.name);
  w.materials = material_models(c);
  const std::size_t matrix = material_index(w.material_names, wp.material, "workpiece.material", c.source);

  w.lattice = geometry::make_lattice(wp.size, wp.spacing);
  std::vector<Vec3> points;
  std::vector<std::uint8_t> faces, levels;  // levels: empty for the uniform block
  block_points(c, w.lattice, points, faces, levels);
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
  const double h = c.solver.smoothing_factor * wp.spacing;  // the solver's, bit for bit
  std::vector<std::size_t> region_hits(wp.velocity_regions.size(), 0);
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!keep[i]) continue;
    const std::size_t mat = in_fiber[i] ? fiber_material : matrix;
    const material::Model& model = *w.materials[mat];
    p.position[k] = points[i];
    p.velocity[k] = initial_velocity(wp, points[i], region_hits);
    if (levels.empty()) {
      p.mass[k] = model.reference_density() * cell_volume;
      p.smoothing_length[k] = h;
    } else {
      const double side = std::ldexp(1.0, levels[i]);  // fine spacings
      p.mass[k] = model.reference_density() * (cell_volume * (side * side * side));
      p.smoothing_length[k] = h * side;
    }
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
