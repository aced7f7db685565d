// The SIMD pair loops (sph/pair_sums.hpp) against a plain reference, and against each other: every
// instruction set this CPU has must give the same bits as the portable SSE2 path, both for the sums
// of one particle and for a whole run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "sph/kernel.hpp"
#include "sph/pair_sums.hpp"
#include "sph/solver_fixture.hpp"

namespace {
using namespace scribesph;
using sph::SimdIsa;

const SimdIsa all_isas[] = {SimdIsa::sse2, SimdIsa::avx2, SimdIsa::avx512};

// A random cloud of particles at about unit spacing (1 µm), some eroded and some tensile, with
// random fields, and lists of every length from 0 to 40 that mix in-support and skin entries.
struct Cloud {
  static constexpr double spacing = 1e-6;
  sph::Kernel kernel{setup::KernelKind::wendland_c2, 1.3e-6};
  std::vector<sph::PairRecord> record;
  std::vector<double> mass, density, sound_speed, corrected_stress, artificial_stress;  // 1, 1, 1, 9, 6 each
  std::vector<sph::PairStress> stress;  // the solver's layout of the same values
  std::vector<sph::PairScalars> scalars;
  std::vector<std::vector<std::uint32_t>> lists;

  explicit Cloud(setup::KernelKind kind, unsigned seed = 3, std::size_t n = 300) : kernel(kind, 1.3e-6) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double box = 4.0 * spacing;
    for (std::size_t i = 0; i < n; ++i) {
      sph::PairRecord r;
      r.x = box * u(rng); r.y = box * u(rng); r.z = box * u(rng);
      r.volume = spacing * spacing * spacing * (1.0 + 0.1 * u(rng));
      r.vx = 10 * u(rng); r.vy = 10 * u(rng); r.vz = 10 * u(rng);
      r.flags = (i % 11 == 5 ? std::int64_t{sph::pair_eroded} : 0) | (i % 3 == 0 ? std::int64_t{sph::pair_tensile} : 0);
      record.push_back(r);
      mass.push_back(3000.0 * r.volume);
      density.push_back(3000.0 * (1.0 + 0.01 * u(rng)));
      sound_speed.push_back(8000.0 * (1.0 + 0.1 * u(rng)));
      for (int k = 0; k < 9; ++k) corrected_stress.push_back(1e9 * u(rng));
      for (int k = 0; k < 6; ++k) artificial_stress.push_back(1e3 * u(rng));
      sph::PairStress a;
      for (int k = 0; k < 8; ++k) a.a[k] = corrected_stress[9 * i + k];
      stress.push_back(a);
      scalars.push_back({corrected_stress[9 * i + 8], mass.back(), density.back(), sound_speed.back()});
    }
    // List of particle i: the first (i % 41) others within 1.2 support radii, in index order.
    const double reach2 = std::pow(1.2 * kernel.support_radius(), 2);
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<std::uint32_t> l;
      for (std::size_t j = 0; j < n && l.size() < i % 41; ++j) {
        const double dx = record[i].x - record[j].x, dy = record[i].y - record[j].y, dz = record[i].z - record[j].z;
        if (j != i && dx * dx + dy * dy + dz * dz < reach2) l.push_back(static_cast<std::uint32_t>(j));
      }
      lists.push_back(l);
    }
  }

  sph::PairData data() const {
    sph::PairData d;
    d.record = record.data();
    d.stress = stress.data();
    d.scalars = scalars.data();
    d.artificial_stress = artificial_stress.data();
    d.wendland = kernel.kind() == setup::KernelKind::wendland_c2;
    d.h = kernel.h();
    d.inv_h = 1.0 / kernel.h();
    d.support2 = kernel.support_radius() * kernel.support_radius();
    d.kernel_norm = kernel.value(0.0);
    d.inv_w_spacing = 1.0 / kernel.value(spacing);
    d.eta2 = 0.01 * d.h * d.h;
    d.alpha = 1.0;
    d.beta = 2.0;
    d.artificial_stress_on = true;
    return d;
  }
};

struct Results {
  std::vector<sph::GradientSums> gradient;
  std::vector<sph::ForceSums> force;
  std::vector<std::vector<float>> shapes;
};

