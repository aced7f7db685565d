#include "geometry/shapes/stl.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"
#include "geometry/grain_shapes.hpp"

namespace scribesph::geometry::shapes {

Stl::Parameters Stl::read(const ShapeKeyReader& t) {
  namespace key = stl_keys;
  Parameters p;
  const std::optional<std::string> file = t.text(key::file);
  if (!file) t.fail(key::file, "missing; an stl grain needs file = \"grain.stl\"");
  if (file->empty()) t.fail(key::file, "must not be empty; give the STL file's path");
  p.file = t.existing_file(key::file, *file);
  p.scale = t.quantity_or(key::scale, p.scale);
  if (auto rotation = t.angles_deg(key::rotation)) p.rotation_deg = *rotation;
  return p;
}

void Stl::write(ShapeKeyWriter& out, const Parameters& p) {
  namespace key = stl_keys;
  out.text(key::file, p.file);
  out.number(key::scale, p.scale);
  out.angles_deg(key::rotation, p.rotation_deg);
}

GrainGeometry Stl::build(const Parameters& p, const ShapePlacement& /*at*/) {
  if (p.file.empty()) throw InputError("tool.file: a grain of shape 'stl' needs a file");
  if (!std::isfinite(p.scale) || p.scale <= 0.0) {
    throw InputError(fmt::format("tool.scale: must be positive, got {}", p.scale));
  }
  GrainGeometry grain{name, load_stl_solid(p.file), std::monostate{}, {}};
  scale_and_rotate(grain.mesh, p.scale, p.rotation_deg);
  grain.reference_point = lowest_point(grain.mesh);
  return grain;
}

}  // namespace scribesph::geometry::shapes
