#pragma once
// Second-order tensors in 3D: a general 3x3 matrix (velocity gradient, rotations) and a symmetric
// tensor in Voigt-like storage (stress, rate of deformation). Plain value types, all inline.
#include <array>
#include <cmath>

#include "core/hd.hpp"

#include "core/vec3.hpp"

namespace scribesph {

// Symmetric tensor: xx, yy, zz, xy, yz, xz (tensor components, not engineering shears).
struct SymTensor3 {
  double xx = 0.0, yy = 0.0, zz = 0.0, xy = 0.0, yz = 0.0, xz = 0.0;

  SCRIBESPH_HD static constexpr SymTensor3 identity() { return {1.0, 1.0, 1.0, 0.0, 0.0, 0.0}; }
  SCRIBESPH_HD constexpr SymTensor3& operator+=(const SymTensor3& o) {
    xx += o.xx; yy += o.yy; zz += o.zz; xy += o.xy; yz += o.yz; xz += o.xz;
    return *this;
  }
  SCRIBESPH_HD constexpr SymTensor3& operator-=(const SymTensor3& o) {
    xx -= o.xx; yy -= o.yy; zz -= o.zz; xy -= o.xy; yz -= o.yz; xz -= o.xz;
    return *this;
  }
  SCRIBESPH_HD constexpr SymTensor3& operator*=(double s) {
    xx *= s; yy *= s; zz *= s; xy *= s; yz *= s; xz *= s;
    return *this;
  }
  friend constexpr bool operator==(const SymTensor3&, const SymTensor3&) = default;
};

SCRIBESPH_HD constexpr SymTensor3 operator+(SymTensor3 a, const SymTensor3& b) { return a += b; }
SCRIBESPH_HD constexpr SymTensor3 operator-(SymTensor3 a, const SymTensor3& b) { return a -= b; }
SCRIBESPH_HD constexpr SymTensor3 operator*(SymTensor3 a, double s) { return a *= s; }
SCRIBESPH_HD constexpr SymTensor3 operator*(double s, SymTensor3 a) { return a *= s; }

SCRIBESPH_HD constexpr double trace(const SymTensor3& a) { return a.xx + a.yy + a.zz; }
SCRIBESPH_HD constexpr SymTensor3 deviator(const SymTensor3& a) {
  const double m = trace(a) / 3.0;
  return {a.xx - m, a.yy - m, a.zz - m, a.xy, a.yz, a.xz};
}
// a : b, the full double contraction (off-diagonal terms count twice).
SCRIBESPH_HD constexpr double ddot(const SymTensor3& a, const SymTensor3& b) {
  return a.xx * b.xx + a.yy * b.yy + a.zz * b.zz + 2.0 * (a.xy * b.xy + a.yz * b.yz + a.xz * b.xz);
}
// von Mises equivalent of a tensor's deviator: sqrt(3/2 s:s).
SCRIBESPH_HD inline double von_mises(const SymTensor3& a) {
  const SymTensor3 s = deviator(a);
  return std::sqrt(1.5 * ddot(s, s));
}
// a . v
SCRIBESPH_HD constexpr Vec3 operator*(const SymTensor3& a, const Vec3& v) {
  return {a.xx * v.x + a.xy * v.y + a.xz * v.z, a.xy * v.x + a.yy * v.y + a.yz * v.z,
          a.xz * v.x + a.yz * v.y + a.zz * v.z};
}

// General 3x3 matrix, row-major: m[i][j].
struct Mat3 {
  std::array<std::array<double, 3>, 3> m{};

