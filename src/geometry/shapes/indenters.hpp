#pragma once
// berkovich, vickers: the standard indenters, regular pyramids with the apex at the origin (the
// reference point, the lowest point), the axis along +z and a flat top at indenter_height (clear of
// the deepest point they reach, geometry/grain_shapes.hpp). Each side face makes the published angle
// psi with the axis (kBerkovichFaceAngle 65.27 deg, 3 faces; kVickersFaceAngle 68 deg, 4 faces), so
// the cross-section at height h is a regular polygon of inradius h tan(psi). Convex: exact contact.
// No keys of their own.
#include <array>
#include <string_view>

#include "geometry/grain_shape.hpp"

namespace scribesph::geometry::shapes {

// What the two pyramids share (distinct Parameters types: one per number of faces).
template <int Faces>
struct RegularPyramid {
  static constexpr bool analytic = true;
  static constexpr std::span<const schema::KeySpec* const> keys{};
  struct Parameters {
    friend bool operator==(const Parameters&, const Parameters&) = default;
  };
  static Parameters read(const ShapeKeyReader& /*keys*/) { return {}; }
  static void write(ShapeKeyWriter& /*out*/, const Parameters& /*p*/) {}
};

struct Berkovich : RegularPyramid<3> {
  static constexpr std::string_view name = "berkovich";
  static GrainGeometry build(const Parameters& p, const ShapePlacement& at);
};

struct Vickers : RegularPyramid<4> {
  static constexpr std::string_view name = "vickers";
  static GrainGeometry build(const Parameters& p, const ShapePlacement& at);
};

}  // namespace scribesph::geometry::shapes
