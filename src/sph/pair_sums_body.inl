// The pair loops of sph/pair_sums.hpp, eight list entries at a time. Included by pair_sums.cpp once
// per instruction set, inside a namespace of its own and a `#pragma GCC target` region, with
// SCRIBESPH_PAIR_WIDTH the doubles per register (2: SSE2, 4: AVX2, 8: AVX-512) and
// SCRIBESPH_PAIR_X86 set where x86 intrinsics may be used. The eight lanes are `pieces` registers
// of `width` doubles; every operation works lane by lane, so lane k sees the same IEEE operations in
// the same order whatever the width, and all inclusions give the same bits. What differs is only
// how the lanes are loaded (scalar loads assembled into registers as a tree, not one by one: the
// hardware gathers were slower on the AMD EPYC of docs/performance.md) and how masks are held (k
// registers with AVX-512, all-ones/zero lanes otherwise).

constexpr int width = SCRIBESPH_PAIR_WIDTH;
constexpr int pieces = 8 / width;
constexpr std::size_t lanes = 8;
typedef double D __attribute__((vector_size(8 * width)));
typedef long long DM __attribute__((vector_size(8 * width)));
typedef float VF __attribute__((vector_size(32)));

#define SCRIBESPH_LANE static inline __attribute__((always_inline))

#include "sph/pair_terms.inl"

struct V {
  D r[pieces];
  double operator[](int k) const { return r[k / width][k % width]; }
};

#define SCRIBESPH_PIECEWISE(T, expr)                  \
  T c;                                                \
  for (int q = 0; q < pieces; ++q) c.r[q] = (expr); \
  return c
SCRIBESPH_LANE V operator+(V a, V b) { SCRIBESPH_PIECEWISE(V, a.r[q] + b.r[q]); }
SCRIBESPH_LANE V operator-(V a, V b) { SCRIBESPH_PIECEWISE(V, a.r[q] - b.r[q]); }
SCRIBESPH_LANE V operator*(V a, V b) { SCRIBESPH_PIECEWISE(V, a.r[q] * b.r[q]); }
SCRIBESPH_LANE V operator/(V a, V b) { SCRIBESPH_PIECEWISE(V, a.r[q] / b.r[q]); }
SCRIBESPH_LANE V operator+(V a, double b) { SCRIBESPH_PIECEWISE(V, a.r[q] + b); }
SCRIBESPH_LANE V operator-(V a, double b) { SCRIBESPH_PIECEWISE(V, a.r[q] - b); }
SCRIBESPH_LANE V operator*(V a, double b) { SCRIBESPH_PIECEWISE(V, a.r[q] * b); }
SCRIBESPH_LANE V operator+(double a, V b) { SCRIBESPH_PIECEWISE(V, a + b.r[q]); }
SCRIBESPH_LANE V operator-(double a, V b) { SCRIBESPH_PIECEWISE(V, a - b.r[q]); }
SCRIBESPH_LANE V operator*(double a, V b) { SCRIBESPH_PIECEWISE(V, a * b.r[q]); }
SCRIBESPH_LANE V operator/(double a, V b) { SCRIBESPH_PIECEWISE(V, a / b.r[q]); }
SCRIBESPH_LANE V operator-(V a) { SCRIBESPH_PIECEWISE(V, -a.r[q]); }
SCRIBESPH_LANE V& operator+=(V& a, V b) { return a = a + b; }
SCRIBESPH_LANE V& operator-=(V& a, V b) { return a = a - b; }
SCRIBESPH_LANE V splat(double x) { SCRIBESPH_PIECEWISE(V, D{} + x); }

SCRIBESPH_LANE double lane_sum(V v) {
  return ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]));
}

// The eight neighbours of a group: the list itself, or for a short last group a copy padded with
// the particle itself (a valid index; its lanes are masked out).
SCRIBESPH_LANE const std::uint32_t* group_indices(const std::uint32_t* list, std::size_t remaining,
                                                  std::size_t self, std::uint32_t (&pad)[8]) {
  if (remaining >= lanes) return list;
  for (std::size_t k = 0; k < lanes; ++k) pad[k] = k < remaining ? list[k] : static_cast<std::uint32_t>(self);
  return pad;
}