Results evaluate(const Cloud& cloud, SimdIsa isa) {
  const sph::PairKernels k = sph::pair_kernels(isa);
  EXPECT_EQ(k.isa, isa);
  const sph::PairData d = cloud.data();
  Results r;
  for (std::size_t i = 0; i < cloud.record.size(); ++i) {
    std::vector<float> shapes(cloud.lists[i].size(), -1.0f);
    const sph::PairList list{i, cloud.lists[i].data(), cloud.lists[i].size(), shapes.data()};
    sph::GradientSums g;
    k.gradient(d, list, g);
    sph::ForceSums f;
    k.force(d, list, f);
    r.gradient.push_back(g);
    r.force.push_back(f);
    r.shapes.push_back(shapes);
  }
  return r;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The sums written out one neighbour after the other, the equations of sph/solver.hpp term by term.
struct Reference {
  double m[6] = {}, g[9] = {}, vg[3] = {}, ag[3] = {}, tg[3] = {};
  std::vector<float> shapes;
};

Reference reference(const Cloud& c, std::size_t i) {
  const sph::PairData d = c.data();
  const sph::PairRecord& a = c.record[i];
  Reference out;
  for (const std::uint32_t j : c.lists[i]) {
    const sph::PairRecord& b = c.record[j];
    const double r[3] = {a.x - b.x, a.y - b.y, a.z - b.z};
    const double w[3] = {a.vx - b.vx, a.vy - b.vy, a.vz - b.vz};
    const double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    const bool live = r2 < d.support2 && !(b.flags & sph::pair_eroded);
    const float shape = live ? static_cast<float>(c.kernel.gradient_shape(std::sqrt(r2))) : 0.0f;
    out.shapes.push_back(shape);
    if (!live) continue;
    const double phi = shape;
    const double f = -b.volume * phi;
    const int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {0, 2}};
    for (int k = 0; k < 6; ++k) out.m[k] += f * r[pairs[k][0]] * r[pairs[k][1]];
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) out.g[3 * p + q] += w[p] * f * r[q];
    // Force sums.
    double grad[3], tgrad[3] = {0, 0, 0};
    for (int p = 0; p < 3; ++p) grad[p] = r[p] * phi;
    for (int p = 0; p < 3; ++p) {
      out.vg[p] += b.volume * grad[p];
      for (int q = 0; q < 3; ++q) out.ag[p] += c.corrected_stress[9 * j + 3 * p + q] * b.volume * grad[q];
    }
    const double vr = w[0] * r[0] + w[1] * r[1] + w[2] * r[2];
    if (vr < 0.0) {
      const double mu = d.h * vr / (r2 + d.eta2);
      const double rho_mean = 0.5 * (c.density[i] + c.density[j]);
      const double c_mean = 0.5 * (c.sound_speed[i] + c.sound_speed[j]);
      const double pi = (-d.alpha * c_mean * mu + d.beta * mu * mu) / rho_mean;
      for (int p = 0; p < 3; ++p) tgrad[p] -= pi * grad[p];
    }
    if ((a.flags | b.flags) & sph::pair_tensile) {
      const double wr = c.kernel.value(std::sqrt(r2)) * d.inv_w_spacing;
      const double f4 = wr * wr * wr * wr;
      const double* ri = &c.artificial_stress[6 * i];
      const double* rj = &c.artificial_stress[6 * j];
      const double q[3][3] = {{ri[0] + rj[0], ri[3] + rj[3], ri[5] + rj[5]},
                              {ri[3] + rj[3], ri[1] + rj[1], ri[4] + rj[4]},
                              {ri[5] + rj[5], ri[4] + rj[4], ri[2] + rj[2]}};
      for (int p = 0; p < 3; ++p)
        for (int k = 0; k < 3; ++k) tgrad[p] += f4 * q[p][k] * grad[k];
    }
    for (int p = 0; p < 3; ++p) out.tg[p] += c.mass[j] * tgrad[p];
  }
  return out;
}

// |a − b| within `rel` of the size of the terms summed (`scale`).
void expect_close(double got, double want, double scale, const char* what, std::size_t i) {
  EXPECT_LE(std::fabs(got - want), 1e-12 * scale + 1e-300) << what << " of particle " << i << ": " << got
                                                            << " against " << want;
}

class PairSums : public ::testing::TestWithParam<setup::KernelKind> {};

TEST_P(PairSums, MatchTheTermByTermReference) {
  const Cloud cloud(GetParam());
  const Results r = evaluate(cloud, SimdIsa::sse2);
  std::size_t nonzero_viscous = 0;
  for (std::size_t i = 0; i < cloud.record.size(); ++i) {
    const Reference ref = reference(cloud, i);
    ASSERT_EQ(ref.shapes.size(), r.shapes[i].size());
    for (std::size_t e = 0; e < ref.shapes.size(); ++e) {
      // Entries in the support get φ; the others are left alone or zeroed (stage 4 masks them).
      if (ref.shapes[e] != 0.0f) EXPECT_EQ(r.shapes[i][e], ref.shapes[e]) << "particle " << i << " entry " << e;
      else EXPECT_TRUE(r.shapes[i][e] == 0.0f || r.shapes[i][e] == -1.0f) << "particle " << i << " entry " << e;
    }
    double ms = 0.0, gs = 0.0, vs = 0.0, as = 0.0, ts = 0.0;
    for (const double x : ref.m) ms = std::max(ms, std::fabs(x));
    for (const double x : ref.g) gs = std::max(gs, std::fabs(x));
    for (const double x : ref.vg) vs = std::max(vs, std::fabs(x));
    for (const double x : ref.ag) as = std::max(as, std::fabs(x));
    for (const double x : ref.tg) ts = std::max(ts, std::fabs(x));
    // The scale: the largest sum of the particle times the list length (round-off grows with it).
    const double len = static_cast<double>(cloud.lists[i].size()) + 1.0;
    for (int k = 0; k < 6; ++k) expect_close(r.gradient[i].m[k], ref.m[k], len * ms, "M", i);
    for (int k = 0; k < 9; ++k) expect_close(r.gradient[i].g[k], ref.g[k], len * gs, "G", i);
    for (int k = 0; k < 3; ++k) {
      expect_close(r.force[i].volume_gradient[k], ref.vg[k], len * vs, "sum V grad W", i);
      expect_close(r.force[i].stress_gradient[k], ref.ag[k], len * as, "sum sigma M^-1 V grad W", i);
      // The dissipative sums carry a division and a square root: relative 1e-12 still holds.
      expect_close(r.force[i].dissipative[k], ref.tg[k], len * ts, "sum m T grad W", i);
    }
    if (ts > 0.0) ++nonzero_viscous;
  }
  // The cloud exercises the dissipative terms at all.
  EXPECT_GT(nonzero_viscous, 100u);
}

