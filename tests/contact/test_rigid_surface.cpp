// Signed distance to the grain: mesh pseudo-normal distance against the analytic box and sphere,
// the exact convex distance of the tetra, and the cheap rejection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <random>

#include "contact/rigid_surface.hpp"
#include "core/error.hpp"
#include "geometry/grain_shapes.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::contact;
using namespace scribesph::geometry;

// An axis-aligned box [lo, hi] as 12 outward triangles.
TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.push_back({(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z});
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// Exact signed distance of an axis-aligned box.
double box_sdf(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  const Vec3 q{std::abs(p.x - c.x) - h.x, std::abs(p.y - c.y) - h.y, std::abs(p.z - c.z) - h.z};
  const Vec3 outside{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
  return norm(outside) + std::min(std::max({q.x, q.y, q.z}), 0.0);
}

TEST(RigidSurface, CubeMeshMatchesBoxSdfEverywhere) {
  const Vec3 lo{-1e-6, -2e-6, -0.5e-6}, hi{2e-6, 1e-6, 1.5e-6};
  const RigidSurface surface = RigidSurface::from_mesh(box_mesh(lo, hi));
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> coordinate(-4e-6, 4e-6);
  for (int n = 0; n < 20000; ++n) {
    const Vec3 p{coordinate(rng), coordinate(rng), coordinate(rng)};
    const SurfaceQuery q = surface.query(p);
    ASSERT_NEAR(q.signed_distance, box_sdf(p, lo, hi), 1e-18) << n;
    ASSERT_NEAR(norm(q.normal), 1.0, 1e-12);
    // The closest point lies at |sd| from p, along the normal.
    ASSERT_NEAR(norm(p - (q.closest_point + q.signed_distance * q.normal)), 0.0, 1e-17);
  }
  // Points exactly on an edge and a corner's diagonal, outside: vertex and edge pseudo-normals.
  EXPECT_NEAR(surface.query(hi + Vec3{1e-6, 1e-6, 1e-6}).signed_distance, std::sqrt(3.0) * 1e-6, 1e-18);
  EXPECT_NEAR(surface.query(Vec3{hi.x + 1e-6, hi.y + 1e-6, 0}).signed_distance, std::sqrt(2.0) * 1e-6, 1e-18);
}

TEST(RigidSurface, SphereMeshWithinChordError) {
  const double radius = 10e-6;
  const TriangleMesh mesh = icosphere(radius, 4);
  const double chord = icosphere_chord_error(mesh, radius);
  const RigidSurface meshed = RigidSurface::from_mesh(mesh);
  const RigidSurface exact = RigidSurface::sphere({0, 0, 0}, radius);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-2 * radius, 2 * radius);
  for (int n = 0; n < 5000; ++n) {
    const Vec3 p{coordinate(rng), coordinate(rng), coordinate(rng)};
    const double sd = exact.query(p).signed_distance;
    ASSERT_NEAR(sd, norm(p) - radius, 1e-18);
    const double meshed_sd = meshed.query(p).signed_distance;
    ASSERT_LE(std::abs(meshed_sd - sd), chord * (1 + 1e-9)) << n;
    if (std::abs(sd) > chord) {
      ASSERT_EQ(meshed_sd < 0, sd < 0) << n;
    }
  }
}

TEST(RigidSurface, ConvexTetraIsExactAndAgreesWithMesh) {
  const TetraGrain g = make_tetra(tetra_preset("paper_20ms"), 20e-6);
  const TriangleMesh mesh = tetra_mesh(g);
  const RigidSurface convex = RigidSurface::convex(mesh);
  const RigidSurface general = RigidSurface::from_mesh(mesh);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(-90e-6, 30e-6), y(-30e-6, 30e-6), z(-10e-6, 30e-6);
  int inside = 0;
  for (int n = 0; n < 20000; ++n) {
    const Vec3 p{x(rng), y(rng), z(rng)};
    const SurfaceQuery a = convex.query(p), b = general.query(p);
    ASSERT_NEAR(a.signed_distance, b.signed_distance, 1e-17) << n;
    inside += a.signed_distance < 0;
  }
  EXPECT_GT(inside, 100);
  // Just below A the grain is 1 um away; a point above A inside the grain pushes out of a face.
  const SurfaceQuery below = convex.query({0, 0, -1e-6});
  EXPECT_NEAR(below.signed_distance, 1e-6, 1e-18);
  EXPECT_NEAR(below.normal.z, -1.0, 1e-12);
  EXPECT_THROW(RigidSurface::convex([] {
                 TriangleMesh m = box_mesh({0, 0, 0}, {1, 1, 1});
                 m.vertices[7] = {0.5, 0.5, 0.5};  // a dent: not convex
                 return m;
               }()),
               InputError);
}

TEST(RigidSurface, WorldQueryAndRejection) {
  const RigidSurface s = RigidSurface::sphere({0, 0, 0}, 1e-6);
  const Vec3 t{5e-6, 0, 0};
  const SurfaceQuery q = s.query_world({5e-6, 0, 0.5e-6}, t);
  EXPECT_NEAR(q.signed_distance, -0.5e-6, 1e-18);
  EXPECT_NEAR(q.normal.z, 1.0, 1e-15);
  EXPECT_NEAR(q.closest_point.x, 5e-6, 1e-18);
  EXPECT_TRUE(s.may_contact({1.2e-6, 0, 0}, 0.3e-6));
  EXPECT_FALSE(s.may_contact({1.2e-6, 0, 0}, 0.1e-6));
  const RigidSurface m = RigidSurface::from_mesh(box_mesh({0, 0, 0}, {1, 1, 1}));
  EXPECT_FALSE(m.may_contact({2, 0.5, 0.5}, 0.5));
  EXPECT_TRUE(m.may_contact({1.4, 0.5, 0.5}, 0.5));

  GrainShapeSettings tetra;
  tetra.shape = shapes::Tetra::with_preset("paper_40ms");
  EXPECT_EQ(RigidSurface::from_grain(make_grain_geometry(tetra)).kind(), RigidSurface::Kind::convex);
  EXPECT_EQ(RigidSurface::from_grain(make_grain_geometry(tetra), false).kind(), RigidSurface::Kind::mesh);
}

// ---- Indenters -------------------------------------------------------------------------------

GrainShapeSettings indenter(GrainShapeParameters shape) {
  GrainShapeSettings s;
  s.shape = shape;
  s.depth_of_cut = 2e-6;  // height 1.5 * 2 um + 5 um = 8 um
  return s;
}

TEST(RigidSurface, PyramidsAreExactConvexSolids) {
  const double deg = std::numbers::pi / 180.0;
  for (const auto& [shape, psi] : {std::pair<GrainShapeParameters, double>{shapes::Berkovich::Parameters{}, 65.27 * deg},
                                   std::pair<GrainShapeParameters, double>{shapes::Vickers::Parameters{}, 68.0 * deg}}) {
    const GrainGeometry grain = make_grain_geometry(indenter(shape));
    const RigidSurface surface = RigidSurface::from_grain(grain);
    ASSERT_EQ(surface.kind(), RigidSurface::Kind::convex);
    // Below the apex: the apex is nearest.
    SurfaceQuery q = surface.query({0, 0, -0.5e-6});
    EXPECT_NEAR(q.signed_distance, 0.5e-6, 1e-18);
    EXPECT_NEAR(q.normal.z, -1.0, 1e-12);
    // On the axis inside, 1 um above the apex: every side plane x cos(psi) - z sin(psi) = 0 (turned)
    // is z sin(psi) away, the top 7 um.
    q = surface.query({0, 0, 1e-6});
    EXPECT_NEAR(q.signed_distance, -1e-6 * std::sin(psi), 1e-18);
    // Off the face that faces +x, along its outward normal (cos(psi), 0, -sin(psi)) from the point of
    // the face at height 3 um on its centre line, inside and outside.
    const Vec3 n{std::cos(psi), 0, -std::sin(psi)};
    const Vec3 on_face{3e-6 * std::tan(psi), 0, 3e-6};
    for (const double d : {-0.4e-6, 0.3e-6}) {
      q = surface.query(on_face + d * n);
      EXPECT_NEAR(q.signed_distance, d, 1e-17);
      EXPECT_NEAR(norm(q.normal - n), 0.0, 1e-9);
      EXPECT_NEAR(norm(q.closest_point - on_face), 0.0, 1e-17);
    }
    // The general mesh distance agrees everywhere.
    const RigidSurface general = RigidSurface::from_grain(grain, false);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> xy(-25e-6, 25e-6), z(-3e-6, 11e-6);
    for (int k = 0; k < 5000; ++k) {
      const Vec3 p{xy(rng), xy(rng), z(rng)};
      ASSERT_NEAR(surface.query(p).signed_distance, general.query(p).signed_distance, 1e-17) << k;
    }
  }
}

TEST(RigidSurface, ConeSignedDistanceAtHandComputedPoints) {
  const double alpha = 60.0 * std::numbers::pi / 180.0, height = 4e-6;
  const RigidSurface cone = RigidSurface::cone(alpha, height);
  ASSERT_EQ(cone.kind(), RigidSurface::Kind::cone);
  const double rim = height * std::tan(alpha);
  const double c = std::cos(alpha), s = std::sin(alpha);
  // Below the apex, above the top, inside on the axis (nearest the side until z sin(alpha) = H - z).
  SurfaceQuery q = cone.query({0, 0, -1e-6});
  EXPECT_NEAR(q.signed_distance, 1e-6, 1e-18);
  EXPECT_NEAR(q.normal.z, -1.0, 1e-15);
  q = cone.query({0, 0, height + 0.5e-6});
  EXPECT_NEAR(q.signed_distance, 0.5e-6, 1e-18);
  EXPECT_NEAR(q.normal.z, 1.0, 1e-15);
  q = cone.query({0, 0, 1e-6});
  EXPECT_NEAR(q.signed_distance, -1e-6 * s, 1e-18);
  q = cone.query({0, 0, 3.9e-6});
  EXPECT_NEAR(q.signed_distance, -0.1e-6, 1e-18);
  EXPECT_NEAR(q.normal.z, 1.0, 1e-15);
  // Along the side's outward normal from a point of the side at height 2 um, at azimuth 30 deg.
  const double phi = 30.0 * std::numbers::pi / 180.0;
  const Vec3 e_r{std::cos(phi), std::sin(phi), 0};
  const Vec3 on_side = 2e-6 * std::tan(alpha) * e_r + Vec3{0, 0, 2e-6};
  const Vec3 n = c * e_r - Vec3{0, 0, s};
  for (const double d : {-0.3e-6, 0.6e-6}) {
    q = cone.query(on_side + d * n);
    EXPECT_NEAR(q.signed_distance, d, 1e-18) << d;
    EXPECT_NEAR(norm(q.normal - n), 0.0, 1e-12);
    EXPECT_NEAR(norm(q.closest_point - on_side), 0.0, 1e-18);
  }
  // Beyond the rim, in the corner's normal cone: the rim is nearest, at distance sqrt(a^2 + b^2).
  q = cone.query({rim + 0.3e-6, 0, height + 0.4e-6});
  EXPECT_NEAR(q.signed_distance, 0.5e-6, 1e-18);
  EXPECT_NEAR(q.closest_point.x, rim, 1e-18);
  // The outside of the side beyond the apex's normal cone: below and beside the apex, the apex.
  q = cone.query({1e-6, 0, -2e-6});
  EXPECT_NEAR(q.signed_distance, std::hypot(1e-6, 2e-6), 1e-18);
  EXPECT_THROW(RigidSurface::cone(0.0, height), InputError);
  EXPECT_THROW(RigidSurface::cone(0.5 * std::numbers::pi, height), InputError);
  EXPECT_THROW(RigidSurface::cone(alpha, 0.0), InputError);
}

TEST(RigidSurface, ConeAgreesWithItsMeshWithinTheChordError) {
  const GrainGeometry grain = make_grain_geometry(indenter(shapes::Cone::Parameters{}));
  const RigidSurface exact = RigidSurface::from_grain(grain);
  const RigidSurface mesh = RigidSurface::from_grain(grain, false);
  ASSERT_EQ(exact.kind(), RigidSurface::Kind::cone);
  // The inscribed polygon lies inside the circle by at most R (1 - cos(pi / n)) at the rim; a point's
  // distance to the two surfaces differs by no more than that.
  const Cone& cone = std::get<Cone>(grain.analytic);
  const double rim = cone.height * std::tan(cone.half_angle);
  const double chord = rim * (1.0 - std::cos(std::numbers::pi / kConeSegments));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> xy(-30e-6, 30e-6), z(-3e-6, 11e-6);
  int inside = 0;
  for (int k = 0; k < 5000; ++k) {
    const Vec3 p{xy(rng), xy(rng), z(rng)};
    const double a = exact.query(p).signed_distance, b = mesh.query(p).signed_distance;
    ASSERT_NEAR(a, b, chord * (1 + 1e-9)) << k;
    inside += a < 0;
  }
  EXPECT_GT(inside, 100);
  EXPECT_LT(exact.bounds().min.z, 1e-30);
  EXPECT_NEAR(exact.bounds().max.x, rim, 1e-18);
}

}  // namespace
