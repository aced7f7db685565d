// The diamond grain: the paper's tetra presets, heights of C and D, outward faces; the sphere mesh;
// STL scale and rotation; reference points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "geometry/grain_shapes.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::geometry;

void expect_outward(const TriangleMesh& m) {
  Vec3 centre;
  for (const Vec3& v : m.vertices) centre += v;
  centre = centre / static_cast<double>(m.vertices.size());
  for (const auto& t : m.triangles) {
    const Vec3 n = cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]);
    EXPECT_GT(dot(n, m.vertices[t[0]] - centre), 0.0);
  }
  EXPECT_GT(signed_volume(m), 0.0);
  EXPECT_NO_THROW(check_closed(m, "mesh"));
}

struct Preset {
  const char* name;
  double ab;
  Vec3 ac, ad;
};

TEST(GrainShapes, TetraPresetsReproduceThePaper) {
  for (const Preset p : {Preset{"paper_20ms", 76.4e-6, {0.318, 0.844, 0.431}, {0.505, -0.634, 0.583}},
                         Preset{"paper_40ms", 38.2e-6, {0.680, 0.642, 0.355}, {0.560, -0.606, 0.564}}}) {
    const double depth = 15e-6;
    const double height = default_edge_height(depth);
    EXPECT_DOUBLE_EQ(height, 27.5e-6);
    const TetraGrain g = make_tetra(tetra_preset(p.name), height);
    EXPECT_EQ(g.a, (Vec3{0, 0, 0}));
    EXPECT_NEAR(norm(g.a - g.b), p.ab, 1e-15) << p.name;
    EXPECT_NEAR(g.b.x, -p.ab, 1e-15);  // X runs from B to A
    const Vec3 ac = normalized(g.c - g.a), ad = normalized(g.d - g.a);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(ac[k], p.ac[k], 1e-3) << p.name;  // the table's vectors, to their 3 digits
      EXPECT_NEAR(ad[k], p.ad[k], 1e-3) << p.name;
    }
    EXPECT_NEAR(norm(cross(ac, p.ac)), 0.0, 1e-12);  // exactly their directions
    EXPECT_NEAR(norm(cross(ad, p.ad)), 0.0, 1e-12);
    EXPECT_NEAR(g.c.z, height, 1e-15);
    EXPECT_NEAR(g.d.z, height, 1e-15);
    expect_outward(tetra_mesh(g));
    EXPECT_EQ(lowest_point(tetra_mesh(g)).z, 0.0);
  }
}

TEST(GrainShapes, GrainGeometryFromSettings) {
  GrainShapeSettings s;
  shapes::Tetra::Parameters tetra = shapes::Tetra::with_preset("paper_20ms");
  s.shape = tetra;
  s.depth_of_cut = 10e-6;
  const GrainGeometry grain = make_grain_geometry(s);
  EXPECT_EQ(grain.shape, "tetra");
  EXPECT_TRUE(std::holds_alternative<ConvexSolid>(grain.analytic));
  ASSERT_EQ(grain.mesh.vertices.size(), 4u);  // A, B, C, D
  EXPECT_NEAR(grain.mesh.vertices[2].z, 20e-6, 1e-15);  // C: 1.5 * 10 um + 5 um
  EXPECT_EQ(reference_point(grain), (Vec3{0, 0, 0}));
  tetra.edge_height = 40e-6;
  s.shape = tetra;
  EXPECT_NEAR(make_grain_geometry(s).mesh.vertices[3].z, 40e-6, 1e-15);  // D

  GrainShapeSettings sphere;
  sphere.shape = shapes::Sphere::Parameters{5e-6};
  const GrainGeometry ball = make_grain_geometry(sphere, 2);
  EXPECT_EQ(reference_point(ball), (Vec3{0, 0, -5e-6}));
  EXPECT_EQ(ball.mesh.triangles.size(), 20u * 16u);
}

TEST(GrainShapes, BadTetraInputs) {
  EXPECT_THROW(tetra_preset("paper_30ms"), InputError);
  EXPECT_THROW(make_tetra({-1e-6, {0, 1, 1}, {0, -1, 1}}, 1e-5), InputError);
  EXPECT_THROW(make_tetra({1e-6, {0, 1, -1}, {0, -1, 1}}, 1e-5), InputError);  // AC goes down
  EXPECT_THROW(make_tetra({1e-6, {0, 0, 0}, {0, -1, 1}}, 1e-5), InputError);
  EXPECT_THROW(make_tetra({1e-6, {0, 1, 1}, {0, 2, 2}}, 1e-5), InputError);  // coplanar with AB
  GrainShapeSettings s;  // a tetra with neither a preset nor its edges
  EXPECT_THROW(make_grain_geometry(s), InputError);
}

TEST(GrainShapes, IcosphereOnTheSphere) {
  const Vec3 centre{1e-6, -2e-6, 3e-6};
  const TriangleMesh m = icosphere(10e-6, 3, centre);
  EXPECT_EQ(m.triangles.size(), 20u * 64u);
  for (const Vec3& v : m.vertices) EXPECT_NEAR(norm(v - centre), 10e-6, 1e-18);
  expect_outward(m);
  const double chord = icosphere_chord_error(m, 10e-6, centre);
  EXPECT_GT(chord, 0.0);
  EXPECT_LT(chord, 0.01 * 10e-6);
}

