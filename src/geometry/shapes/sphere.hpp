#pragma once
// sphere: centre at the origin, radius R; reference point (0, 0, -R), the lowest point. Analytic in
// the contact (|p| - R); meshed as an icosphere for drawing and `surface = "mesh"`.
#include <array>
#include <string_view>

#include "geometry/grain_shape.hpp"

namespace scribesph::geometry::shapes {

namespace sphere_keys {
using schema::Dimension;
using schema::KeySpec;
inline constexpr KeySpec radius{
    .name = "radius",
    .dimension = Dimension::length,
    .range = schema::positive,
    .default_text = "`\"10 um\"`",
    .help =
        "sphere radius (triangulated for `surface = \"mesh\"` by an icosphere of 5120 faces, chord error "
        "below 0.1 % of the radius)"};
inline constexpr std::array<const KeySpec*, 1> keys{&radius};
}  // namespace sphere_keys

struct Sphere {
  static constexpr std::string_view name = "sphere";
  static constexpr bool analytic = true;
  static constexpr std::span<const schema::KeySpec* const> keys = sphere_keys::keys;
  struct Parameters {
    double radius = 10e-6;  // m
    friend bool operator==(const Parameters&, const Parameters&) = default;
  };
  static Parameters read(const ShapeKeyReader& keys) {
    return {keys.quantity_or(sphere_keys::radius, Parameters{}.radius)};
  }
  static void write(ShapeKeyWriter& out, const Parameters& p) { out.number(sphere_keys::radius, p.radius); }
  static GrainGeometry build(const Parameters& p, const ShapePlacement& at);
};

}  // namespace scribesph::geometry::shapes
