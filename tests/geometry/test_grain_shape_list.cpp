// The recipe of docs/architecture.md, "Adding a grain shape": a shape that exists only in this test
// (a cube standing on one face, one key of its own) appended to the list of shapes, then found by
// name, read and written through the key interfaces, built, and given to the contact, whose signed
// distance and projected area it must have in closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "contact/rigid_surface.hpp"
#include "core/error.hpp"
#include "geometry/grain_shape_list.hpp"
#include "geometry/grain_shapes.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::geometry;

// ---- The test-only shape: what a new shape's file holds -----------------------------------------
namespace cube_keys {
inline constexpr schema::KeySpec side{.name = "side",
                                      .dimension = schema::Dimension::length,
                                      .range = schema::positive,
                                      .default_text = "`\"4 um\"`",
                                      .help = "edge length of the cube"};
inline constexpr std::array<const schema::KeySpec*, 1> keys{&side};
}  // namespace cube_keys

struct Cube {
  static constexpr std::string_view name = "cube";
  static constexpr bool analytic = true;
  static constexpr std::span<const schema::KeySpec* const> keys = cube_keys::keys;
  struct Parameters {
    double side = 4e-6;
    friend bool operator==(const Parameters&, const Parameters&) = default;
  };
  static Parameters read(const ShapeKeyReader& t) {
    Parameters p{t.quantity_or(cube_keys::side, Parameters{}.side)};
    if (p.side > 1e-3) t.fail(cube_keys::side, "a grain is smaller than a millimetre");
    return p;
  }
  static void write(ShapeKeyWriter& out, const Parameters& p) { out.number(cube_keys::side, p.side); }
  // Centred on the z axis, its bottom face at z = 0 (the reference point, the bottom's centre).
  static GrainGeometry build(const Parameters& p, const ShapePlacement& /*at*/) {
    const double h = 0.5 * p.side;
    TriangleMesh m;
    for (int k = 0; k < 8; ++k)
      m.vertices.push_back({(k & 1) ? h : -h, (k & 2) ? h : -h, (k & 4) ? p.side : 0.0});
    m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return {name, m, ConvexSolid{}, {0, 0, 0}};
  }
};

// The one line: the list with the new shape.
using Shapes = GrainShapes::append<Cube>;

// ---- The two sides of the key interfaces, as a case file and a resolved case would be -----------
class MapKeys final : public ShapeKeyReader {
 public:
  explicit MapKeys(std::map<std::string, double> values) : values_(std::move(values)) {}
  bool has(const schema::KeySpec& k) const override { return values_.contains(std::string(k.name)); }
  std::optional<double> quantity(const schema::KeySpec& k) const override {
    if (!has(k)) return std::nullopt;
    return values_.at(std::string(k.name));
  }
  double quantity_or(const schema::KeySpec& k, double fallback) const override {
    const double v = quantity(k).value_or(fallback);
    if (k.range.bound == schema::Bound::positive && !(v > 0.0)) fail(k, "must be positive");
    return v;
  }
  std::optional<Vec3> vec3(const schema::KeySpec&) const override { return std::nullopt; }
  std::optional<std::string> text(const schema::KeySpec&) const override { return std::nullopt; }
  std::optional<Vec3> angles_deg(const schema::KeySpec&) const override { return std::nullopt; }
  std::string existing_file(const schema::KeySpec& k, std::string_view) const override {
    fail(k, "no files here");
  }
  [[noreturn]] void fail(const schema::KeySpec& k, const std::string& reason) const override {
    throw InputError("tool." + std::string(k.name) + ": " + reason);
  }
  [[noreturn]] void fail_choice(const schema::KeySpec& k, const std::string& given) const override {
    fail(k, "unknown '" + given + "'");
  }
  Vec3 unit_vector(const Vec3& v) const override { return normalized(v); }
  std::string vector_text(const Vec3&, units::Dimension) const override { return "[...]"; }

 private:
  std::map<std::string, double> values_;
};

class RecordedKeys final : public ShapeKeyWriter {
 public:
  void number(const schema::KeySpec& k, double v) override { written.emplace_back(std::string(k.name), v); }
  void vec(const schema::KeySpec& k, const Vec3&) override { written.emplace_back(std::string(k.name), 0.0); }
  void text(const schema::KeySpec& k, std::string_view) override {
    written.emplace_back(std::string(k.name), 0.0);
  }
  void angles_deg(const schema::KeySpec& k, const Vec3&) override {
    written.emplace_back(std::string(k.name), 0.0);
  }
  std::vector<std::pair<std::string, double>> written;
};