#if SCRIBESPH_PAIR_X86
// base[stride j_k] for the eight neighbours j_k: pairs of scalar loads, combined into wider registers.
SCRIBESPH_LANE __m128d load_pair(const double* base, std::size_t stride, const std::uint32_t* j) {
  return _mm_loadh_pd(_mm_load_sd(base + stride * j[0]), base + stride * j[1]);
}
#endif

#if SCRIBESPH_PAIR_X86 && SCRIBESPH_PAIR_WIDTH == 8
// ---- AVX-512: one zmm per value, masks in k registers.
struct VM {
  __mmask8 k;
};
SCRIBESPH_LANE VM operator<(V a, double b) { return {_mm512_cmp_pd_mask((__m512d)a.r[0], _mm512_set1_pd(b), _CMP_LT_OQ)}; }
SCRIBESPH_LANE VM operator<(V a, V b) { return {_mm512_cmp_pd_mask((__m512d)a.r[0], (__m512d)b.r[0], _CMP_LT_OQ)}; }
SCRIBESPH_LANE VM operator&(VM a, VM b) { return {static_cast<__mmask8>(a.k & b.k)}; }
SCRIBESPH_LANE VM operator|(VM a, VM b) { return {static_cast<__mmask8>(a.k | b.k)}; }
SCRIBESPH_LANE bool any(VM m) { return m.k != 0; }
SCRIBESPH_LANE VM all_lanes(bool on) { return {static_cast<__mmask8>(on ? 0xFF : 0)}; }
SCRIBESPH_LANE VM valid_lanes(std::size_t remaining) {
  return {remaining >= lanes ? __mmask8(0xFF) : static_cast<__mmask8>((1u << remaining) - 1u)};
}
SCRIBESPH_LANE V masked(VM m, V v) { return {{(D)_mm512_maskz_mov_pd(m.k, (__m512d)v.r[0])}}; }
SCRIBESPH_LANE V select(VM m, V a, V b) { return {{(D)_mm512_mask_blend_pd(m.k, (__m512d)b.r[0], (__m512d)a.r[0])}}; }
SCRIBESPH_LANE V gather(const double* base, std::size_t stride, const std::uint32_t* j) {
  const __m256d lo = _mm256_insertf128_pd(_mm256_castpd128_pd256(load_pair(base, stride, j)),
                                          load_pair(base, stride, j + 2), 1);
  const __m256d hi = _mm256_insertf128_pd(_mm256_castpd128_pd256(load_pair(base, stride, j + 4)),
                                          load_pair(base, stride, j + 6), 1);
  return {{(D)_mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1)}};
}
SCRIBESPH_LANE V lane_sqrt(V v) { return {{(D)_mm512_sqrt_pd((__m512d)v.r[0])}}; }
SCRIBESPH_LANE VF to_float(V v) { return (VF)_mm512_cvtpd_ps((__m512d)v.r[0]); }
SCRIBESPH_LANE V to_double(VF f) { return {{(D)_mm512_cvtps_pd((__m256)f)}}; }
SCRIBESPH_LANE void store_shapes(float* out, VF s, std::size_t remaining) {
  _mm256_mask_storeu_ps(out, valid_lanes(remaining).k, (__m256)s);
}
SCRIBESPH_LANE VF load_shapes(const float* in, std::size_t remaining) {
  return (VF)_mm256_maskz_loadu_ps(valid_lanes(remaining).k, in);
}
// Eight rows of eight doubles (row k at rows[k]) transposed: field f of row k into out[f] lane k.
SCRIBESPH_LANE void transpose8(const __m512d (&row)[8], V (&out)[8]) {
  __m512d t[8], u[8];
  for (int k = 0; k < 4; ++k) {
    t[2 * k] = _mm512_unpacklo_pd(row[2 * k], row[2 * k + 1]);      // fields 0 2 4 6 of two rows
    t[2 * k + 1] = _mm512_unpackhi_pd(row[2 * k], row[2 * k + 1]);  // fields 1 3 5 7
  }
  for (int h = 0; h < 2; ++h) {  // rows 0-3, then 4-7
    u[4 * h] = _mm512_shuffle_f64x2(t[4 * h], t[4 * h + 2], 0x88);      // fields 0, 4
    u[4 * h + 1] = _mm512_shuffle_f64x2(t[4 * h], t[4 * h + 2], 0xDD);  // fields 2, 6
    u[4 * h + 2] = _mm512_shuffle_f64x2(t[4 * h + 1], t[4 * h + 3], 0x88);  // fields 1, 5
    u[4 * h + 3] = _mm512_shuffle_f64x2(t[4 * h + 1], t[4 * h + 3], 0xDD);  // fields 3, 7
  }
  const int field_lo[4] = {0, 2, 1, 3};
  for (int k = 0; k < 4; ++k) {
    out[field_lo[k]] = {{(D)_mm512_shuffle_f64x2(u[k], u[4 + k], 0x88)}};
    out[field_lo[k] + 4] = {{(D)_mm512_shuffle_f64x2(u[k], u[4 + k], 0xDD)}};
  }
}
// The neighbours' records, one field per V: x, y, z, volume, vx, vy, vz, flags (as bits).
SCRIBESPH_LANE void load_records(const PairRecord* record, const std::uint32_t* j, V (&out)[8]) {
  __m512d row[8];
  for (int k = 0; k < 8; ++k) row[k] = _mm512_load_pd(&record[j[k]].x);
  transpose8(row, out);
}
SCRIBESPH_LANE void load_stress(const PairStress* stress, const std::uint32_t* j, V (&out)[8]) {
  __m512d row[8];
  for (int k = 0; k < 8; ++k) row[k] = _mm512_load_pd(stress[j[k]].a);
  transpose8(row, out);
}
// The neighbours' scalars, one field per V: a22, mass, density, sound speed. Rows k and k + 4 share
// a register; after the unpacks, lanes come in the order 0 1 4 5 2 3 6 7, put right by one more
// shuffle of 128-bit blocks.
SCRIBESPH_LANE void load_scalars(const PairScalars* scalars, const std::uint32_t* j, V (&out)[4]) {
  __m512d z[4];
  for (int k = 0; k < 4; ++k) {
    z[k] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(&scalars[j[k]].a22)),
                              _mm256_load_pd(&scalars[j[k + 4]].a22), 1);
  }
  const __m512d t0 = _mm512_unpacklo_pd(z[0], z[1]), t1 = _mm512_unpackhi_pd(z[0], z[1]);  // fields 0 2 / 1 3
  const __m512d t2 = _mm512_unpacklo_pd(z[2], z[3]), t3 = _mm512_unpackhi_pd(z[2], z[3]);
  const auto lanes_in_order = [](__m512d v) { return _mm512_shuffle_f64x2(v, v, 0xD8); };  // blocks 0 2 1 3
  out[0] = {{(D)lanes_in_order(_mm512_shuffle_f64x2(t0, t2, 0x88))}};
  out[2] = {{(D)lanes_in_order(_mm512_shuffle_f64x2(t0, t2, 0xDD))}};
  out[1] = {{(D)lanes_in_order(_mm512_shuffle_f64x2(t1, t3, 0x88))}};
  out[3] = {{(D)lanes_in_order(_mm512_shuffle_f64x2(t1, t3, 0xDD))}};
}
// The first `fields` (≤ 8) of the neighbours' rows of `stride` doubles.
SCRIBESPH_LANE void load_rows(const double* base, std::size_t stride, int fields, const std::uint32_t* j,
                              V (&out)[8]) {
  __m512d row[8];
  const __mmask8 m = static_cast<__mmask8>((1u << fields) - 1u);
  for (int k = 0; k < 8; ++k) row[k] = _mm512_maskz_loadu_pd(m, base + stride * j[k]);
  transpose8(row, out);
}
// Lanes whose flag bits (a V of int64 bit patterns) have some of `bits` set, or none.
SCRIBESPH_LANE VM flags_set(V flags, std::int64_t bits) {
  return {_mm512_test_epi64_mask((__m512i)flags.r[0], _mm512_set1_epi64(bits))};
}
SCRIBESPH_LANE VM flags_clear(V flags, std::int64_t bits) {
  return {_mm512_testn_epi64_mask((__m512i)flags.r[0], _mm512_set1_epi64(bits))};
}
#else
// ---- SSE2, AVX2 and other architectures: masks as lanes of all ones or zeros.
struct VM {
  DM r[pieces];
};
SCRIBESPH_LANE VM operator<(V a, double b) { SCRIBESPH_PIECEWISE(VM, (DM)(a.r[q] < b)); }
SCRIBESPH_LANE VM operator<(V a, V b) { SCRIBESPH_PIECEWISE(VM, (DM)(a.r[q] < b.r[q])); }
SCRIBESPH_LANE VM operator&(VM a, VM b) { SCRIBESPH_PIECEWISE(VM, a.r[q] & b.r[q]); }
SCRIBESPH_LANE VM operator|(VM a, VM b) { SCRIBESPH_PIECEWISE(VM, a.r[q] | b.r[q]); }
SCRIBESPH_LANE VM all_lanes(bool on) { SCRIBESPH_PIECEWISE(VM, DM{} - static_cast<long long>(on)); }
SCRIBESPH_LANE V masked(VM m, V v) { SCRIBESPH_PIECEWISE(V, (D)((DM)v.r[q] & m.r[q])); }
SCRIBESPH_LANE V select(VM m, V a, V b) { SCRIBESPH_PIECEWISE(V, (D)(((DM)a.r[q] & m.r[q]) | ((DM)b.r[q] & ~m.r[q]))); }
SCRIBESPH_LANE VM valid_lanes(std::size_t remaining) {
  VM c;
  for (int k = 0; k < 8; ++k) c.r[k / width][k % width] = k < static_cast<long long>(remaining) ? -1 : 0;
  return c;
}
// float <-> double lane by lane with the conversion instructions: GCC 12 compiles the plain loops
// for AVX2 into code that skips the rounding to float (found by tests/sph/test_pair_sums.cpp), and
// __builtin_convertvector between these widths crashes it.
#if SCRIBESPH_PAIR_X86 && SCRIBESPH_PAIR_WIDTH == 4
SCRIBESPH_LANE VF to_float(V v) {
  const __m128 lo = _mm256_cvtpd_ps((__m256d)v.r[0]), hi = _mm256_cvtpd_ps((__m256d)v.r[1]);
  return (VF)_mm256_insertf128_ps(_mm256_castps128_ps256(lo), hi, 1);
}
SCRIBESPH_LANE V to_double(VF f) {
  const __m256 x = (__m256)f;
  return {{(D)_mm256_cvtps_pd(_mm256_castps256_ps128(x)), (D)_mm256_cvtps_pd(_mm256_extractf128_ps(x, 1))}};
}
#elif SCRIBESPH_PAIR_X86 && SCRIBESPH_PAIR_WIDTH == 2
SCRIBESPH_LANE VF to_float(V v) {
  float out[8];
  for (int q = 0; q < 4; ++q) _mm_storel_pi((__m64*)(out + 2 * q), _mm_cvtpd_ps((__m128d)v.r[q]));
  VF f;
  std::memcpy(&f, out, sizeof f);
  return f;
}
SCRIBESPH_LANE V to_double(VF f) {
  float in[8];
  std::memcpy(in, &f, sizeof in);
  V c;
  for (int q = 0; q < 4; ++q) c.r[q] = (D)_mm_cvtps_pd(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(in + 2 * q))));
  return c;
}
#else
SCRIBESPH_LANE V to_double(VF f) {
  V c;
  for (int k = 0; k < 8; ++k) c.r[k / width][k % width] = static_cast<double>(f[k]);
  return c;
}
SCRIBESPH_LANE VF to_float(V v) {
  VF f;
  for (int k = 0; k < 8; ++k) f[k] = static_cast<float>(v[k]);
  return f;
}
#endif
SCRIBESPH_LANE void store_shapes(float* out, VF s, std::size_t remaining) {
  const std::size_t n = remaining < lanes ? remaining : lanes;
  for (std::size_t k = 0; k < n; ++k) out[k] = s[k];
}
SCRIBESPH_LANE VF load_shapes(const float* in, std::size_t remaining) {
  VF s = {};
  const std::size_t n = remaining < lanes ? remaining : lanes;
  for (std::size_t k = 0; k < n; ++k) s[k] = in[k];
  return s;
}
#if SCRIBESPH_PAIR_X86 && SCRIBESPH_PAIR_WIDTH == 4
SCRIBESPH_LANE bool any(VM m) {
  const __m256i u = (__m256i)(m.r[0] | m.r[1]);
  return !_mm256_testz_si256(u, u);
}
SCRIBESPH_LANE V gather(const double* base, std::size_t stride, const std::uint32_t* j) {
  V c;
  for (int q = 0; q < 2; ++q) {
    c.r[q] = (D)_mm256_insertf128_pd(_mm256_castpd128_pd256(load_pair(base, stride, j + 4 * q)),
                                     load_pair(base, stride, j + 4 * q + 2), 1);
  }
  return c;
}
SCRIBESPH_LANE V lane_sqrt(V v) { return {{(D)_mm256_sqrt_pd((__m256d)v.r[0]), (D)_mm256_sqrt_pd((__m256d)v.r[1])}}; }
#elif SCRIBESPH_PAIR_X86 && SCRIBESPH_PAIR_WIDTH == 2
SCRIBESPH_LANE bool any(VM m) {
  return _mm_movemask_pd((__m128d)((m.r[0] | m.r[1]) | (m.r[2] | m.r[3]))) != 0;
}
SCRIBESPH_LANE V gather(const double* base, std::size_t stride, const std::uint32_t* j) {
  SCRIBESPH_PIECEWISE(V, (D)load_pair(base, stride, j + 2 * q));
}
SCRIBESPH_LANE V lane_sqrt(V v) { SCRIBESPH_PIECEWISE(V, (D)_mm_sqrt_pd((__m128d)v.r[q])); }
#else
SCRIBESPH_LANE bool any(VM m) {
  long long bits = 0;
  for (int k = 0; k < 8; ++k) bits |= m.r[k / width][k % width];
  return bits != 0;
}
SCRIBESPH_LANE V gather(const double* base, std::size_t stride, const std::uint32_t* j) {
  V c;
  for (int k = 0; k < 8; ++k) c.r[k / width][k % width] = base[stride * j[k]];
  return c;
}
SCRIBESPH_LANE V lane_sqrt(V v) {
  V c;
  for (int k = 0; k < 8; ++k) c.r[k / width][k % width] = __builtin_sqrt(v[k]);
  return c;
}
#endif
SCRIBESPH_LANE void load_records(const PairRecord* record, const std::uint32_t* j, V (&out)[8]) {
  for (int k = 0; k < 8; ++k) {
    const PairRecord& n = record[j[k]];
    const double fields[8] = {n.x, n.y, n.z, n.volume, n.vx, n.vy, n.vz, std::bit_cast<double>(n.flags)};
    for (int f = 0; f < 8; ++f) out[f].r[k / width][k % width] = fields[f];
  }
}
SCRIBESPH_LANE void load_rows(const double* base, std::size_t stride, int fields, const std::uint32_t* j,
                              V (&out)[8]) {
  for (int f = 0; f < fields; ++f) out[f] = gather(base + f, stride, j);
}
SCRIBESPH_LANE void load_stress(const PairStress* stress, const std::uint32_t* j, V (&out)[8]) {
  load_rows(stress->a, 8, 8, j, out);
}
SCRIBESPH_LANE void load_scalars(const PairScalars* scalars, const std::uint32_t* j, V (&out)[4]) {
  for (int f = 0; f < 4; ++f) out[f] = gather(&scalars->a22 + f, 4, j);
}
SCRIBESPH_LANE VM flags_set(V flags, std::int64_t bits) {
  SCRIBESPH_PIECEWISE(VM, (DM)(((DM)flags.r[q] & bits) != 0));
}
SCRIBESPH_LANE VM flags_clear(V flags, std::int64_t bits) {
  SCRIBESPH_PIECEWISE(VM, (DM)(((DM)flags.r[q] & bits) == 0));
}
#endif
#undef SCRIBESPH_PIECEWISE