TEST(GrainShapes, ScaleAndRotate) {
  TriangleMesh m = tetra_mesh(make_tetra(tetra_preset("paper_40ms"), 20e-6));
  const TriangleMesh before = m;
  scale_and_rotate(m, 2.0, {90, 0, 0});  // about x: y -> z
  for (std::size_t k = 0; k < m.vertices.size(); ++k) {
    EXPECT_NEAR(m.vertices[k].x, 2 * before.vertices[k].x, 1e-18);
    EXPECT_NEAR(m.vertices[k].y, -2 * before.vertices[k].z, 1e-18);
    EXPECT_NEAR(m.vertices[k].z, 2 * before.vertices[k].y, 1e-18);
  }
  TriangleMesh order = before;
  scale_and_rotate(order, 1.0, {90, 90, 0});  // x first, then y: (x, y, z) -> (x, -z, y) -> (y, -z, -x)
  for (std::size_t k = 0; k < m.vertices.size(); ++k) {
    EXPECT_NEAR(order.vertices[k].x, before.vertices[k].y, 1e-18);
    EXPECT_NEAR(order.vertices[k].y, -before.vertices[k].z, 1e-18);
    EXPECT_NEAR(order.vertices[k].z, -before.vertices[k].x, 1e-18);
  }
  EXPECT_GT(signed_volume(order), 0.0);
}

TEST(GrainShapes, LowestPointOfAFlatBottom) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {2, 2, 0}, {1, 1, 3}};
  EXPECT_EQ(lowest_point(m), (Vec3{1, 1, 0}));
}

// ---- Indenters -------------------------------------------------------------------------------

GrainShapeSettings indenter(GrainShapeParameters shape, double depth = 2e-6) {
  GrainShapeSettings s;
  s.shape = shape;
  s.depth_of_cut = depth;
  return s;
}

// The highest vertex: an indenter's flat top.
double top_of(const TriangleMesh& mesh) {
  double top = mesh.vertices.front().z;
  for (const Vec3& p : mesh.vertices) top = std::max(top, p.z);
  return top;
}

