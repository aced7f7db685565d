// The work of a kick's parts of the acceleration (sph/kick_work.hpp): for a kick of length h from v
// to v' = v + a h with a = a_c + a_d + a_e (conservative, dissipative, external), the kinetic
// energy changes by exactly m a . (v + v')/2 h, so that
//   ΔK/m = a_c . (v + v')/2 h − heat + external,
// heat = −a_d . (v + v')/2 h and external = a_e . (v + v')/2 h, to round-off, for any vectors; and
// over the two half kicks of a step the parts add up to the step's kinetic energy change.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sph/kick_work.hpp"

namespace {
using namespace scribesph;

TEST(KickWork, PartsAddUpToTheKineticEnergyChangeExactly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&](double scale) { return Vec3{u(rng), u(rng), u(rng)} * scale; };
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec3 v = vec(50.0), conservative = vec(1e12), dissipative = vec(1e12), external = vec(1e12);
    const double h = 1e-11 * (1.0 + u(rng));
    const Vec3 after = v + (conservative + dissipative + external) * h;
    const sph::KickWork w = sph::kick_work(dissipative, external, v, after, h);
    const double conservative_work = dot(conservative, (v + after) * (0.5 * h));
    const double kinetic_change = 0.5 * (norm2(after) - norm2(v));
    const double scale = 0.5 * (norm2(after) + norm2(v));
    EXPECT_NEAR(conservative_work - w.heat + w.external, kinetic_change, 1e-13 * scale) << trial;
  }
}

TEST(KickWork, ViscousDragHeatsAndAPushWorks) {
  // A particle at 2 m/s along x, braked by a dissipative 1e10 m/s² and pushed on by an external
  // 1e10 m/s² along x, over h = 1e-11 s: v' = 2 + (−1 + 1)·0.1 = 2, mean 2 m/s, so the drag
  // makes 1e10·2·1e-11 = 0.2 J/kg of heat and the push does 0.2 J/kg of work.
  const sph::KickWork w = sph::kick_work({-1e10, 0, 0}, {1e10, 0, 0}, {2, 0, 0}, {2, 0, 0}, 1e-11);
  EXPECT_DOUBLE_EQ(w.heat, 0.2);
  EXPECT_DOUBLE_EQ(w.external, 0.2);
  // Sideways forces on a particle moving along x work only through the sideways velocity they give
  // it, whose mean over the kick is half what they gave (0.05 m/s): the drag along +y then takes
  // heat out of the account (it accelerates), the push along −z works on it.
  const sph::KickWork side = sph::kick_work({0, 1e10, 0}, {0, 0, -1e10}, {2, 0, 0}, {2, 0.1, -0.1}, 1e-11);
  EXPECT_NEAR(side.heat, -1e10 * 0.05 * 1e-11, 1e-18);
  EXPECT_NEAR(side.external, 1e10 * 0.05 * 1e-11, 1e-18);
}

}  // namespace
