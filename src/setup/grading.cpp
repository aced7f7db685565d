#include "setup/grading.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "setup/build.hpp"
#include "setup/census.hpp"
#include "setup/grain.hpp"

namespace scribesph::setup {

namespace {
// `box` grown to hold `more` (nothing to hold: unchanged; an empty box: `more`).
void join(std::optional<SweptBox>& box, const std::optional<SweptBox>& more) {
  if (!more) return;
  if (!box) {
    box = more;
    return;
  }
  for (int a = 0; a < 3; ++a) {
    box->min[a] = std::min(box->min[a], more->min[a]);
    box->max[a] = std::max(box->max[a], more->max[a]);
  }
}
}  // namespace

std::optional<SweptBox> swept_cut_box(const geometry::GrainGeometry& geometry, const contact::GrainContact& grain,
                                      double end_time, double spacing) {
  const std::vector<double> times = path_sample_times(grain.path(), end_time, 0.25 * spacing);
  const geometry::Box bounds = geometry::bounding_box(geometry.mesh);
  const Vec3 axes[2] = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}};
  std::optional<SweptBox> swept;
  // The box of the part below the top at one sample; nullopt when no part is below it.
  auto box_at = [&](double t) -> std::optional<SweptBox> {
    const Vec3 tr = grain.translation(t);
    const double top = -tr.z;  // the block's top z = 0 in the grain frame
    if (!(bounds.min.z < top)) return std::nullopt;
    SweptBox b;
    for (int a = 0; a < 2; ++a) {
      const std::optional<double> hi = front_along(geometry, top, axes[a]);
      const std::optional<double> lo = front_along(geometry, top, -1.0 * axes[a]);
      if (!hi || !lo) return std::nullopt;
      b.max[a] = *hi + tr[a];
      b.min[a] = -*lo + tr[a];
    }
    b.min.z = bounds.min.z + tr.z;
    b.max.z = 0.0;
    return b;
  };
  for (const double t : times) join(swept, box_at(t));
  return swept;
}

FineBox fine_box(const Case& c, std::span<const GrainCut> grains, double end_time) {
  const GradingSettings g = c.workpiece.grading.value_or(GradingSettings{});
  if (g.fine_min && g.fine_max) return {*g.fine_min, *g.fine_max, false};
  if (grains.empty()) {
    throw InputError(fmt::format("{}: workpiece.grading.fine_min: missing; a case without [tool] has no swept "
                                 "volume to refine around: give fine_min and fine_max",
                                 c.source));
  }
  const double spacing = c.workpiece.spacing;
  std::optional<SweptBox> swept;  // of every grain's cut together
  for (const GrainCut& grain : grains) {
    join(swept, swept_cut_box(*grain.geometry, *grain.contact, end_time, spacing));
  }
  if (!swept) {
    throw InputError(fmt::format("{}: workpiece.grading.fine_min: missing, and {} goes below the block's top in "
                                 "this run: give fine_min and fine_max",
                                 c.source, grains.size() == 1 ? "the grain never" : "no grain ever"));
  }
  const double margin =
      g.margin.value_or(geometry::default_margin_smoothing_lengths * c.solver.smoothing_factor * spacing);
  const Vec3 block_min{0.0, -0.5 * c.workpiece.size.y, -c.workpiece.size.z};
  const Vec3 block_max{c.workpiece.size.x, 0.5 * c.workpiece.size.y, 0.0};
  FineBox box{swept->min, swept->max, true};
  for (int a = 0; a < 3; ++a) {
    box.min[a] = std::clamp(swept->min[a] - margin, block_min[a], block_max[a]);
    box.max[a] = std::clamp(swept->max[a] + margin, block_min[a], block_max[a]);
  }
  return box;
}

FineBox fine_box(const Case& c, const geometry::GrainGeometry* geometry, const contact::GrainContact* grain,
                 double end_time) {
  if (grain == nullptr || geometry == nullptr) return fine_box(c, std::span<const GrainCut>(), end_time);
  const GrainCut cut{geometry, grain};
  return fine_box(c, std::span<const GrainCut>(&cut, 1), end_time);
}

geometry::GradedLattice graded_lattice(const Case& c, const FineBox& box) {
  const GradingSettings g = c.workpiece.grading.value_or(GradingSettings{});
  const geometry::Lattice fine = geometry::make_lattice(c.workpiece.size, c.workpiece.spacing);
  return with_source(c.source, [&] { return geometry::make_graded_lattice(fine, g.levels, box.min, box.max, g.layers); });
}