TEST(GrainShapeList, TheShippedShapesInTheSchemasOrder) {
  EXPECT_EQ(GrainShapes::size, 6u);
  EXPECT_EQ(GrainShapes::names[0], "tetra");  // the default shape: a default GrainShapeSettings is a tetra
  EXPECT_EQ(GrainShapes::name(GrainShapeSettings{}.shape), "tetra");
  EXPECT_EQ(GrainShapes::find("cone"), std::optional<std::size_t>{5});
  EXPECT_EQ(GrainShapes::find("cube"), std::nullopt);
  EXPECT_FALSE(GrainShapes::analytic(shapes::Stl::Parameters{}));
  EXPECT_TRUE(GrainShapes::analytic(shapes::Vickers::Parameters{}));
  EXPECT_EQ(GrainShapes::with_keys, 4u);  // tetra, stl, sphere, cone; the pyramids have none
  EXPECT_EQ(GrainShapes::key_count, 10u);
}

TEST(GrainShapeList, AShapeAppendedToTheListIsFoundReadWrittenAndBuilt) {
  ASSERT_EQ(Shapes::size, GrainShapes::size + 1);
  const std::optional<std::size_t> index = Shapes::find("cube");
  ASSERT_EQ(index, std::optional<std::size_t>{6});
  ASSERT_EQ(Shapes::keys(*index).size(), 1u);
  EXPECT_EQ(Shapes::keys(*index)[0]->name, "side");
  const auto all = Shapes::all_keys();
  EXPECT_TRUE(
      std::any_of(all.begin(), all.end(), [](const schema::KeySpec* k) { return k->name == "side"; }));
  EXPECT_EQ(Shapes::with_keys, GrainShapes::with_keys + 1);

  // Read from the keys given, or the default.
  const Shapes::Parameters given = Shapes::read(*index, MapKeys({{"side", 6e-6}}));
  ASSERT_EQ(given.index(), *index);
  EXPECT_EQ(std::get<Cube::Parameters>(given).side, 6e-6);
  EXPECT_EQ(std::get<Cube::Parameters>(Shapes::read(*index, MapKeys({}))).side, 4e-6);
  EXPECT_EQ(Shapes::name(given), "cube");
  // Its own checks and the schema's range, through the reader: InputErrors naming the key.
  EXPECT_THROW(Shapes::read(*index, MapKeys({{"side", 2e-3}})), InputError);
  EXPECT_THROW(Shapes::read(*index, MapKeys({{"side", -1e-6}})), InputError);

  // Written back as read.
  RecordedKeys out;
  Shapes::write(given, out);
  ASSERT_EQ(out.written.size(), 1u);
  EXPECT_EQ(out.written[0], (std::pair<std::string, double>{"side", 6e-6}));

  // Built, and a convex solid in the contact: inside, the signed distance is minus the distance to
  // the nearest face; its section is side^2 at every height below its top.
  const GrainGeometry grain = Shapes::build(given, ShapePlacement{});
  EXPECT_EQ(grain.shape, "cube");
  const double a = 6e-6;
  EXPECT_NO_THROW(check_closed(grain.mesh, "cube"));
  EXPECT_NEAR(signed_volume(grain.mesh), a * a * a, 1e-30);
  const contact::RigidSurface surface = contact::RigidSurface::from_grain(grain);
  ASSERT_EQ(surface.kind(), contact::RigidSurface::Kind::convex);
  EXPECT_NEAR(surface.query({0, 0, 0.5 * a}).signed_distance, -0.5 * a, 1e-18);
  EXPECT_NEAR(surface.query({0.4 * a, 0, 0.5 * a}).signed_distance, -0.1 * a, 1e-18);
  EXPECT_NEAR(surface.query({0, 0, -1e-6}).signed_distance, 1e-6, 1e-18);
  EXPECT_NEAR(projected_area(grain, 0.25 * a), a * a, 1e-22);
  EXPECT_EQ(contact::RigidSurface::from_grain(grain, false).kind(), contact::RigidSurface::Kind::mesh);

  // The shipped shapes are where they were in the longer list.
  EXPECT_EQ(Shapes::find("tetra"), GrainShapes::find("tetra"));
  ShapePlacement coarse;
  coarse.sphere_subdivisions = 1;
  const GrainGeometry ball =
      Shapes::build(Shapes::Parameters(std::in_place_index<2>, shapes::Sphere::Parameters{3e-6}), coarse);
  EXPECT_EQ(ball.reference_point, (Vec3{0, 0, -3e-6}));
}

}  // namespace
