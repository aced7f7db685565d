// The contact law by hand: normal penalty force, Coulomb stick and slip, history in the tangent plane,
// and the default stiffness keeping penetration under 10 % of the spacing at HEL-level pressure.
#include <gtest/gtest.h>

#include "contact/penalty.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::contact;

PenaltyParameters parameters() {
  PenaltyParameters p;
  p.normal_stiffness = 1000.0;     // N/m
  p.tangential_stiffness = 500.0;  // N/m
  p.friction = 0.35;
  return p;
}

TEST(Penalty, NormalForceIsStiffnessTimesPenetration) {
  const ContactForce f = penalty_contact(2e-3, {0, 0, 1}, {0, 0, -1}, 1e-6, {}, parameters());
  EXPECT_DOUBLE_EQ(f.normal_force, 2.0);  // 1000 N/m * 2 mm
  EXPECT_DOUBLE_EQ(f.force.z, 2.0);
  EXPECT_DOUBLE_EQ(f.force.x, 0.0);
  EXPECT_FALSE(f.slipping);
  // Damping adds -c v_n while approaching, and never pulls.
  PenaltyParameters damped = parameters();
  damped.damping = 0.5;
  EXPECT_DOUBLE_EQ(penalty_contact(2e-3, {0, 0, 1}, {0, 0, -1}, 1e-6, {}, damped).normal_force, 2.5);
  EXPECT_DOUBLE_EQ(penalty_contact(2e-3, {0, 0, 1}, {0, 0, 10}, 1e-6, {}, damped).normal_force, 0.0);
}

TEST(Penalty, SeparatedGivesNothingAndClearsHistory) {
  const ContactForce f = penalty_contact(-1e-6, {0, 0, 1}, {1, 0, 0}, 1e-6, {0.3, 0, 0}, parameters());
  EXPECT_EQ(f.force, (Vec3{}));
  EXPECT_EQ(f.tangential_history, (Vec3{}));
}

TEST(Penalty, StickBuildsTractionAgainstSliding) {
  // F_n = 1 N, mu F_n = 0.35 N. Sliding at 2 m/s along +x for dt = 1e-4 s: trial = -500 * 2e-4 = -0.1 N.
  const ContactForce f = penalty_contact(1e-3, {0, 0, 1}, {2, 0, 0}, 1e-4, {}, parameters());
  EXPECT_FALSE(f.slipping);
  EXPECT_NEAR(f.force.x, -0.1, 1e-15);
  EXPECT_NEAR(f.tangential_history.x, -0.1, 1e-15);
  // The next step adds another -0.1 N.
  const ContactForce g =
      penalty_contact(1e-3, {0, 0, 1}, {2, 0, 0}, 1e-4, f.tangential_history, parameters());
  EXPECT_NEAR(g.force.x, -0.2, 1e-15);
  EXPECT_FALSE(g.slipping);
}

TEST(Penalty, SlipReturnsToTheCoulombCone) {
  // Trial -0.5 N along x and 0 along y exceeds 0.35 N: returned to -0.35 N along the trial direction.
  const ContactForce f = penalty_contact(1e-3, {0, 0, 1}, {10, 0, 0}, 1e-4, {}, parameters());
  EXPECT_TRUE(f.slipping);
  EXPECT_NEAR(f.force.x, -0.35, 1e-15);
  EXPECT_NEAR(f.force.z, 1.0, 1e-15);
  EXPECT_NEAR(norm(f.tangential_history), 0.35, 1e-15);
  // Diagonal sliding: 3-4-5 trial of 0.5 N returns to 0.35 N along (-0.6, -0.8).
  const ContactForce d = penalty_contact(1e-3, {0, 0, 1}, {6, 8, 0}, 1e-4, {}, parameters());
  EXPECT_TRUE(d.slipping);
  EXPECT_NEAR(d.force.x, -0.21, 1e-15);
  EXPECT_NEAR(d.force.y, -0.28, 1e-15);
  // Reversing: stored -0.35 N, sliding back at 2 m/s gives -0.35 + 0.1 = -0.25 N, stick again.
  const ContactForce r =
      penalty_contact(1e-3, {0, 0, 1}, {-2, 0, 0}, 1e-4, f.tangential_history, parameters());
  EXPECT_FALSE(r.slipping);
  EXPECT_NEAR(r.force.x, -0.25, 1e-15);
}

TEST(Penalty, HistoryTurnsWithTheNormal) {
  // Stored 0.2 N along x with normal z; the normal tilts to (sin, 0, cos): the history is rotated into
  // the new tangent plane with its length kept, and with no sliding stays 0.2 N.
  const double a = 0.3;
  const Vec3 n{std::sin(a), 0, std::cos(a)};
  const ContactForce f = penalty_contact(1e-3, n, {0, 0, 0}, 1e-4, {0.2, 0, 0}, parameters());
  EXPECT_NEAR(dot(f.tangential_history, n), 0.0, 1e-15);
  EXPECT_NEAR(norm(f.tangential_history), 0.2, 1e-15);
  EXPECT_NEAR(f.tangential_history.x, 0.2 * std::cos(a), 1e-15);
}

TEST(Penalty, DefaultStiffnessKeepsPenetrationUnderTenPercent) {
  // The paper's SiC: K1 = 220 GPa; fibre G = 56.67 GPa (the softer phase), matrix G = 170 GPa.
  const double spacing = 1e-6;
  const double hel = 11.7e9;
  for (double shear : {56.67e9, 170e9}) {
    const double p_wave = 220e9 + 4.0 / 3.0 * shear;
    const PenaltyParameters k = default_penalty_parameters(p_wave, spacing, 0.35);
    EXPECT_DOUBLE_EQ(k.normal_stiffness, p_wave * spacing);
    // Pressed with the HEL over its area s^2: the penetration where the spring balances that force.
    const double force = hel * spacing * spacing;
    const double penetration = force / k.normal_stiffness;
    EXPECT_LT(penetration, 0.1 * spacing);
    EXPECT_NEAR(penalty_contact(penetration, {0, 0, 1}, {}, 1e-9, {}, k).normal_force, force, 1e-12 * force);
    // Even at 2.5 times the HEL.
    EXPECT_LT(2.5 * force / k.normal_stiffness, 0.1 * spacing);
  }
  EXPECT_DOUBLE_EQ(default_penalty_stiffness(300e9, 1e-6, 2.0), 2 * 300e9 * 1e-6);
}

}  // namespace