namespace {
// The fine cells of a cube inside a fibre.
std::size_t fine_cells_in_fibers(const geometry::FiberLayout& layout, const geometry::GradedLattice& g,
                                 const geometry::GradedCell& cell) {
  const std::size_t side = std::size_t{1} << cell.level;
  const std::size_t k0 = g.fine.nz - cell.d - side;  // the lowest fine layer, counted from the bottom
  std::size_t in = 0;
  for (std::size_t k = k0; k < k0 + side; ++k)
    for (std::size_t j = cell.j; j < cell.j + side; ++j)
      for (std::size_t i = cell.i; i < cell.i + side; ++i) in += layout.contains(g.fine.position(i, j, k));
  return in;
}

// Levels 1 .. that the spacing alone lets resolve the fibres and pores (before the ratio check).
int geometric_levels(const WorkpieceSettings& wp, const geometry::FiberLayout* layout, const geometry::GradedLattice& g) {
  const bool pores = wp.porosity && wp.porosity->volume_fraction > 0.0;
  const double slack = 1.0 + 1e-9;  // a spacing equal to the limit resolves (2 um of gap at 2 um)
  for (int l = 1; l < g.levels; ++l) {
    const double s = g.spacing(l);
    if (pores && !(s * min_cells_across <= wp.porosity->pore_diameter * slack)) return l;
    if (!layout) continue;
    const double d = 2.0 * layout->radius;
    if (!(s * min_cells_across <= d * slack) || !(s <= (layout->pitch - d) * slack)) return l;
  }
  return g.levels;
}
}  // namespace

FiberCubes fiber_cubes(const geometry::FiberLayout& layout, const geometry::GradedLattice& g, int levels) {
  struct Partial {
    std::size_t cell;
    std::size_t in;   // fine cells in a fibre
    double distance;  // of the centre from the nearest axis
  };
  FiberCubes out{std::vector<std::uint8_t>(g.size(), 0), std::vector<LevelFiberRatio>(static_cast<std::size_t>(levels))};
  std::vector<std::vector<Partial>> partial(static_cast<std::size_t>(levels));
  std::vector<std::size_t> target(partial.size(), 0), placed(partial.size(), 0);
  for (std::size_t n = 0; n < g.size(); ++n) {
    const geometry::GradedCell& cell = g.cells[n];
    if (cell.level == 0) {
      out.fiber[n] = layout.contains(g.centre(cell));
      continue;
    }
    if (cell.level >= levels) continue;
    ++out.ratios[cell.level].cubes;
    const std::size_t volume = std::size_t{1} << (3 * cell.level), in = fine_cells_in_fibers(layout, g, cell);
    target[cell.level] += in;
    if (in == volume) {
      out.fiber[n] = 1;
      placed[cell.level] += volume;
    } else if (in > 0) {
      partial[cell.level].push_back({n, in, layout.distance_to_nearest_axis(g.centre(cell))});
    }
  }
  for (std::size_t l = 1; l < partial.size(); ++l) {
    std::vector<Partial>& cubes = partial[l];
    std::sort(cubes.begin(), cubes.end(), [](const Partial& a, const Partial& b) {
      return a.in != b.in ? a.in > b.in : (a.distance != b.distance ? a.distance < b.distance : a.cell < b.cell);
    });
    const std::size_t volume = std::size_t{1} << (3 * l);
    for (const Partial& c : cubes) {
      if (!(2 * placed[l] + volume < 2 * target[l])) break;  // one more cube would overshoot by more
      out.fiber[c.cell] = 1;
      placed[l] += volume;
    }
    LevelFiberRatio& r = out.ratios[l];
    if (r.cubes == 0) continue;
    const double all = static_cast<double>(r.cubes * volume);
    r.by_cubes = static_cast<double>(placed[l]) / all;
    r.by_fine_cells = static_cast<double>(target[l]) / all;
  }
  return out;
}

GradedLayout graded_layout(const Case& c) {
  const WorkpieceSettings& wp = c.workpiece;
  std::vector<Grain> grains;
  std::vector<GrainCut> cuts;
  double end = 0.0;
  if (!c.grains.empty() && !(wp.grading && wp.grading->fine_min && wp.grading->fine_max)) {  // the grains' cuts
    grains = build_grains(c, stand_in_workpiece(c, census_workpiece(c)));
    for (const Grain& g : grains) cuts.push_back({&g.geometry, g.contact.get()});
    end = run_end_time(c, grain_contacts(grains));
  }
  GradedLayout layout;
  layout.box = fine_box(c, cuts, end);
  layout.lattice = graded_lattice(c, layout.box);
  return layout;
}

LevelPhases level_phases(const WorkpieceSettings& wp, const geometry::FiberLayout* layout,
                         const geometry::GradedLattice& g) {
  LevelPhases ph;
  ph.resolved_levels = geometric_levels(wp, layout, g);
  if (!layout) return ph;
  FiberCubes cubes = fiber_cubes(*layout, g, ph.resolved_levels);
  ph.fiber = std::move(cubes.fiber);
  for (int l = 1; l < ph.resolved_levels; ++l) {
    const LevelFiberRatio& r = cubes.ratios[static_cast<std::size_t>(l)];
    if (std::abs(r.by_cubes - r.by_fine_cells) > fiber_ratio_tolerance * r.by_fine_cells) {
      ph.resolved_levels = l;
      break;
    }
  }
  return ph;
}

}  // namespace scribesph::setup