// The outward normals of the side faces (those not facing +z), one per distinct plane.
std::vector<Vec3> side_normals(const TriangleMesh& m) {
  std::vector<Vec3> normals;
  for (const auto& t : m.triangles) {
    const Vec3 n = normalized(cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
    if (n.z > 0.5) continue;
    if (std::none_of(normals.begin(), normals.end(), [&](const Vec3& o) { return norm(o - n) < 1e-12; }))
      normals.push_back(n);
  }
  return normals;
}

TEST(GrainShapes, BerkovichAndVickersAngles) {
  const double deg = std::numbers::pi / 180.0;
  struct Expected {
    GrainShapeParameters shape;
    std::size_t faces;
    double face_axis_deg;
  };
  for (const Expected& e : {Expected{shapes::Berkovich::Parameters{}, 3, 65.27},
                           Expected{shapes::Vickers::Parameters{}, 4, 68.0}}) {
    const GrainGeometry grain = make_grain_geometry(indenter(e.shape));
    EXPECT_TRUE(std::holds_alternative<ConvexSolid>(grain.analytic));
    EXPECT_EQ(grain.reference_point, (Vec3{0, 0, 0}));
    EXPECT_EQ(lowest_point(grain.mesh), (Vec3{0, 0, 0}));  // the apex, alone at the bottom
    expect_outward(grain.mesh);
    const std::vector<Vec3> normals = side_normals(grain.mesh);
    ASSERT_EQ(normals.size(), e.faces);
    for (const Vec3& n : normals) {
      // The face makes psi with the axis: its normal makes 90 deg - psi with the horizontal plane,
      // pointing down, i.e. n.z = -sin(psi).
      EXPECT_NEAR(std::asin(-n.z) / deg, e.face_axis_deg, 1e-10);
    }
    // One face faces +x.
    EXPECT_TRUE(std::any_of(normals.begin(), normals.end(), [](const Vec3& n) {
      return std::abs(n.y) < 1e-12 && n.x > 0.0;
    }));
  }
  // Vickers: 136 deg between opposite faces (the interior dihedral angle, pi minus the angle between
  // the outward normals).
  const std::vector<Vec3> v = side_normals(make_grain_geometry(indenter(shapes::Vickers::Parameters{})).mesh);
  int opposite_pairs = 0;
  for (const Vec3& a : v) {
    for (const Vec3& b : v) {
      if (std::abs(a.x + b.x) > 1e-12 || std::abs(a.y + b.y) > 1e-12) continue;  // not opposite
      EXPECT_NEAR(180.0 - std::acos(dot(a, b)) / deg, 136.0, 1e-10);
      ++opposite_pairs;
    }
  }
  EXPECT_EQ(opposite_pairs, 4);  // (+x, -x), (+y, -y), each counted both ways
}

TEST(GrainShapes, ProjectedAreasOfTheIndenters) {
  // Closed forms: Berkovich 3 sqrt(3) tan^2(65.27 deg) h^2 = 24.494 h^2, Vickers 4 tan^2(68 deg) h^2 =
  // 24.504 h^2, cone pi tan^2(alpha) h^2; the published 24.5 (Oliver & Pharr 1992) and 24.56 (the
  // value often quoted for Berkovich, which is 3 sqrt(3) tan^2(65.3 deg)) to their digits.
  const double deg = std::numbers::pi / 180.0;
  const double t_b = std::tan(65.27 * deg), t_v = std::tan(68.0 * deg);
  const double berkovich = 3.0 * std::sqrt(3.0) * t_b * t_b, vickers = 4.0 * t_v * t_v;
  EXPECT_NEAR(berkovich, 24.5, 0.01);
  EXPECT_NEAR(berkovich / 24.56, 1.0, 0.003);
  EXPECT_NEAR(vickers, 24.504, 0.0005);
  const GrainGeometry b = make_grain_geometry(indenter(shapes::Berkovich::Parameters{}));
  const GrainGeometry v = make_grain_geometry(indenter(shapes::Vickers::Parameters{}));
  GrainShapeSettings cs = indenter(shapes::Cone::Parameters{});
  const GrainGeometry c = make_grain_geometry(cs);
  ASSERT_TRUE(std::holds_alternative<Cone>(c.analytic));
  EXPECT_DOUBLE_EQ(std::get<Cone>(c.analytic).half_angle, 70.3 * deg);
  for (const double h : {0.1e-6, 1e-6, 2e-6}) {
    EXPECT_NEAR(projected_area(b, h) / (h * h), berkovich, 1e-9);
    EXPECT_NEAR(projected_area(v, h) / (h * h), vickers, 1e-9);
    EXPECT_NEAR(projected_area(c, h) / (h * h), std::numbers::pi * std::pow(std::tan(70.3 * deg), 2), 1e-9);
    EXPECT_NEAR(projected_area(c, h) / (h * h), 24.5, 0.01);  // the cone equivalent to both pyramids
    // The cone's mesh, a polygon of kConeSegments sides inscribed in the circle: its area is
    // n/(2 pi) sin(2 pi / n) of the circle's.
    const double n = kConeSegments;
    EXPECT_NEAR(section_area(c.mesh, h) / projected_area(c, h), n / (2 * std::numbers::pi) * std::sin(2 * std::numbers::pi / n),
                1e-12);
  }
  EXPECT_EQ(projected_area(b, 0.0), 0.0);
  EXPECT_EQ(projected_area(b, -1e-6), 0.0);
  // The height clears the cut: default_edge_height of the depth (1.5 d + 5 um), or of -start.z.
  EXPECT_NEAR(top_of(b.mesh), default_edge_height(2e-6), 1e-18);
  GrainShapeSettings deep = indenter(shapes::Vickers::Parameters{}, 1e-6);
  deep.start = Vec3{0, 0, -8e-6};
  EXPECT_NEAR(top_of(make_grain_geometry(deep).mesh), default_edge_height(8e-6), 1e-18);
  // Above the top the section is empty; the sphere's is pi (2 R h - h^2).
  EXPECT_EQ(section_area(v.mesh, top_of(v.mesh) + 1e-9), 0.0);
  GrainShapeSettings ball;
  ball.shape = shapes::Sphere::Parameters{5e-6};
  EXPECT_NEAR(projected_area(make_grain_geometry(ball, 2), 1e-6), std::numbers::pi * (2 * 5e-12 - 1e-12), 1e-24);
}

TEST(GrainShapes, ConeMeshAndBadAngles) {
  const double alpha = 45.0 * std::numbers::pi / 180.0;
  GrainShapeSettings s = indenter(shapes::Cone::Parameters{alpha});
  const GrainGeometry c = make_grain_geometry(s);
  const double height = std::get<Cone>(c.analytic).height;
  expect_outward(c.mesh);
  EXPECT_EQ(c.mesh.triangles.size(), 2u * kConeSegments);
  EXPECT_EQ(lowest_point(c.mesh), (Vec3{0, 0, 0}));
  // Every rim vertex on the circle of radius H tan(alpha) at z = H, one on +x (the front of the cone
  // is a vertex, so the front of the mesh is the cone's).
  const double rim = height * std::tan(alpha);
  bool on_x = false;
  for (const Vec3& p : c.mesh.vertices) {
    if (p.z == 0.0) continue;
    EXPECT_NEAR(p.z, height, 1e-18);
    if (std::hypot(p.x, p.y) > 0.0) {
      EXPECT_NEAR(std::hypot(p.x, p.y), rim, 1e-18);
    }
    on_x = on_x || (p.y == 0.0 && p.x > 0.0);
  }
  EXPECT_TRUE(on_x);
  for (const double bad : {0.0, -0.1, 0.5 * std::numbers::pi, 2.0}) {
    s.shape = shapes::Cone::Parameters{bad};
    EXPECT_THROW(make_grain_geometry(s), InputError) << bad;
  }
}

}  // namespace
