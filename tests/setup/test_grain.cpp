// The grain's set-up (setup/grain): placement against the block for the tetra presets and a sphere
// (lowest point at -depth_of_cut, the cutting part start_gap in front of x = 0), motion with
// inclination, the penalty stiffness from the softest material, the travel figures, and a clear
// InputError naming the case file and the key for every bad grain.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "geometry/stl.hpp"
#include "geometry/grain_shapes.hpp"
#include "io/case_reader.hpp"
#include "setup/build.hpp"
#include "setup/grain.hpp"
#include "setup/grain_case.hpp"

namespace {
using namespace scribesph;
namespace t = scribesph::testing;
namespace fs = std::filesystem;

constexpr double um = 1e-6;
constexpr double pi = 3.14159265358979323846;

// The block of tests/setup/grain_case.hpp; `grain_keys` is the body of [tool].
std::string case_text(const std::string& grain_keys) { return t::grain_block_case(grain_keys); }

setup::Case read(const std::string& text) { return t::read_test_case(text); }

using Built = t::BuiltGrain;

Built build(const std::string& grain_keys) { return t::build_grain_case(case_text(grain_keys)); }

// x of the cutting edge AC (or AD) where it crosses z = 0 for A at depth d: d * e.x / e.z.
double edge_front(const Vec3& e, double depth) { return depth * e.x / e.z; }

// The most forward point of the grain's surface below z = 0 at t = 0, by sampling (independent of
// the exact clipping in setup/grain): the tetra's faces on a barycentric grid, the sphere on an
// angular grid. Sampling finds points at most one grid cell behind the true front.
double sampled_front_below_surface(const setup::Grain& grain) {
  const Vec3 shift = grain.contact->translation(0.0);
  double front = -1e30;
  const int n = 600;
  if (const auto* sphere = std::get_if<geometry::Sphere>(&grain.geometry.analytic)) {
    const double r = sphere->radius;
    const Vec3 centre = sphere->centre + shift;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const double polar = pi * i / n, azimuth = 2 * pi * j / n;
        const Vec3 p = centre + r * Vec3{std::sin(polar) * std::cos(azimuth),
                                         std::sin(polar) * std::sin(azimuth), std::cos(polar)};
        if (p.z <= 0.0) front = std::max(front, p.x);
      }
    return front;
  }
  const auto& m = grain.geometry.mesh;
  for (const auto& tri : m.triangles)
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double u = double(i) / n, v = double(j) / n;
        const Vec3 p = m.vertices[tri[0]] + u * (m.vertices[tri[1]] - m.vertices[tri[0]]) +
                       v * (m.vertices[tri[2]] - m.vertices[tri[0]]) + shift;
        if (p.z <= 0.0) front = std::max(front, p.x);
      }
  return front;
}

TEST(GrainPlacement, TetraPresetsSitAtDepthWithTheirCuttingEdgesStartGapInFront) {
  for (const char* preset : {"paper_20ms", "paper_40ms"}) {
    const Built b =
        build(fmt::format("shape = \"tetra\"\npreset = \"{}\"\ndepth_of_cut = \"6 um\"\n"
                          "start_gap = \"3 um\"\nspeed = \"20 m/s\"\n",
                          preset));
    const geometry::TetraEdges e = geometry::tetra_preset(preset);
    const double front = std::max(edge_front(e.ac, 6 * um), edge_front(e.ad, 6 * um));
    const Vec3 a = b.grain.contact->position(0.0);  // A, the reference point
    EXPECT_NEAR(a.z, -6 * um, 1e-18) << preset;
    EXPECT_NEAR(a.y, 0.0, 1e-18) << preset;
    EXPECT_NEAR(a.x, -3 * um - front, 1e-15) << preset;
    // The lowest point of the placed mesh is A.
    double lowest = 1e30;
    for (const Vec3& v : b.grain.geometry.mesh.vertices)
      lowest = std::min(lowest, v.z + b.grain.contact->translation(0).z);
    EXPECT_NEAR(lowest, -6 * um, 1e-18);
    // Independently: the cutting part's front is start_gap before x = 0 (sampled to within 1 %).
    const double sampled = sampled_front_below_surface(b.grain);
    EXPECT_LT(sampled, -3 * um + 1e-12 * um) << preset;
    EXPECT_GT(sampled, -3 * um - 0.03 * um) << preset;
    // First contact after start_gap of travel; through the block until A leaves x = Lx = 40 um.
    EXPECT_NEAR(b.grain.travel_to_block, 3 * um, 1e-12 * um) << preset;
    EXPECT_NEAR(b.grain.travel_through_block, 40 * um - a.x - 3 * um, 1e-12 * um) << preset;
    EXPECT_EQ(b.grain.contact->velocity(0.0), (Vec3{20.0, 0, 0}));
  }
}

