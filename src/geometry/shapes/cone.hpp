#pragma once
// cone: apex at the origin (the reference point), axis +z, half-angle `cone_angle`, flat top at
// indenter_height (geometry/grain_shapes.hpp); projected area pi tan^2(alpha) h^2. Meshed with
// kConeSegments sides (a vertex on +x), analytic in the contact.
#include <array>
#include <numbers>
#include <string_view>

#include "geometry/grain_shape.hpp"

namespace scribesph::geometry::shapes {

namespace cone_keys {
using schema::Dimension;
using schema::KeySpec;
inline constexpr KeySpec cone_angle{
    .name = "cone_angle",
    .dimension = Dimension::angle,
    .default_text = "`\"70.3 deg\"`",
    .range_text = "(0°, 90°)",
    .help =
        "half-angle between the cone's side and its axis; 70.3° has the projected area of the Berkovich "
        "and Vickers pyramids (24.5 h²); write degrees as `\"70.3 deg\"` (a plain number is radians)"};
inline constexpr std::array<const KeySpec*, 1> keys{&cone_angle};
}  // namespace cone_keys

struct Cone {
  static constexpr std::string_view name = "cone";
  static constexpr bool analytic = true;
  static constexpr std::span<const schema::KeySpec* const> keys = cone_keys::keys;
  struct Parameters {
    // Half-angle, rad. 70.3 deg is the cone with the projected area of the Berkovich and Vickers
    // pyramids, pi tan^2(70.3 deg) = 24.5 (A. C. Fischer-Cripps, Nanoindentation, 3rd ed., Springer
    // 2011, Table 1.1).
    double cone_angle = 70.3 * std::numbers::pi / 180.0;
    friend bool operator==(const Parameters&, const Parameters&) = default;
  };
  // The half-angle strictly between 0 and 90 degrees (a flat punch and a needle are no cones).
  static Parameters read(const ShapeKeyReader& keys);
  static void write(ShapeKeyWriter& out, const Parameters& p) {
    out.number(cone_keys::cone_angle, p.cone_angle);
  }
  static GrainGeometry build(const Parameters& p, const ShapePlacement& at);
};

}  // namespace scribesph::geometry::shapes
