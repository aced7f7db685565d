#pragma once
// The grain against the block's supports: whether a case's grain, on its prescribed path, comes
// close enough to a fixed face (workpiece.fixed) to crush the last particle layers against it.
//
// The grain is rigid and its path prescribed, and fixed particles never move, so this is decided
// before the run from the lattice: the grain's surface is sampled along the path every quarter
// spacing of travel from t = 0 to the run's end (at most 2000 samples), and each fixed lattice point
// inside the swept box is tested against the grain's signed distance (only the face layers are
// walked; a face finer than 200 points per axis there is sampled at that stride, so that `info`
// stays quick on a model too large to build). A fixed particle is reached when
//   - the grain touches it: the particle's centre is inside the grain (signed distance below
//     `fixed_face_touch` = 0 spacings), where the penalty contact acts: a rigid grain pressing on a
//     particle that cannot move; or
//   - the grain moves out of the block through its face (the velocity has a component along the
//     face's outward normal: the back face for a scribe along +x, the bottom for an indentation) and
//     comes within `fixed_face_approach` = 1 spacing of it: its surface is at the centres of the last
//     mobile layer, which it then ploughs into the support. Such runs reached over ten times the
//     cut's force and threw failed particles off at kilometres per second (docs/running.md).
// A grain passing along a fixed face (the side faces of a scribe, the front face's lower half under
// the grain's way in) may come closer than the second distance: the material beside it is pushed
// sideways or down, not into the support. The set-up refuses a
// case whose grain reaches a fixed particle (InputError naming workpiece.fixed and the face). A run
// that passes the check cannot meet a fixed particle: the check is the guard.
#include <cstdint>
#include <optional>

#include "contact/grain_contact.hpp"
#include "core/vec3.hpp"
#include "geometry/lattice.hpp"
#include "setup/case.hpp"

namespace scribesph::setup {

// In spacings (above).
inline constexpr double fixed_face_touch = 0.0;
inline constexpr double fixed_face_approach = 1.0;

struct FixedFaceReach {
  geometry::FaceBit face;  // the fixed face of the particle reached
  Vec3 particle;           // its lattice position (m)
  double time = 0.0;       // s, the first sample at which the grain is within the clearance
  double travel = 0.0;     // m along the path then
  double clearance = 0.0;  // m, the distance that applied (touch or approach)
};

// The first point of the path in [0, end_time] at which the grain reaches (above) a lattice point on
// one of the faces of `fixed_mask`; nullopt if none does.
std::optional<FixedFaceReach> fixed_face_reach(const contact::GrainContact& grain, const geometry::Lattice& lattice,
                                               std::uint8_t fixed_mask, double end_time);

// Throws InputError naming c.source and workpiece.fixed when the grain reaches a fixed face:
// which face, where, after how much travel.
void check_fixed_faces(const Case& c, const geometry::Lattice& lattice, const contact::GrainContact& grain,
                       double end_time);

}  // namespace scribesph::setup
