#pragma once
// A 3-vector of doubles: positions, velocities, forces. Plain value type, all inline.
#include <cmath>

#include "core/hd.hpp"

namespace scribesph {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;

  SCRIBESPH_HD constexpr Vec3& operator+=(const Vec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  SCRIBESPH_HD constexpr Vec3& operator-=(const Vec3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
  SCRIBESPH_HD constexpr Vec3& operator*=(double s) { x *= s; y *= s; z *= s; return *this; }
  SCRIBESPH_HD constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  SCRIBESPH_HD constexpr double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  friend constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

SCRIBESPH_HD constexpr Vec3 operator+(Vec3 a, const Vec3& b) { return a += b; }
SCRIBESPH_HD constexpr Vec3 operator-(Vec3 a, const Vec3& b) { return a -= b; }
SCRIBESPH_HD constexpr Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
SCRIBESPH_HD constexpr Vec3 operator*(Vec3 a, double s) { return a *= s; }
SCRIBESPH_HD constexpr Vec3 operator*(double s, Vec3 a) { return a *= s; }
SCRIBESPH_HD constexpr Vec3 operator/(const Vec3& a, double s) { return {a.x / s, a.y / s, a.z / s}; }

SCRIBESPH_HD constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
SCRIBESPH_HD constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
SCRIBESPH_HD constexpr double norm2(const Vec3& a) { return dot(a, a); }
SCRIBESPH_HD inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
SCRIBESPH_HD inline Vec3 normalized(const Vec3& a) { return a / norm(a); }

}  // namespace scribesph
