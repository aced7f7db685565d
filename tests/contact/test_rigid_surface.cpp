// Signed distance to the grain: mesh pseudo-normal distance against the analytic box and sphere,
// the exact convex distance of the tetra, and the cheap rejection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "contact/rigid_surface.hpp"
#include "core/error.hpp"
#include "geometry/tool_shapes.hpp"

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

  setup::ToolSettings tetra;
  tetra.preset = "paper_40ms";
  EXPECT_EQ(RigidSurface::from_tool(make_tool_geometry(tetra)).kind(), RigidSurface::Kind::convex);
  EXPECT_EQ(RigidSurface::from_tool(make_tool_geometry(tetra), false).kind(), RigidSurface::Kind::mesh);
}

}  // namespace
