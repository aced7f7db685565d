#pragma once
// Eigen-decomposition of a symmetric 3x3 tensor by cyclic Jacobi rotations: a = Q diag(λ) Qᵀ, the
// columns of Q being the eigenvectors. Accurate to round-off for any input (no closed-form cancellation
// problems); a handful of sweeps suffice for 3x3.
#include <cmath>

#include "core/hd.hpp"

#include "core/tensor.hpp"

namespace scribesph {

struct SymmetricEigen {
  Vec3 values;  // λ0, λ1, λ2 (unordered)
  Mat3 vectors; // column k is the eigenvector of λk
};

// False when no eigenvalue of t can be positive (t negative definite), true otherwise — exactly,
// up to the round-off of a few products: Gershgorin first (every row's disc in (−∞, 0]), then
// Sylvester's criterion on −t (its principal minors all positive). A tensor on the boundary (an
// eigenvalue of zero, give or take round-off) gives true: the eigenvalues decide.
SCRIBESPH_HD inline bool may_have_positive_eigenvalue(const SymTensor3& t) {
  const double g0 = t.xx + std::fabs(t.xy) + std::fabs(t.xz);
  const double g1 = t.yy + std::fabs(t.xy) + std::fabs(t.yz);
  const double g2 = t.zz + std::fabs(t.xz) + std::fabs(t.yz);
  if (!(g0 > 0.0 || g1 > 0.0 || g2 > 0.0)) return false;
  const double a = -t.xx, b = -t.yy, c = -t.zz, d = -t.xy, e = -t.yz, f = -t.xz;
  if (!(a > 0.0 && b > 0.0 && c > 0.0)) return true;
  const double bc = b * c - e * e, ac = a * c - f * f, ab = a * b - d * d;
  if (!(bc > 0.0 && ac > 0.0 && ab > 0.0)) return true;
  const double det = a * bc - d * (d * c - e * f) + f * (d * e - b * f);
  return !(det > 0.0);
}

SCRIBESPH_HD inline SymmetricEigen symmetric_eigen(const SymTensor3& t) {
  Mat3 a = to_mat3(t);
  Mat3 q = Mat3::identity();
  for (int sweep = 0; sweep < 12; ++sweep) {
    const double off = a(0, 1) * a(0, 1) + a(0, 2) * a(0, 2) + a(1, 2) * a(1, 2);
    const double diag = a(0, 0) * a(0, 0) + a(1, 1) * a(1, 1) + a(2, 2) * a(2, 2);
    if (off <= 1e-30 * diag || off == 0.0) break;
    for (int p = 0; p < 2; ++p) {
      for (int r = p + 1; r < 3; ++r) {
        const double apr = a(p, r);
        if (apr == 0.0) continue;
        // Rotation angle that zeroes a(p, r) (Golub & Van Loan, symmetric Schur decomposition).
        const double theta = (a(r, r) - a(p, p)) / (2.0 * apr);
        const double tt = (theta >= 0.0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(tt * tt + 1.0);
        const double s = tt * c;
        for (int k = 0; k < 3; ++k) {  // a <- a J
          const double akp = a(k, p), akr = a(k, r);
          a(k, p) = c * akp - s * akr;
          a(k, r) = s * akp + c * akr;
        }
        for (int k = 0; k < 3; ++k) {  // a <- Jᵀ a
          const double apk = a(p, k), ark = a(r, k);
          a(p, k) = c * apk - s * ark;
          a(r, k) = s * apk + c * ark;
        }
        for (int k = 0; k < 3; ++k) {  // q <- q J
          const double qkp = q(k, p), qkr = q(k, r);
          q(k, p) = c * qkp - s * qkr;
          q(k, r) = s * qkp + c * qkr;
        }
      }
    }
  }
  return {{a(0, 0), a(1, 1), a(2, 2)}, q};
}

// The positive part of t, Σ_{λ > 0} λ q qᵀ over its eigenpairs (λ, q): what the artificial stress
// needs, without the eigenvectors. Eigenvalues in closed form (the trigonometric solution of the
// characteristic cubic, Smith 1961), then the spectral projectors as polynomials in t:
//   only λ1 > 0:       λ1 P1,      P1 = (t − λ2 I)(t − λ3 I) / ((λ1 − λ2)(λ1 − λ3))
//   λ1, λ2 > 0 ≥ λ3:   t − λ3 P3,  P3 = (t − λ1 I)(t − λ2 I) / ((λ3 − λ1)(λ3 − λ2))
// (λ1 ≥ λ2 ≥ λ3). The projector of a positive eigenvalue is divided by its gaps to non-positive
// ones, so its error stays at round-off of |t|. Near a double eigenvalue the closed-form angle
// loses accuracy (acos near ±1: a relative error up to ~1e-8), so there the Jacobi rotations
// decide instead. About a fifth of the cost of symmetric_eigen.
SCRIBESPH_HD inline SymTensor3 positive_part(const SymTensor3& t) {
  const double m = (t.xx + t.yy + t.zz) / 3.0;
  const SymTensor3 b{t.xx - m, t.yy - m, t.zz - m, t.xy, t.yz, t.xz};
  const double p2 = (b.xx * b.xx + b.yy * b.yy + b.zz * b.zz + 2.0 * (b.xy * b.xy + b.yz * b.yz + b.xz * b.xz)) / 6.0;
  if (p2 == 0.0) return m > 0.0 ? SymTensor3{m, m, m, 0.0, 0.0, 0.0} : SymTensor3{};
  const double p = std::sqrt(p2);
  const double det_b = b.xx * (b.yy * b.zz - b.yz * b.yz) - b.xy * (b.xy * b.zz - b.yz * b.xz) +
                       b.xz * (b.xy * b.yz - b.yy * b.xz);
  const double r = det_b / (2.0 * p2 * p);  // cos(3φ), in [−1, 1] up to round-off
  if (!(std::fabs(r) < 1.0 - 1e-4)) {
    const SymmetricEigen e = symmetric_eigen(t);
    SymTensor3 out{};
    for (int a = 0; a < 3; ++a) {
      const double lam = e.values[a];
      if (lam <= 0.0) continue;
      const Vec3 q{e.vectors(0, a), e.vectors(1, a), e.vectors(2, a)};
      out += SymTensor3{q.x * q.x, q.y * q.y, q.z * q.z, q.x * q.y, q.y * q.z, q.x * q.z} * lam;
    }
    return out;
  }
  const double phi = std::acos(r) / 3.0;
  constexpr double third_turn = 2.0943951023931954923;  // 2π/3
  const double l1 = m + 2.0 * p * std::cos(phi);
  const double l3 = m + 2.0 * p * std::cos(phi + third_turn);
  const double l2 = 3.0 * m - l1 - l3;
  if (l1 <= 0.0) return {};
  if (l3 > 0.0) return t;
  // (t − aI)(t − cI) = t² − (a + c) t + ac I.
  const SymTensor3 t2{t.xx * t.xx + t.xy * t.xy + t.xz * t.xz, t.xy * t.xy + t.yy * t.yy + t.yz * t.yz,
                      t.xz * t.xz + t.yz * t.yz + t.zz * t.zz, t.xx * t.xy + t.xy * t.yy + t.xz * t.yz,
                      t.xy * t.xz + t.yy * t.yz + t.yz * t.zz, t.xx * t.xz + t.xy * t.yz + t.xz * t.zz};
  const auto product = [&](double a, double c) {
    SymTensor3 q = t2 - (a + c) * t;
    q.xx += a * c; q.yy += a * c; q.zz += a * c;
    return q;
  };
  if (l2 <= 0.0) return product(l2, l3) * (l1 / ((l1 - l2) * (l1 - l3)));
  return t - product(l1, l2) * (l3 / ((l3 - l1) * (l3 - l2)));
}

}  // namespace scribesph