// The pair terms themselves are sph/pair_terms.hpp's, instantiated with V: the same operations, lane
// by lane, as the GPU backend's one pair per thread.
SCRIBESPH_LANE V gradient_shape(const PairData& d, V r2) { return pair_gradient_shape(d, r2, d.inv_h); }
SCRIBESPH_LANE V artificial_stress_factor(const PairData& d, V r2) {
  return pair_artificial_stress_factor(d, r2, d.inv_h);
}

// A graded block's pairs (d.smoothing_length set): h_ij of the eight neighbours j of i.
SCRIBESPH_LANE PairSmoothing<V> smoothing_of(const PairData& d, std::size_t i, const std::uint32_t* j) {
  return pair_smoothing(d, d.smoothing_length[i], gather(d.smoothing_length, 1, j));
}

// Stage 3: M_i and G_i (without F(0)), and φ_ij of every in-support entry into the list's cache.
void gradient_sums(const PairData& d, const PairList& list, GradientSums& out) {
  const std::size_t i = list.i;
  const PairRecord& own = d.record[i];
  const V xix = splat(own.x), xiy = splat(own.y), xiz = splat(own.z);
  const V vix = splat(own.vx), viy = splat(own.vy), viz = splat(own.vz);
  const bool graded = d.smoothing_length != nullptr;
  V m[6], g[9];  // M: xx, yy, zz, xy, yz, xz; G row-major
  for (V& x : m) x = splat(0.0);
  for (V& x : g) x = splat(0.0);
  std::uint32_t pad[8];
  for (std::size_t e = 0; e < list.count; e += lanes) {
    const std::size_t remaining = list.count - e;
    const std::uint32_t* const j = group_indices(list.neighbours + e, remaining, i, pad);
    V n[8];  // x, y, z, volume, vx, vy, vz, flags of the eight neighbours
    load_records(d.record, j, n);
    const V rx = xix - n[0], ry = xiy - n[1], rz = xiz - n[2];
    const V r2 = rx * rx + ry * ry + rz * rz;
    const VM listed = valid_lanes(remaining) & flags_clear(n[7], pair_eroded);
    V phi;
    VM live;
    if (!graded) {
      live = (r2 < d.support2) & listed;
      if (!any(live)) continue;
      phi = gradient_shape(d, r2);
    } else {
      const PairSmoothing<V> s = smoothing_of(d, i, j);
      live = (r2 < s.support2) & listed;
      if (!any(live)) continue;
      phi = pair_gradient_shape(d, r2, s.inv_h) * s.scale;
    }
    // φ rounded to float, cached for stage 4, and used as rounded here so that both stages see
    // the same ∇W_ij (sph/solver.hpp: the stress power then balances the work of the forces).
    const VF shape = to_float(masked(live, phi));
    store_shapes(list.shapes + e, shape, remaining);
    const V f = -n[3] * to_double(shape);
    add_gradient_pair(rx, ry, rz, f, vix - n[4], viy - n[5], viz - n[6], m, g);
  }
  for (int k = 0; k < 6; ++k) out.m[k] = lane_sum(m[k]);
  for (int k = 0; k < 9; ++k) out.g[k] = lane_sum(g[k]);
}