TEST(GrainPlacement, SphereLowestPointAtDepthAndCapStartGapInFront) {
  // R = 10 um cut 4 um deep: the cap meets z = 0 on a circle of radius sqrt(2 R d - d^2) = 8 um.
  Built b = build("shape = \"sphere\"\nradius = \"10 um\"\ndepth_of_cut = \"4 um\"\nstart_gap = \"1 um\"\n");
  Vec3 r = b.grain.contact->position(0.0);
  EXPECT_NEAR(r.z, -4 * um, 1e-18);
  EXPECT_NEAR(r.x, -1 * um - 8 * um, 1e-15);
  EXPECT_LT(sampled_front_below_surface(b.grain), -1 * um + 1e-12 * um);
  EXPECT_GT(sampled_front_below_surface(b.grain), -1 * um - 0.02 * um);
  EXPECT_NEAR(b.grain.travel_to_block, 1 * um, 1e-12 * um);
  // Deeper than the radius: the equator leads.
  b = build("shape = \"sphere\"\nradius = \"5 um\"\ndepth_of_cut = \"8 um\"\nstart_gap = \"2 um\"\n");
  r = b.grain.contact->position(0.0);
  EXPECT_NEAR(r.x, -2 * um - 5 * um, 1e-15);
  EXPECT_LT(sampled_front_below_surface(b.grain), -2 * um + 1e-12 * um);
  EXPECT_GT(sampled_front_below_surface(b.grain), -2 * um - 0.02 * um);
}

TEST(GrainPlacement, GivenStartIsTheReferencePoint) {
  const Built b = build("shape = \"sphere\"\nradius = \"5 um\"\nstart = [\"-7 um\", \"2 um\", \"-3 um\"]\n");
  const Vec3 r = b.grain.contact->position(0.0);
  EXPECT_NEAR(norm(r - Vec3{-7 * um, 2 * um, -3 * um}), 0.0, 1e-18);
  // Its cap below z = 0 is d = 3 um deep, of radius sqrt(2 R d - d^2) = sqrt(21) um about x = -7 um.
  EXPECT_NEAR(b.grain.travel_to_block, (7 - std::sqrt(21.0)) * um, 1e-12 * um);
}

TEST(GrainMotion, InclinationTiltsThePathDownAtTheGrainSpeed) {
  const Built b = build(
      "shape = \"sphere\"\nradius = \"5 um\"\ndepth_of_cut = \"2 um\"\nspeed = \"30 m/s\"\n"
      "direction = [2, 0, 0]\ninclination = \"3 deg\"\n");
  const Vec3 v = b.grain.contact->velocity(0.0);
  EXPECT_NEAR(norm(v), 30.0, 1e-12);
  // Depth grows by tan(3 deg) per unit of horizontal travel.
  const Vec3 p0 = b.grain.contact->position(0.0), p1 = b.grain.contact->position(1e-6);
  EXPECT_NEAR((p0.z - p1.z) / (p1.x - p0.x), std::tan(3.0 * pi / 180.0), 1e-12);
  EXPECT_NEAR(v.y, 0.0, 1e-15);
  // The first contact comes a little sooner than start_gap of travel along the path, as the cap grows
  // on the way down: exactly where the cap's front reaches x = 0.
  const double t_contact = b.grain.travel_to_block / 30.0;
  const Vec3 c = b.grain.contact->position(t_contact) + Vec3{0, 0, 5 * um};  // sphere centre
  const double cap = std::sqrt(25 * um * um - c.z * c.z);
  EXPECT_NEAR(c.x + cap, 0.0, 1e-9 * um);
}

TEST(GrainPenalty, PenaltyStiffnessFromTheSoftestMaterial) {
  // The demo's SiC: fibre M = K1 + 4G/3 = 220 + 4/3 56.67 GPa is softer than the matrix.
  setup::Case c = read(std::string(io::builtin_demo_case_text()));
  c.source = "demo.toml";
  setup::Workpiece w = setup::build_workpiece(c);
  setup::Grain grain = setup::build_grain(c, w);
  const double m_fiber = 220e9 + 4.0 / 3.0 * 56.67e9;
  EXPECT_NEAR(grain.p_wave_modulus, m_fiber, 1e-6 * m_fiber);
  EXPECT_NEAR(grain.contact->penalty().normal_stiffness, m_fiber * 2e-6, 1e-6 * m_fiber * 2e-6);
  EXPECT_DOUBLE_EQ(grain.contact->penalty().friction, 0.35);
  // The same after the materials moved into a solver.
  auto moved = std::move(w.materials);
  setup::Grain again = setup::build_grain(c, w);
  EXPECT_EQ(again.contact->penalty().normal_stiffness, grain.contact->penalty().normal_stiffness);
  // stiffness_scale multiplies it.
  c.grains.front().stiffness_scale = 3.0;
  EXPECT_DOUBLE_EQ(setup::build_grain(c, w).contact->penalty().normal_stiffness,
                   3.0 * grain.contact->penalty().normal_stiffness);
}

