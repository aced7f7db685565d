#pragma once
// Inside the grain's set-up (setup/grain.cpp): the paths other than the straight scribe, each
// placed and checked against the block (docs/case-file.md [tool], docs/contact.md).
#include <string>
#include <string_view>

#include "contact/grain_path.hpp"
#include "geometry/grain_shapes.hpp"
#include "setup/case.hpp"

namespace scribesph::setup {

// The messages of the grain's set-up (grain.cpp and grain_paths.cpp): InputError
// "<file>: tool.<key>: <reason>" (tools[k].<key> for a grain of [[tools]]), and lengths and points
// in micrometres for them.
[[noreturn]] void fail(const GrainKeys& source, std::string_view key, const std::string& reason);
std::string um(double metres);
std::string um(const Vec3& p);

// Every plan moves the path it places by `lateral` along +y (Case::continuation's lateral_shift: a
// continued pass beside the first groove).
//
// A path with the travel figures of setup::Grain (path length from t = 0 to first contact, and from
// there to where the grain leaves the block, or to the turn of an indentation).
struct PathPlan {
  contact::GrainPath path;
  double travel_to_block = 0.0;
  double travel_through_block = 0.0;
};

// An indentation (is_indentation(t)): along tool.direction at tool.speed from tool.start, or from
// start_gap above the middle of the top face, down to z = -depth_of_cut, then tool.hold at rest and
// back at the same speed if tool.unload. InputError (naming `source` and the key) for a turn below
// the block's bottom, a start at or below the turning depth, or a turn beside the block.
PathPlan plan_indentation(const GrainSettings& t, const GrainKeys& source, const Vec3& block_lo,
                          const Vec3& block_hi, double lateral);

// The wheel's arc (tool.path = "arc"): the lowest point of the reference point's path under the
// middle of the top face (x = Lx/2, y = 0) at z = -depth_of_cut, and t = 0 when the grain's part below
// z = 0 is start_gap in front of the face x = 0 (contact::GrainPath, arc). InputError when the
// lowest point misses the block or the grain never reaches it.
PathPlan plan_arc(const GrainSettings& t, const GrainKeys& source, const geometry::GrainGeometry& g,
                  const Vec3& block_lo, const Vec3& block_hi, double lateral);

}  // namespace scribesph::setup
