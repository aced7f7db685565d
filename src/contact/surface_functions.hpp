#pragma once
// The analytic signed distances of contact/rigid_surface.hpp where a particle can be inside the
// grain (the only place a contact force arises), as plain functions shared by RigidSurface::query
// and the CUDA backend (src/gpu/). Outside, RigidSurface goes on to the exact (positive) distance;
// the backend needs no more than "not inside".
#include <cmath>

#include "core/hd.hpp"
#include "core/vec3.hpp"

namespace scribesph::contact {

struct SurfacePlane {
  Vec3 normal;    // outward unit normal
  double offset;  // plane: dot(normal, x) = offset
};

// Convex solid: the largest of the face-plane distances (≤ 0 inside: the nearest face) and that
// face's index (the first of equals).
SCRIBESPH_HD inline double convex_plane_distance(const SurfacePlane* planes, int count, const Vec3& p, int& deepest) {
  deepest = 0;
  double largest = -INFINITY;
  for (int k = 0; k < count; ++k) {
    const double d = dot(planes[k].normal, p) - planes[k].offset;
    if (d > largest) {
      largest = d;
      deepest = k;
    }
  }
  return largest;
}

// Sphere: |p - c| - R and the outward normal (+z at the centre).
SCRIBESPH_HD inline double sphere_distance(const Vec3& centre, double radius, const Vec3& p, Vec3& normal) {
  const Vec3 d = p - centre;
  const double r = norm(d);
  normal = r > 0.0 ? d / r : Vec3{0, 0, 1};
  return r - radius;
}

// Cone (apex at the origin, axis +z, half-angle alpha, height H), inside only: the larger of the
// distances to the side line and to the top plane, and its normal; returns false outside.
SCRIBESPH_HD inline bool cone_inside_distance(double cos_half_angle, double sin_half_angle, double height, const Vec3& p,
                                              double& distance, Vec3& normal) {
  const double r = std::hypot(p.x, p.y);
  const Vec3 e_r = r > 0.0 ? Vec3{p.x / r, p.y / r, 0.0} : Vec3{1.0, 0.0, 0.0};
  const Vec3 e_z{0.0, 0.0, 1.0};
  const double side = r * cos_half_angle - p.z * sin_half_angle;  // distance to the side's line
  const double top = p.z - height;
  if (!(side <= 0.0 && top <= 0.0)) return false;
  normal = side >= top ? cos_half_angle * e_r - sin_half_angle * e_z : e_z;
  distance = side < top ? top : side;  // std::max(side, top)
  return true;
}

}  // namespace scribesph::contact
