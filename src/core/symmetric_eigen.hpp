#pragma once
// Eigen-decomposition of a symmetric 3x3 tensor by cyclic Jacobi rotations: a = Q diag(λ) Qᵀ, the
// columns of Q being the eigenvectors. Accurate to round-off for any input (no closed-form cancellation
// problems); a handful of sweeps suffice for 3x3.
#include <cmath>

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
inline bool may_have_positive_eigenvalue(const SymTensor3& t) {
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

inline SymmetricEigen symmetric_eigen(const SymTensor3& t) {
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

}  // namespace scribesph
