#include "setup/grading.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.hpp"
#include "setup/build.hpp"
#include "setup/grain.hpp"

namespace scribesph::setup {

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
  for (const double t : times) {
    const std::optional<SweptBox> b = box_at(t);
    if (!b) continue;
    if (!swept) {
      swept = b;
      continue;
    }
    for (int a = 0; a < 3; ++a) {
      swept->min[a] = std::min(swept->min[a], b->min[a]);
      swept->max[a] = std::max(swept->max[a], b->max[a]);
    }
  }
  return swept;
}

FineBox fine_box(const Case& c, const geometry::GrainGeometry* geometry, const contact::GrainContact* grain,
                 double end_time) {
  const GradingSettings g = c.workpiece.grading.value_or(GradingSettings{});
  if (g.fine_min && g.fine_max) return {*g.fine_min, *g.fine_max, false};
  if (grain == nullptr || geometry == nullptr) {
    throw InputError(fmt::format("{}: workpiece.grading.fine_min: missing; a case without [tool] has no swept "
                                 "volume to refine around: give fine_min and fine_max",
                                 c.source));
  }
  const double spacing = c.workpiece.spacing;
  const std::optional<SweptBox> swept = swept_cut_box(*geometry, *grain, end_time, spacing);
  if (!swept) {
    throw InputError(fmt::format("{}: workpiece.grading.fine_min: missing, and the grain never goes below the "
                                 "block's top in this run: give fine_min and fine_max",
                                 c.source));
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

geometry::GradedLattice graded_lattice(const Case& c, const FineBox& box) {
  const GradingSettings g = c.workpiece.grading.value_or(GradingSettings{});
  const geometry::Lattice fine = geometry::make_lattice(c.workpiece.size, c.workpiece.spacing);
  return with_source(c.source, [&] { return geometry::make_graded_lattice(fine, g.levels, box.min, box.max, g.layers); });
}

}  // namespace scribesph::setup
