#pragma once
// A grain shape as the rest of the program sees it. Each shape is one file in geometry/shapes/ and
// one line in geometry/grain_shape_list.hpp (docs/architecture.md, "Adding a grain shape"); this
// header holds what the shapes and their users share:
//   GrainGeometry    what a shape builds: its triangle mesh in the grain frame, the analytic solid
//                    the contact may use instead (none, a convex polyhedron = the mesh itself, a
//                    sphere, a cone: the surface kinds of contact/rigid_surface.hpp) and the
//                    reference point that tool.start places;
//   ShapePlacement   what a shape may need of the rest of [tool]: its default heights follow the
//                    depth the grain is set to;
//   ShapeKeyReader,  how a shape reads and writes its own keys of [tool] (declared as schema
//   ShapeKeyWriter   KeySpecs in its file): implemented by the case reader and the resolved-case
//                    writer (io/case_read_grain.cpp, io/case_writer.cpp), so that the conversions,
//                    range checks and messages are those of every other key.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "core/key_spec.hpp"
#include "core/vec3.hpp"
#include "geometry/stl.hpp"

namespace scribesph::geometry {

struct Sphere {
  Vec3 centre;
  double radius = 0.0;
};

// A cone, apex at the origin, axis +z, flat top at `height`.
struct Cone {
  double half_angle = 0.0;  // rad
  double height = 0.0;      // m
};

// The grain's mesh is convex: its exact signed distance is that of its face planes.
struct ConvexSolid {};

// The analytic solid of a shape; std::monostate where the mesh is the only surface (an STL grain).
using AnalyticSurface = std::variant<std::monostate, ConvexSolid, Sphere, Cone>;

// The grain of a [tool] section.
struct GrainGeometry {
  std::string_view shape;    // the shape's name in case files
  TriangleMesh mesh;         // every shape: for drawing, the mesh contact and the projected area
  AnalyticSurface analytic;  // the exact solid where the shape has one
  Vec3 reference_point;      // grain frame: the point tool.start places
};

// Where the grain is set: the shapes whose height is not given reach clear above the deepest point
// they cut (default_edge_height in geometry/grain_shapes.hpp).
struct ShapePlacement {
  double depth_of_cut = 10e-6;  // m, tool.depth_of_cut
  std::optional<Vec3> start;    // tool.start, which overrides the depth
  int sphere_subdivisions = 4;  // of an icosphere mesh (20 * 4^n faces)
};

// A shape's keys as the case file gives them. Each call converts and range-checks through the
// KeySpec, and a failure is an InputError naming the file, the key and the reason.
class ShapeKeyReader {
 public:
  virtual ~ShapeKeyReader() = default;
  virtual bool has(const schema::KeySpec& key) const = 0;
  virtual std::optional<double> quantity(const schema::KeySpec& key) const = 0;
  // The value, or `fallback` when absent; range-checked either way.
  virtual double quantity_or(const schema::KeySpec& key, double fallback) const = 0;
  virtual std::optional<Vec3> vec3(const schema::KeySpec& key) const = 0;
  virtual std::optional<std::string> text(const schema::KeySpec& key) const = 0;
  // Three angles in degrees ("90 deg" read as exactly 90; other units and plain numbers converted).
  virtual std::optional<Vec3> angles_deg(const schema::KeySpec& key) const = 0;
  // A file that must exist, a relative path taken relative to the case file's folder; absolute.
  virtual std::string existing_file(const schema::KeySpec& key, std::string_view text) const = 0;
  [[noreturn]] virtual void fail(const schema::KeySpec& key, const std::string& reason) const = 0;
  // "unknown <choice_noun> '<given>'; did you mean ...?" from key.choices.
  [[noreturn]] virtual void fail_choice(const schema::KeySpec& key, const std::string& given) const = 0;
  // A unit vector along v, kept bit for bit when it already is one (a resolved case reads back the
  // same numbers).
  virtual Vec3 unit_vector(const Vec3& v) const = 0;
  // A vector as messages write it: "[0, 0, 1]" (with the dimension's unit).
  virtual std::string vector_text(const Vec3& v, units::Dimension d) const = 0;
};

// A shape's keys into the resolved case.toml, with the units of their KeySpecs.
class ShapeKeyWriter {
 public:
  virtual ~ShapeKeyWriter() = default;
  virtual void number(const schema::KeySpec& key, double value) = 0;
  virtual void vec(const schema::KeySpec& key, const Vec3& value) = 0;
  virtual void text(const schema::KeySpec& key, std::string_view value) = 0;
  // Degrees as written ("90 deg" reads back as exactly 90).
  virtual void angles_deg(const schema::KeySpec& key, const Vec3& degrees) = 0;
};

}  // namespace scribesph::geometry
