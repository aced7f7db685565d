#pragma once
// The smoothing kernels of sph/kernel.hpp as plain functions of a POD description, so that the CPU
// solver (through Kernel) and the CUDA backend (src/gpu/) evaluate the same operations in the same
// order. Formulas and sources: sph/kernel.hpp.
#include <cmath>

#include "core/hd.hpp"

namespace scribesph::sph {

struct KernelShape {
  bool wendland = true;  // Wendland C2, else the cubic spline
  double h = 0.0, inv_h = 0.0;
  double norm = 0.0;     // 21/(16π h³) or 1/(π h³)
};

SCRIBESPH_HD inline KernelShape make_kernel_shape(bool wendland, double h) {
  constexpr double pi = 3.14159265358979323846;
  KernelShape k;
  k.wendland = wendland;
  k.h = h;
  k.inv_h = 1.0 / h;
  k.norm = (wendland ? 21.0 / (16.0 * pi) : 1.0 / pi) / (h * h * h);
  return k;
}

// W(r)
SCRIBESPH_HD inline double kernel_value(const KernelShape& k, double r) {
  const double q = r * k.inv_h;
  if (q >= 2.0) return 0.0;
  if (k.wendland) {
    const double t = 1.0 - 0.5 * q;
    const double t2 = t * t;
    return k.norm * t2 * t2 * (2.0 * q + 1.0);
  }
  if (q < 1.0) return k.norm * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
  const double t = 2.0 - q;
  return k.norm * 0.25 * t * t * t;
}

// F(r)/F(0), F = (dW/dr)/r: (1 − q/2)³ (Wendland C2); 1 − 0.75q, 0.25 (2 − q)²/q (cubic spline).
SCRIBESPH_HD inline double kernel_gradient_shape(const KernelShape& k, double r) {
  const double q = r * k.inv_h;
  if (q >= 2.0) return 0.0;
  if (k.wendland) {
    const double t = 1.0 - 0.5 * q;
    return t * t * t;
  }
  if (q < 1.0) return 1.0 - 0.75 * q;
  const double t = 2.0 - q;
  return 0.25 * t * t / q;
}

// (dW/dr)/r, finite at r = 0; zero outside the support.
SCRIBESPH_HD inline double kernel_gradient_factor(const KernelShape& k, double r) {
  const double q = r * k.inv_h;
  if (q >= 2.0) return 0.0;
  const double inv_h2 = k.inv_h * k.inv_h;
  if (k.wendland) {
    // dW/dq = norm (−5q)(1 − q/2)³ ; divided by r = q h: norm (−5)(1 − q/2)³ / h²
    const double t = 1.0 - 0.5 * q;
    return -5.0 * k.norm * t * t * t * inv_h2;
  }
  if (q < 1.0) return k.norm * (-3.0 + 2.25 * q) * inv_h2;
  const double t = 2.0 - q;
  return -0.75 * k.norm * t * t / q * inv_h2;
}

}  // namespace scribesph::sph
