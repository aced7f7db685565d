#pragma once
// stl: a grain from an STL file (ASCII or binary, geometry/stl.hpp), its vertices times `scale`,
// rotated about x, then y, then z (fixed axes, degrees); the reference point is its lowest vertex
// (ties: the mean of the lowest vertices). No analytic solid: the contact uses the mesh.
#include <array>
#include <string>
#include <string_view>

#include "geometry/grain_shape.hpp"

namespace scribesph::geometry::shapes {

namespace stl_keys {
using schema::Dimension;
using schema::KeySpec;
using schema::ValueKind;
inline constexpr KeySpec file{
    .name = "file",
    .kind = ValueKind::text,
    .required = true,
    .range_text = "an existing file",
    .help =
        "ASCII or binary STL; a relative path is relative to the case file's folder "
        "(the current folder for the built-in demo)"};
inline constexpr KeySpec scale{.name = "scale",
                               .dimension = Dimension::length,
                               .range = schema::positive,
                               .default_text = "1",
                               .help =
                                   "the length of one STL unit: `\"1 um\"` for a file in micrometres, `1e-3` "
                                   "for millimetres"};
inline constexpr KeySpec rotation{
    .name = "rotation",
    .kind = ValueKind::angles,
    .dimension = Dimension::angle,
    .default_text = "`[0, 0, 0]`",
    .help = "rotation about x, then y, then z; write degrees as `\"90 deg\"` (a plain number is radians)"};
inline constexpr std::array<const KeySpec*, 3> keys{&file, &scale, &rotation};
}  // namespace stl_keys

struct Stl {
  static constexpr std::string_view name = "stl";
  static constexpr bool analytic = false;
  static constexpr std::span<const schema::KeySpec* const> keys = stl_keys::keys;
  struct Parameters {
    std::string file;     // resolved absolute path
    double scale = 1.0;   // STL units -> m
    Vec3 rotation_deg{};  // about x, then y, then z, degrees
    friend bool operator==(const Parameters&, const Parameters&) = default;
  };
  static Parameters read(const ShapeKeyReader& keys);
  static void write(ShapeKeyWriter& out, const Parameters& p);
  static GrainGeometry build(const Parameters& p, const ShapePlacement& at);
};

}  // namespace scribesph::geometry::shapes
