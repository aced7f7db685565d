// The pair terms of sph/pair_terms.hpp (read that file first). Included by it into namespace
// scribesph::sph, and by sph/pair_sums_body.inl into each instruction set's namespace, so that the
// SIMD loops instantiate these templates under their own `#pragma GCC target` (an instantiation
// outside it could not inline the vector operations). No include guard: one inclusion per namespace.
#ifndef SCRIBESPH_PAIR_TERM
#if defined(__CUDACC__)
#define SCRIBESPH_PAIR_TERM __host__ __device__ __forceinline__
#elif defined(__GNUC__)
#define SCRIBESPH_PAIR_TERM inline __attribute__((always_inline))
#else
#define SCRIBESPH_PAIR_TERM inline
#endif
#endif


SCRIBESPH_PAIR_TERM double lane_sqrt(double x) { return std::sqrt(x); }
SCRIBESPH_PAIR_TERM double select(bool m, double a, double b) { return m ? a : b; }

// The pair's smoothing length on a graded block (docs/grading.md): h_ij = (h_i + h_j)/2, and what
// the terms take of it. `scale` = (h/h_ij)⁵ = F(0; h_ij)/F(0; h) for the block's finest h (both
// kernels' F(0) go as h⁻⁵), so that a pair's φ times `scale` times the one F(0) the solver applies
// to the sums is its own ∇W_ij. Equal h give h_ij = h and `scale` = 1 exactly.
template <class T>
struct PairSmoothing {
  T h, inv_h, support2, eta2, scale;
};
template <class T>
SCRIBESPH_PAIR_TERM PairSmoothing<T> pair_smoothing(const PairData& d, double h_i, T h_j) {
  const T h = 0.5 * (h_i + h_j);
  const T ratio = d.h / h;
  const T ratio2 = ratio * ratio;
  return {h, 1.0 / h, 4.0 * (h * h), 0.01 * (h * h), ratio2 * ratio2 * ratio};
}

// φ(r) = F(r)/F(0) (sph/kernel_functions.hpp: kernel_gradient_shape) from r², inside the support,
// for the pair's 1/h (d.inv_h, or PairSmoothing's).
template <class T, class H>
SCRIBESPH_PAIR_TERM T pair_gradient_shape(const PairData& d, T r2, H inv_h) {
  const T q = lane_sqrt(r2) * inv_h;
  if (d.wendland) {
    const T t = 1.0 - 0.5 * q;
    return t * t * t;
  }
  const T inner = 1.0 - 0.75 * q;
  const T t = 2.0 - q;
  const T outer = 0.25 * t * t / q;
  return select(q < 1.0, inner, outer);
}

// (W(r)/W(Δp))⁴, the artificial-stress factor (Gray, Monaghan & Swift 2001), W as kernel_value.
// On a graded block W(r; h_ij)/W(Δp_ij; h_ij) with Δp_ij = h_ij/smoothing_factor: the kernel's
// normalisation cancels, so the same constants (the finest level's W(0) and 1/W(Δp)) serve every
// pair, with the pair's 1/h in q.
template <class T, class H>
SCRIBESPH_PAIR_TERM T pair_artificial_stress_factor(const PairData& d, T r2, H inv_h) {
  const T q = lane_sqrt(r2) * inv_h;
  T w;
  if (d.wendland) {
    const T t = 1.0 - 0.5 * q;
    const T t2 = t * t;
    w = d.kernel_norm * t2 * t2 * (2.0 * q + 1.0);
  } else {
    const T inner = d.kernel_norm * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    const T t = 2.0 - q;
    const T outer = d.kernel_norm * 0.25 * t * t * t;
    w = select(q < 1.0, inner, outer);
  }
  const T wr = w * d.inv_w_spacing;
  const T f2 = wr * wr;
  return f2 * f2;
}

