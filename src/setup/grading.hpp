#pragma once
// The graded block of a case ([workpiece.grading], docs/grading.md): where the fine box is and the
// layout of the levels around it (geometry::make_graded_lattice).
//
// The fine box is workpiece.grading.fine_min .. fine_max when given. Otherwise it is the volume the
// grain's cutting part sweeps over the run: at each sample of the path (a quarter fine spacing of
// travel, at most 2000 samples, from t = 0 to the run's end), the extent along ±x and ±y of the part
// of the grain below the block's top (setup::front_along: exact for the sphere, the mesh's vertices
// and edge crossings otherwise) and its lowest point; the union of those boxes, grown by `margin`
// (default geometry::default_margin_smoothing_lengths fine smoothing lengths) on every side and
// clipped to the block. The part above the top is left out: it meets only material that has come up
// out of the fine zone.
#include <optional>

#include "contact/grain_contact.hpp"
#include "core/vec3.hpp"
#include "geometry/graded_lattice.hpp"
#include "geometry/grain_shapes.hpp"
#include "setup/case.hpp"

namespace scribesph::setup {

struct FineBox {
  Vec3 min, max;           // m, block coordinates
  bool from_grain = false;  // the default: the grain's swept volume grown by the margin
};

// The box swept by the part of the grain below the block's top z = 0 over [0, end_time] (above),
// not grown and not clipped; nullopt when the grain is never below the top.
struct SweptBox {
  Vec3 min, max;
};
std::optional<SweptBox> swept_cut_box(const geometry::GrainGeometry& geometry, const contact::GrainContact& grain,
                                      double end_time, double spacing);

// The case's fine box (above). Throws InputError naming c.source and workpiece.grading.fine_min
// for a case without a grain and without a fine box, or a grain that never cuts the block.
FineBox fine_box(const Case& c, const geometry::GrainGeometry* geometry, const contact::GrainContact* grain,
                 double end_time);

// The layout of the case's block: make_graded_lattice of the uniform lattice at workpiece.spacing
// around fine_box, with workpiece.grading's levels and layers (one level without a [workpiece.grading]).
geometry::GradedLattice graded_lattice(const Case& c, const FineBox& box);

}  // namespace scribesph::setup
