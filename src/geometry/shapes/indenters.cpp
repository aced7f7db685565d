#include "geometry/shapes/indenters.hpp"

#include "geometry/grain_shapes.hpp"

namespace scribesph::geometry::shapes {
namespace {

GrainGeometry pyramid(std::string_view name, int faces, double face_axis_angle, const ShapePlacement& at) {
  return {name, pyramid_mesh(Pyramid{faces, face_axis_angle, indenter_height(at)}), ConvexSolid{}, {0, 0, 0}};
}

}  // namespace

GrainGeometry Berkovich::build(const Parameters& /*p*/, const ShapePlacement& at) {
  return pyramid(name, 3, kBerkovichFaceAngle, at);
}

GrainGeometry Vickers::build(const Parameters& /*p*/, const ShapePlacement& at) {
  return pyramid(name, 4, kVickersFaceAngle, at);
}

}  // namespace scribesph::geometry::shapes
