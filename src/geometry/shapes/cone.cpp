#include "geometry/shapes/cone.hpp"

#include <fmt/format.h>

#include "geometry/grain_shapes.hpp"

namespace scribesph::geometry::shapes {

Cone::Parameters Cone::read(const ShapeKeyReader& t) {
  const schema::KeySpec& k = cone_keys::cone_angle;
  Parameters p;
  p.cone_angle = t.quantity_or(k, p.cone_angle);
  if (!(p.cone_angle > 0.0 && p.cone_angle < 0.5 * std::numbers::pi)) {
    t.fail(k, fmt::format("must be between 0 deg and 90 deg, got {:.6g} deg",
                          p.cone_angle * 180.0 / std::numbers::pi));
  }
  return p;
}

GrainGeometry Cone::build(const Parameters& p, const ShapePlacement& at) {
  const geometry::Cone cone{p.cone_angle, indenter_height(at)};
  return {name, cone_mesh(cone), cone, {0, 0, 0}};
}

}  // namespace scribesph::geometry::shapes