// --- bad input: an InputError whose message names the file and the key ---

void expect_error(const std::function<void()>& f, const std::string& key, const std::string& what = "") {
  try {
    f();
    ADD_FAILURE() << "no InputError for " << key;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("test.toml"), std::string::npos) << m;
    EXPECT_NE(m.find(key), std::string::npos) << m;
    if (!what.empty()) {
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
  }
}

// Through the whole path (case text -> reader -> workpiece -> build_grain): whichever layer refuses.
void expect_case_error(const std::string& grain_keys, const std::string& key, const std::string& what = "") {
  expect_error([&] { build(grain_keys); }, key, what);
}

// A valid case changed in code afterwards: build_grain alone must refuse it.
void expect_grain_error(const std::function<void(setup::GrainSettings&)>& change, const std::string& key,
                        const std::string& what = "") {
  setup::Case c = read(case_text("shape = \"sphere\"\nradius = \"5 um\"\ndepth_of_cut = \"2 um\"\n"));
  const setup::Workpiece w = setup::build_workpiece(c);
  change(c.grains.front());
  expect_error([&] { setup::build_grain(c, w); }, key, what);
}

TEST(GrainBadInput, GrainThatNeverReachesTheBlock) {
  // Direction without a +x component.
  expect_case_error("shape = \"sphere\"\ndirection = [0, 1, 0]\n", "tool.direction");
  expect_grain_error([](auto& t) { t.direction = {0, 1, 0}; }, "tool.direction", "+x");
  expect_grain_error([](auto& t) { t.direction = {-1, 0, 0.2}; }, "tool.direction", "+x");
  // Beside the block (|y| > 15 um) or above it.
  expect_case_error("shape = \"sphere\"\nradius = \"5 um\"\nstart = [\"-8 um\", \"40 um\", \"-2 um\"]\n",
                    "tool.start");
  expect_grain_error([](auto& t) { t.start = Vec3{-8 * um, 40 * um, -2 * um}; }, "tool.start", "beside");
  expect_grain_error([](auto& t) { t.start = Vec3{-8 * um, 0.0, 1 * um}; }, "tool.start", "above");
  // Drifting sideways out of the block before reaching it.
  expect_grain_error([](auto& t) { t.direction = normalized(Vec3{1, 30, 0}); }, "tool.direction", "beside");
  // Rising away from the surface before it reaches the block.
  expect_grain_error(
      [](auto& t) {
        t.inclination = -60.0 * pi / 180.0;
        t.start_gap = 5 * um;
      },
      "tool.inclination");
  // Past the block's back face.
  expect_grain_error([](auto& t) { t.start = Vec3{60 * um, 0.0, 5 * um}; }, "tool.start", "past");
  // Skimming the surface without cutting.
  expect_grain_error([](auto& t) { t.depth_of_cut = 0.0; }, "tool.depth_of_cut", "above");
}

TEST(GrainBadInput, DepthOfCutAtOrBeyondTheBlock) {
  expect_case_error("shape = \"sphere\"\ndepth_of_cut = \"20 um\"\n", "tool.depth_of_cut");
  expect_grain_error([](auto& t) { t.depth_of_cut = 20 * um; }, "tool.depth_of_cut", "bottom");
  expect_grain_error([](auto& t) { t.depth_of_cut = 25 * um; }, "tool.depth_of_cut");
  expect_grain_error([](auto& t) { t.start = Vec3{-8 * um, 0.0, -21 * um}; }, "tool.start");
  // An inclined path that would cut through the bottom before the grain leaves the block.
  expect_case_error(
      "shape = \"sphere\"\nradius = \"5 um\"\ndepth_of_cut = \"4 um\"\ninclination = \"30 deg\"\n",
      "tool.inclination", "bottom");
}