  SCRIBESPH_HD static constexpr Mat3 identity() { return Mat3{{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}}; }
  SCRIBESPH_HD constexpr double operator()(int i, int j) const { return m[i][j]; }
  SCRIBESPH_HD constexpr double& operator()(int i, int j) { return m[i][j]; }
};

SCRIBESPH_HD constexpr Mat3 operator*(const Mat3& a, const Mat3& b) {
  Mat3 c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c(i, j) = a(i, 0) * b(0, j) + a(i, 1) * b(1, j) + a(i, 2) * b(2, j);
  return c;
}
SCRIBESPH_HD constexpr Vec3 operator*(const Mat3& a, const Vec3& v) {
  return {a(0, 0) * v.x + a(0, 1) * v.y + a(0, 2) * v.z, a(1, 0) * v.x + a(1, 1) * v.y + a(1, 2) * v.z,
          a(2, 0) * v.x + a(2, 1) * v.y + a(2, 2) * v.z};
}
SCRIBESPH_HD constexpr Mat3 transpose(const Mat3& a) {
  Mat3 t;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t(i, j) = a(j, i);
  return t;
}
SCRIBESPH_HD constexpr double determinant(const Mat3& a) {
  return a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
         a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
         a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
}
// Inverse by the adjugate; the caller checks that det is far from zero.
SCRIBESPH_HD constexpr Mat3 inverse(const Mat3& a, double det) {
  const double r = 1.0 / det;
  Mat3 b;
  b(0, 0) = (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) * r;
  b(0, 1) = (a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2)) * r;
  b(0, 2) = (a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1)) * r;
  b(1, 0) = (a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2)) * r;
  b(1, 1) = (a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0)) * r;
  b(1, 2) = (a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2)) * r;
  b(2, 0) = (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0)) * r;
  b(2, 1) = (a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1)) * r;
  b(2, 2) = (a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0)) * r;
  return b;
}
SCRIBESPH_HD constexpr Mat3 to_mat3(const SymTensor3& s) {
  return Mat3{{{{s.xx, s.xy, s.xz}, {s.xy, s.yy, s.yz}, {s.xz, s.yz, s.zz}}}};
}
// Symmetric part of a general matrix: the rate of deformation d = (L + L^T)/2.
SCRIBESPH_HD constexpr SymTensor3 symmetric_part(const Mat3& l) {
  return {l(0, 0), l(1, 1), l(2, 2), 0.5 * (l(0, 1) + l(1, 0)), 0.5 * (l(1, 2) + l(2, 1)),
          0.5 * (l(0, 2) + l(2, 0))};
}
// R s R^T for a rotation R (objectivity checks, rotated stress states).
SCRIBESPH_HD constexpr SymTensor3 rotate(const SymTensor3& s, const Mat3& r) {
  const Mat3 a = r * to_mat3(s) * transpose(r);
  return {a(0, 0), a(1, 1), a(2, 2), a(0, 1), a(1, 2), a(0, 2)};
}

// Spin: the antisymmetric part of the velocity gradient, w = (L - L^T)/2, stored by its three
// independent components w_xy, w_yz, w_xz (w_yx = -w_xy, ...).
struct Spin {
  double xy = 0.0, yz = 0.0, xz = 0.0;
  friend constexpr bool operator==(const Spin&, const Spin&) = default;
};
SCRIBESPH_HD constexpr Spin antisymmetric_part(const Mat3& l) {
  return {0.5 * (l(0, 1) - l(1, 0)), 0.5 * (l(1, 2) - l(2, 1)), 0.5 * (l(0, 2) - l(2, 0))};
}
// The Jaumann co-rotational terms w s - s w for symmetric s and antisymmetric w; the result is
// symmetric. Written out so that no 3x3 products are formed.
SCRIBESPH_HD constexpr SymTensor3 jaumann_spin_terms(const Spin& w, const SymTensor3& s) {
  // W = [[0, wxy, wxz], [-wxy, 0, wyz], [-wxz, -wyz, 0]]
  const double wxy = w.xy, wyz = w.yz, wxz = w.xz;
  SymTensor3 r;
  r.xx = 2.0 * (wxy * s.xy + wxz * s.xz);
  r.yy = 2.0 * (-wxy * s.xy + wyz * s.yz);
  r.zz = 2.0 * (-wxz * s.xz - wyz * s.yz);
  r.xy = wxy * (s.yy - s.xx) + wxz * s.yz + wyz * s.xz;
  r.yz = wyz * (s.zz - s.yy) - wxy * s.xz - wxz * s.xy;
  r.xz = wxz * (s.zz - s.xx) + wxy * s.yz - wyz * s.xy;
  return r;
}

}  // namespace scribesph
