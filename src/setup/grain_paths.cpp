#include "setup/grain_paths.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <string_view>

#include <fmt/format.h>

#include "core/error.hpp"
#include "setup/grain.hpp"

namespace scribesph::setup {

[[noreturn]] void fail(const GrainKeys& source, std::string_view key, const std::string& reason) {
  throw InputError(fmt::format("{}: {}.{}: {}", source.file, source.table, key, reason));
}

std::string um(double metres) { return fmt::format("{:.6g} um", metres * 1e6); }
std::string um(const Vec3& p) { return fmt::format("[{}, {}, {}]", um(p.x), um(p.y), um(p.z)); }

namespace {

// The first t in (lo, hi] at which `holds` is true, for a predicate false at lo and true at hi that
// changes once in between (bisection to the last bit).
template <class Predicate>
double first_true(Predicate holds, double lo, double hi) {
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (holds(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

PathPlan plan_indentation(const GrainSettings& t, const GrainKeys& source, const Vec3& block_lo,
                          const Vec3& block_hi, double lateral) {
  const Vec3 velocity = grain_velocity(t, source);
  const Vec3 d = velocity / t.speed;
  const Vec3 centre{0.5 * (block_lo.x + block_hi.x), 0.0, block_hi.z};
  // Without a start, the reference point (the lowest point) starts start_gap above the top face,
  // on the path through its middle.
  const Vec3 start = (t.start ? *t.start : centre - d * (t.start_gap / -d.z)) + Vec3{0.0, lateral, 0.0};
  const double z_turn = block_hi.z - t.depth_of_cut;
  if (!(z_turn > block_lo.z)) {
    fail(source, "depth_of_cut",
         fmt::format("the grain would turn at z = {}, at or below the block's bottom z = {}", um(z_turn), um(block_lo.z)));
  }
  if (!(start.z > z_turn)) {
    fail(source, "start",
         fmt::format("the grain starts at z = {}, at or below the depth where it turns (z = -depth_of_cut = {})",
                     um(start.z), um(z_turn)));
  }
  const double turn_time = (start.z - z_turn) / -velocity.z;
  const Vec3 turn = start + velocity * turn_time;
  if (turn.x < block_lo.x || turn.x > block_hi.x || turn.y < block_lo.y || turn.y > block_hi.y) {
    fail(source, t.start ? "start" : "direction",
         fmt::format("the grain's path from {} along [{:.4g}, {:.4g}, {:.4g}] reaches its depth at {}, beside the "
                     "block (x in [{}, {}], y in [{}, {}]): it never indents it",
                     um(start), d.x, d.y, d.z, um(turn), um(block_lo.x), um(block_hi.x), um(block_lo.y),
                     um(block_hi.y)));
  }
  // First contact when the lowest point reaches the top surface.
  const double contact_time = std::max(0.0, (start.z - block_hi.z) / -velocity.z);
  return {contact::IndentationPath{start, velocity, turn_time, t.hold, t.unload}, t.speed * contact_time,
          t.speed * (turn_time - contact_time)};
}

PathPlan plan_arc(const GrainSettings& t, const GrainKeys& source, const geometry::GrainGeometry& g,
                  const Vec3& block_lo, const Vec3& block_hi, double lateral) {
  const double radius = t.wheel_radius.value_or(0.0);
  const Vec3 lowest{0.5 * (block_lo.x + block_hi.x), lateral, block_hi.z - t.depth_of_cut};
  if (!(lowest.z < block_hi.z) || !(lowest.z > block_lo.z)) {
    fail(source, "depth_of_cut",
         fmt::format("the arc's lowest point {} is not inside the block (z in ({}, {})): the grain {}", um(lowest),
                     um(block_lo.z), um(block_hi.z),
                     lowest.z >= block_hi.z ? "never cuts it" : "would cut through its bottom"));
  }
  if (!(radius > t.depth_of_cut)) {
    fail(source, "wheel_radius",
         fmt::format("{} is not larger than the depth of cut {}", um(radius), um(t.depth_of_cut)));
  }
  // Times tau from the lowest point; the search covers the quarter turn before and after it.
  const contact::GrainPath about_lowest = contact::ArcPath{lowest, radius, t.speed, t.feed, t.inclination, 0.0};
  const double quarter = 0.5 * std::numbers::pi * radius / t.speed;
  // Whether the grain's part below z = 0 reaches x = x_face at tau (on the way down).
  auto reaches = [&](double x_face) {
    return [&, x_face](double tau) {
      const Vec3 shift = about_lowest.position(tau) - g.reference_point;
      const std::optional<double> front = front_below(g, block_hi.z - shift.z);
      return front && *front + shift.x >= x_face;
    };
  };
  const double start_face = block_lo.x - t.start_gap;
  if (reaches(start_face)(-quarter) || !reaches(block_lo.x)(0.0)) {
    fail(source, "wheel_radius",
         fmt::format("the grain on a wheel of radius {} cannot start start_gap in front of the block and reach it "
                     "within a quarter turn",
                     um(radius)));
  }
  const double tau_start = first_true(reaches(start_face), -quarter, 0.0);
  const double tau_contact = first_true(reaches(block_lo.x), tau_start, 0.0);
  // The reference point leaves the block through its back face, or rises out of it, after the bottom.
  auto left = [&](double tau) {
    const Vec3 r = about_lowest.position(tau);
    return r.x >= block_hi.x || r.z >= block_hi.z;
  };
  const double tau_exit = left(quarter) ? first_true(left, 0.0, quarter) : quarter;

  const contact::GrainPath path = contact::ArcPath{lowest, radius, t.speed, t.feed, t.inclination, -tau_start};
  const double to_block = path.length(tau_contact - tau_start);
  return {path, to_block, path.length(tau_exit - tau_start) - to_block};
}

}  // namespace scribesph::setup
