// The diamond grain: the paper's tetra presets, heights of C and D, outward faces; the sphere mesh;
// STL scale and rotation; reference points.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "geometry/tool_shapes.hpp"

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

TEST(ToolShapes, TetraPresetsReproduceThePaper) {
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

TEST(ToolShapes, ToolGeometryFromSettings) {
  setup::ToolSettings s;
  s.preset = "paper_20ms";
  s.depth_of_cut = 10e-6;
  const ToolGeometry tool = make_tool_geometry(s);
  ASSERT_TRUE(tool.tetra);
  EXPECT_NEAR(tool.tetra->c.z, 20e-6, 1e-15);  // 1.5 * 10 um + 5 um
  EXPECT_EQ(reference_point(tool), (Vec3{0, 0, 0}));
  s.edge_height = 40e-6;
  EXPECT_NEAR(make_tool_geometry(s).tetra->d.z, 40e-6, 1e-15);

  setup::ToolSettings sphere;
  sphere.shape = setup::ToolShape::sphere;
  sphere.radius = 5e-6;
  const ToolGeometry ball = make_tool_geometry(sphere, 2);
  EXPECT_EQ(reference_point(ball), (Vec3{0, 0, -5e-6}));
  EXPECT_EQ(ball.mesh.triangles.size(), 20u * 16u);
}

TEST(ToolShapes, BadTetraInputs) {
  EXPECT_THROW(tetra_preset("paper_30ms"), InputError);
  EXPECT_THROW(make_tetra({-1e-6, {0, 1, 1}, {0, -1, 1}}, 1e-5), InputError);
  EXPECT_THROW(make_tetra({1e-6, {0, 1, -1}, {0, -1, 1}}, 1e-5), InputError);  // AC goes down
  EXPECT_THROW(make_tetra({1e-6, {0, 0, 0}, {0, -1, 1}}, 1e-5), InputError);
  EXPECT_THROW(make_tetra({1e-6, {0, 1, 1}, {0, 2, 2}}, 1e-5), InputError);  // coplanar with AB
  setup::ToolSettings s;
  s.preset.clear();
  EXPECT_THROW(make_tool_geometry(s), InputError);
}

TEST(ToolShapes, IcosphereOnTheSphere) {
  const Vec3 centre{1e-6, -2e-6, 3e-6};
  const TriangleMesh m = icosphere(10e-6, 3, centre);
  EXPECT_EQ(m.triangles.size(), 20u * 64u);
  for (const Vec3& v : m.vertices) EXPECT_NEAR(norm(v - centre), 10e-6, 1e-18);
  expect_outward(m);
  const double chord = icosphere_chord_error(m, 10e-6, centre);
  EXPECT_GT(chord, 0.0);
  EXPECT_LT(chord, 0.01 * 10e-6);
}

TEST(ToolShapes, ScaleAndRotate) {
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

TEST(ToolShapes, LowestPointOfAFlatBottom) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {2, 2, 0}, {1, 1, 3}};
  EXPECT_EQ(lowest_point(m), (Vec3{1, 1, 0}));
}

}  // namespace
