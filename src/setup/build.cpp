#include "setup/build.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "geometry/fibers.hpp"
#include "geometry/jitter.hpp"
#include "geometry/porosity.hpp"
#include "material/homogenise.hpp"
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

// A graded block's particles (docs/grading.md): the cubes' centres, face bits and levels.
geometry::GradedLattice graded_points(const Case& c, std::vector<Vec3>& points, std::vector<std::uint8_t>& faces,
                                      std::vector<std::uint8_t>& levels) {
  geometry::GradedLattice g = graded_layout(c).lattice;
  points.reserve(g.size());
  faces.reserve(g.size());
  levels.reserve(g.size());
  for (const geometry::GradedCell& cell : g.cells) {
    points.push_back(g.centre(cell));
    faces.push_back(cube_faces(g, cell));
    levels.push_back(cell.level);
  }
  return g;
}
// The particles' positions, face bits and (graded) levels of the block, and a graded block's layout.
std::optional<geometry::GradedLattice> block_points(const Case& c, const geometry::Lattice& lattice,
                                                    std::vector<Vec3>& points, std::vector<std::uint8_t>& faces,
                                                    std::vector<std::uint8_t>& levels) {
  if (c.workpiece.levels() > 1) return graded_points(c, points, faces, levels);
  points = geometry::positions(lattice);
  faces = geometry::face_groups(lattice);
  return std::nullopt;
}

// Where the fibres are and which points the pores cut (1 = kept), in the order of the points.
struct Phases {
  std::vector<std::uint8_t> in_fiber, keep;
  std::size_t fiber_material = 0;
};

// The homogenised material of a graded block's coarse levels (material/homogenise.hpp): the Hill
// mean of the fibre fraction of the solid, then the pores' fraction of the whole, both counted on
// the fine lattice (`fine_keep`: make_pores' flags, empty without pores).
std::unique_ptr<material::Model> homogenised(const Case& c, const Workpiece& w, const geometry::FiberLayout* layout,
                                             std::size_t fiber_material, std::size_t matrix,
                                             const std::vector<std::uint8_t>& fine_keep) {
  const geometry::Lattice& lattice = w.lattice;
  const double all = static_cast<double>(lattice.size());
  double fibers = layout ? static_cast<double>(geometry::count_in_fibers(*layout, lattice)) : 0.0;
  double removed = 0.0;
  if (!fine_keep.empty()) {
    for (std::size_t k = 0; k < lattice.nz; ++k)
      for (std::size_t j = 0; j < lattice.ny; ++j)
        for (std::size_t i = 0; i < lattice.nx; ++i) {
          if (fine_keep[lattice.index(i, j, k)]) continue;
          removed += 1.0;
          if (layout && layout->contains(lattice.position(i, j, k))) fibers -= 1.0;
        }
  }
  const material::ElasticModuli m = material::moduli_of(*w.materials[matrix]);
  material::ElasticModuli mix =
      layout ? material::hill_moduli(material::moduli_of(*w.materials[fiber_material]), m, fibers / (all - removed)) : m;
  if (removed > 0.0) mix = material::with_spherical_pores(mix, removed / all);
  return with_source(c.source + ": materials." + c.workpiece.material,
                     [&] { return material::homogenised_model(*w.materials[matrix], mix); });
}

Phases place_phases(const Case& c, Workpiece& w, const std::vector<Vec3>& points,
                    const std::vector<std::uint8_t>& levels, const geometry::GradedLattice* g, std::size_t matrix) {
  const WorkpieceSettings& wp = c.workpiece;
  Phases ph{std::vector<std::uint8_t>(points.size(), 0), std::vector<std::uint8_t>(points.size(), 1), matrix};
  std::optional<geometry::FiberLayout> layout;
  if (wp.fibers) {
    ph.fiber_material = material_index(w.material_names, wp.fibers->material, "workpiece.fibers.material", c.source);
    layout = with_source(c.source, [&] { return geometry::make_fiber_layout(*wp.fibers, w.lattice); });
    w.fiber_ratio = geometry::fiber_ratio(*layout, w.lattice);
  }
  const geometry::FiberLayout* fibers = layout ? &*layout : nullptr;
  LevelPhases on_levels = g ? level_phases(wp, fibers, *g) : LevelPhases{};
  w.resolved_levels = on_levels.resolved_levels;
  const auto resolved = [&](std::size_t i) { return levels.empty() || levels[i] < w.resolved_levels; };
  if (fibers && !g) {
    for (std::size_t i = 0; i < points.size(); ++i) ph.in_fiber[i] = fibers->contains(points[i]);
  } else if (fibers) {
    for (std::size_t i = 0; i < points.size(); ++i) ph.in_fiber[i] = resolved(i) && on_levels.fiber[i];
  }
  geometry::PorosityResult pores;
  if (wp.porosity && wp.porosity->volume_fraction > 0.0) {
    pores = with_source(c.source, [&] { return geometry::make_pores(*wp.porosity, w.lattice, fibers); });
    if (levels.empty()) {
      ph.keep = pores.keep;
    } else {
      const std::vector<std::uint8_t> outside = geometry::outside_pores(pores.centres, wp.porosity->pore_diameter, points);
      for (std::size_t i = 0; i < points.size(); ++i) ph.keep[i] = !resolved(i) || outside[i];
    }
    for (std::uint8_t k : ph.keep) w.pores_removed += (k == 0);
  }
  const bool coarse_left = g && w.resolved_levels < g->levels &&
                           std::any_of(levels.begin(), levels.end(), [&](std::uint8_t l) { return l >= w.resolved_levels; });
  if (coarse_left && (fibers || !pores.keep.empty())) {
    w.materials.push_back(homogenised(c, w, fibers, ph.fiber_material, matrix, pores.keep));
    w.material_names.push_back(wp.material + (fibers ? "+" + wp.fibers->material : "") + (pores.keep.empty() ? "" : "+pores"));
    w.homogenised_material = w.materials.size() - 1;
  }
  return ph;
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
  const std::optional<geometry::GradedLattice> graded = block_points(c, w.lattice, points, faces, levels);
  const std::uint8_t fixed_mask = geometry::face_mask_from_names(wp.fixed, "workpiece.fixed");
  const Phases phases = place_phases(c, w, points, levels, graded ? &*graded : nullptr, matrix);
  const std::vector<std::uint8_t>& keep = phases.keep;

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
    const std::size_t mat = !levels.empty() && levels[i] >= w.resolved_levels && w.homogenised_material
                                ? *w.homogenised_material
                                : (phases.in_fiber[i] ? phases.fiber_material : matrix);
    const material::Model& model = *w.materials[mat];
    p.position[k] = points[i];
    p.velocity[k] = initial_velocity(wp, points[i], region_hits);
    if (wp.jitter && wp.jitter->amplitude > 0.0) {
      const double spacing = levels.empty() ? wp.spacing : std::ldexp(wp.spacing, levels[i]);
      p.position[k] += geometry::jitter_displacement(*wp.jitter, i, spacing);
    }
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