// Stage 3, one pair's share of M_i and G_i (without F(0)): f = −V_j φ_ij, r = x_i − x_j,
// w = v_i − v_j; m: xx, yy, zz, xy, yz, xz; g row-major.
template <class T>
SCRIBESPH_PAIR_TERM void add_gradient_pair(T rx, T ry, T rz, T f, T wx, T wy, T wz, T* m, T* g) {
  const T frx = rx * f, fry = ry * f, frz = rz * f;
  m[0] += frx * rx; m[1] += fry * ry; m[2] += frz * rz;
  m[3] += frx * ry; m[4] += fry * rz; m[5] += frx * rz;
  g[0] += wx * frx; g[1] += wx * fry; g[2] += wx * frz;
  g[3] += wy * frx; g[4] += wy * fry; g[5] += wy * frz;
  g[6] += wz * frx; g[7] += wz * fry; g[8] += wz * frz;
}

// Stage 4, σ_j M_j⁻¹ · (V_j φ r): a the first eight components row-major, a22 the ninth.
template <class T>
SCRIBESPH_PAIR_TERM void add_stress_pair(const T* a, T a22, T vgx, T vgy, T vgz, T& sx, T& sy, T& sz) {
  sx += a[0] * vgx + a[1] * vgy + a[2] * vgz;
  sy += a[3] * vgx + a[4] * vgy + a[5] * vgz;
  sz += a[6] * vgx + a[7] * vgy + a22 * vgz;
}

// Monaghan's artificial viscosity, −Π_ij = −(−α c̄ μ + β μ²)/ρ̄ with μ = h v_ij·r_ij/(r² + η²),
// c̄ = (c_i + c_j)/2, ρ̄ = (ρ_i + ρ_j)/2, with one division for both quotients. For approaching
// pairs only (v_ij·r_ij < 0; the caller masks the others). h and η² the pair's (d.h and d.eta2, or
// PairSmoothing's).
template <class T, class H>
SCRIBESPH_PAIR_TERM T pair_minus_viscosity(const PairData& d, T r2, T vr, double rho_i, T rho_j, double c_i, T c_j,
                                           H h, H eta2) {
  const T d1 = r2 + eta2, d2 = rho_i + rho_j;
  const T inv = 1.0 / (d1 * d2);
  const T mu = h * vr * d2 * inv;
  const T c_mean = 0.5 * (c_i + c_j);
  return -2.0 * mu * (d.beta * mu - d.alpha * c_mean) * d1 * inv;
}

// The artificial stress's share, f (R_i + R_j) · (φ r), added to t (R: xx, yy, zz, xy, yz, xz).
template <class T>
SCRIBESPH_PAIR_TERM void add_artificial_stress_pair(const double* ri, const T* rj, T f, T gx, T gy, T gz, T& tx,
                                                    T& ty, T& tz) {
  const T xx = ri[0] + rj[0], yy = ri[1] + rj[1], zz = ri[2] + rj[2];
  const T xy = ri[3] + rj[3], yz = ri[4] + rj[4], xz = ri[5] + rj[5];
  tx += (xx * gx + xy * gy + xz * gz) * f;
  ty += (xy * gx + yy * gy + yz * gz) * f;
  tz += (xz * gx + yz * gy + zz * gz) * f;
}

// The dissipative sums, m_j T_ij φ r into s (their heat is their work on the kicks,
// sph/kick_work.hpp).
template <class T>
SCRIBESPH_PAIR_TERM void add_dissipative_pair(T mj, T tx, T ty, T tz, T& sx, T& sy, T& sz) {
  sx += tx * mj; sy += ty * mj; sz += tz * mj;
}

// The fixed order in which the eight lanes' partial sums are added, the same in the SIMD loops and
// in the GPU's eight threads per particle: ((0+1)+(2+3))+((4+5)+(6+7)).
SCRIBESPH_PAIR_TERM double sum_of_lanes(const double* v) {
  return ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]));
}

