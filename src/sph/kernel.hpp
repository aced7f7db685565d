#pragma once
// SPH smoothing kernels in 3D with compact support radius 2h.
//   Wendland C2 (Wendland 1995; Dehnen & Aly 2012, with support 2h):
//     W(q) = 21/(16 π h³) (1 − q/2)⁴ (2q + 1),                    0 ≤ q ≤ 2
//   Cubic spline (Monaghan & Lattanzio 1985):
//     W(q) = 1/(π h³) [1 − 1.5q² + 0.75q³]  for q < 1,  0.25 (2 − q)³  for 1 ≤ q < 2
// with q = r/h. Both integrate to one over space. The gradient is ∇_i W(x_i − x_j) =
// (dW/dr / r) (x_i − x_j); gradient_factor() returns dW/dr / r so that no square root is needed twice.
#include <cmath>

#include "sph/kernel_functions.hpp"
#include "sph/settings.hpp"

namespace scribesph::sph {

class Kernel {
 public:
  Kernel(KernelKind kind, double h)
      : kind_(kind), shape_(make_kernel_shape(kind == KernelKind::wendland_c2, h)) {}

  double h() const { return shape_.h; }
  double support_radius() const { return 2.0 * shape_.h; }
  KernelKind kind() const { return kind_; }
  // The POD form the shared functions (sph/kernel_functions.hpp) and the CUDA backend take.
  const KernelShape& shape() const { return shape_; }

  // W(r)
  double value(double r) const { return kernel_value(shape_, r); }

  // W(r) and (dW/dr)/r together, sharing the powers of (1 − q/2) (the force loop needs both).
  void value_and_gradient_factor(double r, double& w, double& f) const {
    const double q = r * shape_.inv_h;
    if (q >= 2.0) {
      w = f = 0.0;
      return;
    }
    if (shape_.wendland) {
      const double t = 1.0 - 0.5 * q;
      const double t3 = t * t * t;
      w = shape_.norm * t3 * t * (2.0 * q + 1.0);
      f = -5.0 * shape_.norm * t3 * shape_.inv_h * shape_.inv_h;
      return;
    }
    w = value(r);
    f = gradient_factor(r);
  }

  // gradient_factor(r) / gradient_factor(0): the shape of (dW/dr)/r, in [0, 1] for both kernels, so
  // that it can be stored as a float without overflow at any h (the solver caches it per pair).
  //   Wendland C2: (1 − q/2)³;  cubic spline: 1 − 0.75q for q < 1, 0.25 (2 − q)²/q for 1 ≤ q < 2.
  double gradient_shape(double r) const { return kernel_gradient_shape(shape_, r); }

  // (dW/dr) / r, finite at r = 0 for both kernels; zero outside the support.
  double gradient_factor(double r) const { return kernel_gradient_factor(shape_, r); }

 private:
  KernelKind kind_;
  KernelShape shape_;
};

}  // namespace scribesph::sph
