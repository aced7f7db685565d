#pragma once
// The path of the grain's reference point relative to the workpiece: its position r(t) and velocity
// v(t) = dr/dt in closed form, for the contact (contact/grain_contact), the outputs and the run's end.
// The grain translates along it without turning (docs/contact.md, "The grain's motion").
//
// Three kinds (setup/grain builds them from the case, docs/case-file.md [tool]):
//   - straight: r(t) = start + v t, v constant;
//   - indentation: along v until turn_time (the depth of cut), at rest for `hold`, then back along
//     -v at the same speed (`unload`) or at rest for the rest of the run;
//   - arc: a point on a wheel of radius R turning at the peripheral speed `speed`, seen from the
//     workpiece, which moves with the machine's table at `feed` along the table direction
//     e = (cos lambda, 0, -sin lambda) (the workpiece tilted by the inclination lambda): with
//     phi = omega (t - t_low), omega = speed / R,
//        r(t) = lowest + R (sin phi - sin phi_low, 0, cos phi_low - cos phi) - feed (t - t_low) e
//     (in the workpiece frame, the grain moving along +x at the bottom of the wheel; phi_low the angle
//     of the lowest point, sin phi_low = -(feed / speed) sin lambda, so that dz/dt = 0 there).
// Every function is pure: the same t gives the same bits (restarts continue bit for bit).
#include <variant>

#include "core/vec3.hpp"

namespace scribesph::contact {

struct StraightPath {
  Vec3 start;     // reference point at t = 0, m
  Vec3 velocity;  // m/s
};

struct IndentationPath {
  Vec3 start;           // reference point at t = 0, m
  Vec3 velocity;        // m/s, while loading
  double turn_time = 0.0;  // s, when the grain reaches its depth and stops
  double hold = 0.0;       // s at rest at the depth before unloading
  bool unload = false;     // withdraw along -velocity after the hold (else stay at rest)
};

struct ArcPath {
  Vec3 lowest;                 // reference point at the lowest point of the path, m
  double radius = 0.0;         // R, m
  double speed = 0.0;          // peripheral speed omega R, m/s
  double feed = 0.0;           // the table's speed along e, m/s
  double inclination = 0.0;    // lambda, rad
  double time_of_lowest = 0.0; // t_low, s
};

class GrainPath {
 public:
  GrainPath(StraightPath p) : path_(p) {}      // NOLINT: a straight path is a path
  GrainPath(IndentationPath p) : path_(p) {}   // NOLINT
  GrainPath(ArcPath p) : path_(p) {}           // NOLINT
  static GrainPath straight(const Vec3& start, const Vec3& velocity) { return StraightPath{start, velocity}; }

  Vec3 position(double t) const;
  Vec3 velocity(double t) const;
  // The path's forward direction at t, a unit vector: straight v/|v|, indentation the loading
  // direction (also while holding and unloading, so that the load along it keeps its sign), arc the
  // direction of motion.
  Vec3 tangent(double t) const;
  // The unit normal to the path at t in the vertical plane through the tangent, pointing up (out of
  // the workpiece); +x for a vertical tangent.
  Vec3 normal(double t) const;
  // The distance travelled along the path from t = 0 to t (m), and its inverse: the first time the
  // grain has travelled s (infinite when it never does).
  double length(double t) const;
  double time_at_length(double s) const;
  // The depth of the reference point below the original surface z = 0 (m, negative above it):
  // along the loading direction for an indentation (z / d_z, the distance along the path below the
  // point where it crosses z = 0), vertically (-z) for the other paths.
  double penetration(double t) const;
  // Whether the grain is withdrawing at t (an indentation with unload, past its hold).
  bool unloading(double t) const;
  // Whether the velocity is the same at every t (a straight path).
  bool constant_velocity() const { return std::holds_alternative<StraightPath>(path_); }

  const std::variant<StraightPath, IndentationPath, ArcPath>& kind() const { return path_; }

 private:
  std::variant<StraightPath, IndentationPath, ArcPath> path_;
};

}  // namespace scribesph::contact