TEST_P(PairSums, EveryInstructionSetGivesTheSameBits) {
  const Cloud cloud(GetParam());
  const Results portable = evaluate(cloud, SimdIsa::sse2);
  for (const SimdIsa isa : all_isas) {
    if (!sph::simd_isa_supported(isa)) {
      std::printf("[ SKIPPED  ] %s: not supported by this CPU\n", sph::simd_isa_name(isa));
      continue;
    }
    const Results r = evaluate(cloud, isa);
    for (std::size_t i = 0; i < cloud.record.size(); ++i) {
      for (int k = 0; k < 6; ++k) ASSERT_TRUE(same_bits(r.gradient[i].m[k], portable.gradient[i].m[k])) << sph::simd_isa_name(isa) << " M, particle " << i;
      for (int k = 0; k < 9; ++k) ASSERT_TRUE(same_bits(r.gradient[i].g[k], portable.gradient[i].g[k])) << sph::simd_isa_name(isa) << " G, particle " << i;
      for (int k = 0; k < 3; ++k) {
        ASSERT_TRUE(same_bits(r.force[i].volume_gradient[k], portable.force[i].volume_gradient[k])) << sph::simd_isa_name(isa) << " particle " << i;
        ASSERT_TRUE(same_bits(r.force[i].stress_gradient[k], portable.force[i].stress_gradient[k])) << sph::simd_isa_name(isa) << " particle " << i;
        ASSERT_TRUE(same_bits(r.force[i].dissipative[k], portable.force[i].dissipative[k])) << sph::simd_isa_name(isa) << " particle " << i;
      }
      ASSERT_EQ(r.shapes[i], portable.shapes[i]) << sph::simd_isa_name(isa) << " particle " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, PairSums,
                         ::testing::Values(setup::KernelKind::wendland_c2, setup::KernelKind::cubic_spline));

// A JH-2 block hit by a slab, eroding: 40 steps on each instruction set give the same bits.
TEST(PairSumsRun, EveryInstructionSetRunsTheSameSteps) {
  setup::Case c = scribesph::testing::block_case(9, 8, 7);
  scribesph::testing::with_viscosity_and_artificial_stress(c);
  setup::MaterialSettings m;
  m.name = "solid";
  m.model = "jh2";
  m.preset = "sic_matrix";
  m.overrides = {{"FS", "0.002"}};  // fails early: erosion in the run
  c.materials = {m};
  c.workpiece.velocity_regions = {{{0, -4e-6, -7e-6}, {2e-6, 4e-6, 0}, {400.0, 0, 0}}};
  std::vector<sph::Particles> finals;
  const SimdIsa order[] = {SimdIsa::sse2, SimdIsa::sse2, SimdIsa::avx2, SimdIsa::avx512};
  for (const SimdIsa isa : order) {
    if (!sph::simd_isa_supported(isa)) continue;
    setup::Workpiece w = setup::build_workpiece(c);
    w.solver.simd = isa;
    sph::Solver solver(w.particles, std::move(w.materials), w.solver);
    ASSERT_EQ(solver.simd_isa(), isa);
    solver.initialise();
    for (int s = 0; s < 40; ++s) solver.step();
    finals.push_back(w.particles);
  }
  ASSERT_GE(finals.size(), 1u);
  std::size_t eroded = 0;
  for (std::size_t i = 0; i < finals[0].size(); ++i) eroded += finals[0].is_eroded(i) ? 1 : 0;
  EXPECT_GT(eroded, 0u);  // the run took the erosion branch
  for (std::size_t k = 1; k < finals.size(); ++k) {
    for (std::size_t i = 0; i < finals[0].size(); ++i) {
      ASSERT_EQ(finals[k].position[i], finals[0].position[i]) << "run " << k << " particle " << i;
      ASSERT_EQ(finals[k].velocity[i], finals[0].velocity[i]) << "particle " << i;
      ASSERT_EQ(finals[k].state[i].stress(), finals[0].state[i].stress()) << "particle " << i;
      ASSERT_EQ(finals[k].flags[i], finals[0].flags[i]) << "particle " << i;
    }
  }
}

}  // namespace