// Stage 4: the stress, viscosity and artificial-stress sums (without F(0)), from the cached φ_ij.
void force_sums(const PairData& d, const PairList& list, ForceSums& out) {
  const std::size_t i = list.i;
  const PairRecord& own = d.record[i];
  const V xix = splat(own.x), xiy = splat(own.y), xiz = splat(own.z);
  const V vix = splat(own.vx), viy = splat(own.vy), viz = splat(own.vz);
  const double ci = d.scalars[i].sound_speed, rhoi = d.scalars[i].density;
  // Artificial stress acts on a pair when either particle is tensile.
  const bool tensile_i = (own.flags & pair_tensile) != 0;
  const VM as_on = all_lanes(d.artificial_stress_on);
  const double* const ri = d.artificial_stress + 6 * i;
  const bool graded = d.smoothing_length != nullptr;
  V svx = splat(0.0), svy = svx, svz = svx, sax = svx, say = svx, saz = svx, stx = svx, sty = svx, stz = svx;
  std::uint32_t pad[8];
  for (std::size_t e = 0; e < list.count; e += lanes) {
    const std::size_t remaining = list.count - e;
    const std::uint32_t* const j = group_indices(list.neighbours + e, remaining, i, pad);
    V n[8];  // x, y, z, volume, vx, vy, vz, flags of the eight neighbours
    load_records(d.record, j, n);
    const V rx = xix - n[0], ry = xiy - n[1], rz = xiz - n[2];
    const V r2 = rx * rx + ry * ry + rz * rz;
    const VM listed = valid_lanes(remaining) & flags_clear(n[7], pair_eroded);
    // The pair's h, 1/h and η²: the constants, or a graded block's h_ij.
    PairSmoothing<V> hs;
    VM live;
    if (!graded) {
      live = (r2 < d.support2) & listed;
      if (!any(live)) continue;
    } else {
      hs = smoothing_of(d, i, j);
      live = (r2 < hs.support2) & listed;
      if (!any(live)) continue;
    }
    const V phi = masked(live, to_double(load_shapes(list.shapes + e, remaining)));
    const V gx = rx * phi, gy = ry * phi, gz = rz * phi;
    const V vgx = gx * n[3], vgy = gy * n[3], vgz = gz * n[3];
    svx += vgx; svy += vgy; svz += vgz;
    V a[8], c[4];  // σ_j M_j⁻¹ (row-major, the ninth component apart); a22, m_j, ρ_j, c_j
    load_stress(d.stress, j, a);
    load_scalars(d.scalars, j, c);
    const V a22 = c[0];
    add_stress_pair(a, a22, vgx, vgy, vgz, sax, say, saz);
    // Dissipative and stabilising pair terms in the classic symmetric form m_j T_ij ∇_i W_ij.
    const V wx = vix - n[4], wy = viy - n[5], wz = viz - n[6];
    const V vr = wx * rx + wy * ry + wz * rz;
    const VM approaching = (vr < 0.0) & live;
    const VM tensile = (tensile_i ? live : flags_set(n[7], pair_tensile) & live) & as_on;
    const bool viscous = any(approaching), stabilised = any(tensile);
    if (!viscous && !stabilised) continue;
    V tgx = splat(0.0), tgy = tgx, tgz = tgx;
    if (viscous) {
      const V minus_pi =
          masked(approaching, graded ? pair_minus_viscosity(d, r2, vr, rhoi, c[2], ci, c[3], hs.h, hs.eta2)
                                     : pair_minus_viscosity(d, r2, vr, rhoi, c[2], ci, c[3], d.h, d.eta2));
      tgx = gx * minus_pi; tgy = gy * minus_pi; tgz = gz * minus_pi;
    }
    if (stabilised) {
      const V f = masked(tensile, graded ? pair_artificial_stress_factor(d, r2, hs.inv_h) : artificial_stress_factor(d, r2));
      V r[8];  // R_j: xx, yy, zz, xy, yz, xz
      load_rows(d.artificial_stress, 6, 6, j, r);
      add_artificial_stress_pair(ri, r, f, gx, gy, gz, tgx, tgy, tgz);
    }
    const V mj = c[1];
    add_dissipative_pair(mj, tgx, tgy, tgz, stx, sty, stz);
  }
  out.volume_gradient[0] = lane_sum(svx); out.volume_gradient[1] = lane_sum(svy); out.volume_gradient[2] = lane_sum(svz);
  out.stress_gradient[0] = lane_sum(sax); out.stress_gradient[1] = lane_sum(say); out.stress_gradient[2] = lane_sum(saz);
  out.dissipative[0] = lane_sum(stx); out.dissipative[1] = lane_sum(sty); out.dissipative[2] = lane_sum(stz);
}

#undef SCRIBESPH_LANE
