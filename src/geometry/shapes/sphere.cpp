#include "geometry/shapes/sphere.hpp"

#include "geometry/grain_shapes.hpp"

namespace scribesph::geometry::shapes {

GrainGeometry Sphere::build(const Parameters& p, const ShapePlacement& at) {
  return {name,
          icosphere(p.radius, at.sphere_subdivisions),
          geometry::Sphere{{0, 0, 0}, p.radius},
          {0, 0, -p.radius}};
}

}  // namespace scribesph::geometry::shapes