TEST(GrainBadInput, UnreadableOpenOrEmptyStl) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("scribesph_grain_{}", getpid());
  fs::create_directories(dir);
  // A cube without its top face: open.
  geometry::TriangleMesh cube;
  cube.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  cube.triangles = {{0, 2, 1}, {0, 3, 2}, {0, 1, 5}, {0, 5, 4}, {1, 2, 6},
                    {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  geometry::write_stl_ascii((dir / "open.stl").string(), cube);
  std::ofstream(dir / "empty.stl").close();
  std::ofstream(dir / "garbage.stl") << "this is not an STL file at all\n";
  const std::string shape = "shape = \"stl\"\nscale = \"5 um\"\ndepth_of_cut = \"2 um\"\nfile = ";
  expect_case_error(shape + "\"" + (dir / "open.stl").string() + "\"\n", "tool.file", "open.stl");
  expect_case_error(shape + "\"" + (dir / "empty.stl").string() + "\"\n", "tool.file", "empty");
  expect_case_error(shape + "\"" + (dir / "garbage.stl").string() + "\"\n", "tool.file", "garbage.stl");
  expect_case_error(shape + "\"" + (dir / "missing.stl").string() + "\"\n", "tool.file", "missing.stl");
  // And a closed one is fine: the same cube with its top.
  cube.triangles.push_back({4, 5, 6});
  cube.triangles.push_back({4, 6, 7});
  geometry::write_stl_binary((dir / "cube.stl").string(), cube);
  const Built b = build(shape + "\"" + (dir / "cube.stl").string() + "\"\n");
  EXPECT_NEAR(b.grain.contact->position(0.0).z, -2 * um, 1e-18);
  fs::remove_all(dir);
}

TEST(GrainBadInput, SpeedFrictionAndStiffnessOutOfRange) {
  expect_case_error("shape = \"sphere\"\nspeed = \"0 m/s\"\n", "tool.speed");
  expect_case_error("shape = \"sphere\"\nfriction = -0.1\n", "tool.friction");
  expect_case_error("shape = \"sphere\"\nstiffness_scale = 0\n", "tool.stiffness_scale");
  expect_grain_error([](auto& t) { t.speed = 0.0; }, "tool.speed");
  expect_grain_error([](auto& t) { t.speed = -20.0; }, "tool.speed");
  expect_grain_error([](auto& t) { t.friction = -0.1; }, "tool.friction");
  expect_grain_error([](auto& t) { t.stiffness_scale = 0.0; }, "tool.stiffness_scale");
  expect_grain_error([](auto& t) { t.stiffness_scale = -1.0; }, "tool.stiffness_scale");
}

}  // namespace

namespace scribesph::setup {
namespace {

// tool.surface = "mesh" contacts the sphere's icosphere: the signed distance of a point 1 um below the
// lowest point differs from the analytic one by at most the chord error, and an stl grain refuses
// "analytic".
TEST(GrainSurface, MeshSurfaceOfASphereAgreesWithTheAnalyticOneToTheChordError) {
  const std::string text = R"(
[run]
travel = "10 um"
[workpiece]
size = ["20 um", "20 um", "10 um"]
spacing = "1 um"
material = "m"
[materials.m]
model = "elastic"
density = 3000
youngs_modulus = "300 GPa"
poisson_ratio = 0.2
[tool]
shape = "sphere"
radius = "10 um"
depth_of_cut = "2 um"
)";
  const Case analytic_case = io::read_case(io::parse_case_text(text, "sphere.toml"), "sphere.toml");
  const Case mesh_case =
      io::read_case(io::parse_case_text(text + "surface = \"mesh\"\n", "sphere.toml"), "sphere.toml");
  EXPECT_EQ(analytic_case.grains.front().surface, GrainSurface::analytic);
  EXPECT_EQ(mesh_case.grains.front().surface, GrainSurface::mesh);
  const Workpiece w = build_workpiece(analytic_case);
  const Grain a = build_grain(analytic_case, w);
  const Grain m = build_grain(mesh_case, w);
  EXPECT_EQ(a.contact->surface().kind(), contact::RigidSurface::Kind::sphere);
  EXPECT_EQ(m.contact->surface().kind(), contact::RigidSurface::Kind::mesh);
  const double chord = geometry::icosphere_chord_error(m.geometry.mesh, 10e-6);
  for (const Vec3 probe : {Vec3{0, 0, -1e-6}, Vec3{3e-6, 1e-6, 2e-6}, Vec3{0, 0, 12e-6}}) {
    const Vec3 q = probe + a.contact->reference_point();  // grain frame, about the lowest point
    const double da = a.contact->surface().query(q).signed_distance;
    const double dm = m.contact->surface().query(q).signed_distance;
    EXPECT_NEAR(dm, da, chord + 1e-15) << probe.x << " " << probe.y << " " << probe.z;
  }
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / fmt::format("scribesph-surface-{}", getpid());
  std::filesystem::create_directories(dir);
  geometry::write_stl_binary((dir / "g.stl").string(), geometry::icosphere(5e-6, 1));
  try {
    const std::string source = (dir / "stl.toml").string();
    const std::string stl_text =
        text.substr(0, text.find("[tool]")) + "[tool]\nshape = \"stl\"\nfile = \"g.stl\"\ndepth_of_cut = \"2 um\"\nsurface = \"analytic\"\n";
    io::read_case(io::parse_case_text(stl_text, source), source);
    ADD_FAILURE() << "an stl grain with surface = \"analytic\" was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tool.surface"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace scribesph::setup
