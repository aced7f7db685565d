#pragma once
// The grain of a case: its shape (geometry/grain_shapes), its placement and motion, its contact
// law.
//
// The path (contact/grain_path), by tool.path and tool.direction:
//   - a straight scribe (direction z >= 0): tool.start given, the reference point
//     (geometry::GrainGeometry::reference_point: tetra A, sphere and stl the lowest point) is there at
//     t = 0, and the path may go in any direction that reaches the block; otherwise (a path with a +x
//     component) the lowest point is at z = -depth_of_cut, y = 0, and the grain is moved along -x so
//     that the most forward point of its part below z = 0 (the part that cuts) is at
//     x = -start_gap: for a horizontal path, first contact with the front face after start_gap of
//     travel along x. The inclination does not change the placement: depth_of_cut is the depth at
//     t = 0;
//   - an indentation (direction z < 0, setup/grain_paths.hpp): down to z = -depth_of_cut, hold, unload;
//   - the wheel's arc (tool.path = "arc", setup/grain_paths.hpp).
// Motion of a straight path: velocity = speed * (cos(lambda) d - sin(lambda) e), d the unit travel direction, e the unit
//   vector perpendicular to d in the vertical plane through d, pointing up (e = z_hat for a
//   horizontal d), lambda = tool.inclination: the path is d tilted down by lambda at the grain speed
//   `speed`, so for a horizontal d the depth of cut grows by tan(lambda) per unit of horizontal
//   travel (the experiment's inclined workpiece, seen in the workpiece's frame).
// Contact: penalty stiffness from contact::default_penalty_parameters with the P-wave modulus
//   K + 4G/3 of the softest workpiece material (among those with particles), tool.friction,
//   tool.stiffness_scale; the analytic surface for tetra (convex) and sphere, the mesh for stl.
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "contact/grain_contact.hpp"
#include "geometry/grain_shapes.hpp"
#include "setup/build.hpp"
#include "setup/case.hpp"

namespace scribesph::setup {

struct Grain {
  geometry::GrainGeometry geometry;
  std::unique_ptr<contact::GrainContact> contact;
  // m of travel (path length, speed * t) from t = 0 until the grain's part below z = 0 first
  // reaches the front face x = 0: the time of first contact is travel_to_block / speed.
  double travel_to_block = 0.0;
  // m of travel from first contact until the grain's reference point leaves x = Lx (0 when it
  // leaves before the grain reaches the block). The driver's "mean over the second half of the
  // travel through the block" is the window [to + through/2, to + through].
  double travel_through_block = 0.0;
  double p_wave_modulus = 0.0;  // Pa, of the softest workpiece material (the penalty stiffness)
};

// The velocity of the grain for tool.speed, tool.direction and tool.inclination (see above).
// Throws InputError naming `source` and tool.speed / tool.direction for a non-positive speed or a
// zero direction.
Vec3 grain_velocity(const GrainSettings& grain, const GrainKeys& source);

// The grain-frame x of the most forward point of the grain's part at or below the grain-frame
// height z_cut (the sphere exactly, the mesh's vertices and its edges' crossings of z = z_cut);
// nullopt when no part of the grain is that low.
std::optional<double> front_below(const geometry::GrainGeometry& grain, double z_cut);

// Builds a grain of c.grains for the workpiece. `workpiece.materials` may already
// have moved into the solver: the moduli are then taken from models rebuilt from c.materials.
// Throws InputError naming the case file (c.source) and the [tool] key, before any run:
//   - tool.direction: no +x component without a tool.start (depth_of_cut and start_gap place a grain
//     in front of x = 0), or a vertical path that rises;
//   - the indentation's and the arc's checks (setup/grain_paths.hpp);
//   - tool.start / tool.direction / tool.depth_of_cut / tool.inclination: a grain that never reaches
//     the block (beside, above, below or past it all along its path);
//   - tool.depth_of_cut / tool.start / tool.inclination: a grain whose lowest point is at or below
//     the block's bottom while it is over the block;
//   - tool.file: an STL that is unreadable, empty, open or flat (geometry::load_stl_solid's checks);
//   - tool.speed (<= 0), tool.friction (< 0), tool.stiffness_scale (<= 0), and the tetra keys
//     (geometry::make_tetra's checks).
// The case reader checks the same scalar ranges; they are repeated here only where a lower layer
// throws anyway, so that a Case built in code gets the same messages.
// Grain k of c.grains (messages name its table, Case::grain_table); the first without k.
Grain build_grain(const Case& c, std::size_t k, const Workpiece& workpiece);
inline Grain build_grain(const Case& c, const Workpiece& workpiece) { return build_grain(c, 0, workpiece); }
// Every grain of the case, in its order.
std::vector<Grain> build_grains(const Case& c, const Workpiece& workpiece);
// Their contacts, in the same order (for run_end_time and the like).
std::vector<const contact::GrainContact*> grain_contacts(const std::vector<Grain>& grains);

// Like front_below, the largest coordinate along the horizontal unit vector d (front_below is d = +x).
std::optional<double> front_along(const geometry::GrainGeometry& grain, double z_cut, const Vec3& d);

// The grain's travel at `time`: the distance along its path since t = 0 (run.travel, summary.json
// travel_m and the force history's travel are this). 0 without a grain.
double travel(const contact::GrainContact* grain, double time);

// The horizontal unit direction of the path's tangent at t = 0, along which ft_N is measured (+x for
// the arc); the zero vector for a vertical path or without a grain.
Vec3 horizontal_travel_direction(const contact::GrainContact* grain);

// Times along the grain's path from t = 0 to end_time, every `step` of path length (at most
// `max_samples` of them over a long path), the first 0 and the last end_time.
std::vector<double> path_sample_times(const contact::GrainPath& path, double end_time, double step,
                                      std::size_t max_samples = 2000);

// The simulated time at which the run ends: run.end_time, or the time every grain needs to travel
// run.travel along its path when that is sooner (run.travel counts only with a grain; with several,
// the run goes on until the slowest has travelled it). Throws InputError naming c.source and
// run.end_time when neither gives an end.
double run_end_time(const Case& c, std::span<const contact::GrainContact* const> grains);
inline double run_end_time(const Case& c, const contact::GrainContact* grain) {
  return grain ? run_end_time(c, std::span<const contact::GrainContact* const>(&grain, 1))
               : run_end_time(c, std::span<const contact::GrainContact* const>());
}

}  // namespace scribesph::setup
