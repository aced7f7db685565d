// [tool], the table that describes the grain: its shape and the shape's own keys (read by the shape,
// geometry/shapes/, through ShapeKeys below), its path, and the checks of its placement against the
// block. Keys through their schema (case_schema.hpp, and each shape's KeySpecs).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <utility>

#include "core/error.hpp"
#include "io/case_read_sections.hpp"

namespace scribesph::io::detail {
namespace {

namespace fs = std::filesystem;

// A rotation angle kept in degrees: "90 deg" is read as exactly 90; other units and plain numbers
// (radians, SI) are converted.
double rotation_degrees(const Context& ctx, const toml::node& n, const std::string& key) {
  if (const auto* s = n.as_string()) {
    std::string_view t = s->get();
    while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
    if (t.ends_with("deg")) {
      t.remove_suffix(3);
      try {
        return units::parse_number(t, key);
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}", ctx.where(n), e.what()));
      }
    }
  }
  return to_quantity(ctx, n, key, Dimension::angle) * 180.0 / pi;
}

// Relative STL paths are relative to the case file's folder (the current folder for the demo).
fs::path resolve_file(const Section& t, const KeySpec& k, std::string_view text) {
  fs::path path(text);
  const std::string& source = t.ctx().source();
  if (path.is_relative() && !source.empty() && !source.starts_with("<")) path = fs::path(source).parent_path() / path;
  std::error_code error;
  fs::path absolute = fs::absolute(path, error);
  if (error) absolute = path;
  absolute = absolute.lexically_normal();
  if (!fs::is_regular_file(absolute, error)) {
    t.fail(k, fmt::format("cannot find the STL file '{}'{}", absolute.string(),
                          fs::path(text).is_relative() ? " (a relative path is relative to the case file's folder)"
                                                       : ""));
  }
  return absolute;
}

// A grain shape's own keys through this table (geometry/grain_shape.hpp).
class ShapeKeys final : public geometry::ShapeKeyReader {
 public:
  explicit ShapeKeys(const Section& t) : t_(t) {}
  bool has(const KeySpec& k) const override { return t_.has(k); }
  std::optional<double> quantity(const KeySpec& k) const override { return t_.quantity(k); }
  double quantity_or(const KeySpec& k, double fallback) const override { return t_.quantity_or(k, fallback); }
  std::optional<Vec3> vec3(const KeySpec& k) const override { return t_.vec3(k); }
  std::optional<std::string> text(const KeySpec& k) const override { return t_.text(k); }
  std::optional<Vec3> angles_deg(const KeySpec& k) const override {
    const toml::node* n = t_.find(k.name);
    if (!n) return std::nullopt;
    const std::string name = t_.key(k.name);
    const toml::array& a = to_array(t_.ctx(), *n, name, "an array of 3 angles");
    if (a.size() != 3) t_.fail(k, fmt::format("expected 3 angles [x, y, z], got {}", a.size()));
    Vec3 degrees;
    for (std::size_t i = 0; i < 3; ++i) {
      degrees[static_cast<int>(i)] = rotation_degrees(t_.ctx(), a[i], element_key(name, i));
    }
    return degrees;
  }
  std::string existing_file(const KeySpec& k, std::string_view text) const override {
    return resolve_file(t_, k, text).string();
  }
  [[noreturn]] void fail(const KeySpec& k, const std::string& reason) const override { t_.fail(k, reason); }
  [[noreturn]] void fail_choice(const KeySpec& k, const std::string& given) const override {
    t_.fail(k, fmt::format("unknown {} '{}'; {}", k.choice_noun, given, suggestion(given, k.choices)));
  }
  Vec3 unit_vector(const Vec3& v) const override { return detail::unit_vector(v); }
  std::string vector_text(const Vec3& v, Dimension d) const override { return vec_text(v, d); }

 private:
  const Section& t_;
};

// The shape, and the keys of that shape; keys of the other shapes are mistakes, not silently ignored.
void read_shape(const Section& t, setup::GrainSettings& grain) {
  using Shapes = geometry::GrainShapes;
  const std::size_t shape = t.choice(schema::tool::shape).value_or(0);
  const std::span<const KeySpec* const> own = Shapes::keys(shape);
  for (std::size_t other = 0; other < Shapes::size; ++other) {
    if (other == shape) continue;
    for (const KeySpec* k : Shapes::keys(other)) {
      const bool shared = std::any_of(own.begin(), own.end(), [&](const KeySpec* o) { return o->name == k->name; });
      if (!shared && t.has(*k)) {
        t.fail(*k, fmt::format("applies only to shape = \"{}\" (this grain is \"{}\")", Shapes::names[other],
                               Shapes::names[shape]));
      }
    }
  }
  grain.shape = Shapes::read(shape, ShapeKeys(t));
}

// Depth, gap, speed, direction and the contact's keys.
void read_path_and_contact(const Section& t, const setup::WorkpieceSettings& w, setup::GrainSettings& grain) {
  namespace key = schema::tool;
  grain.depth_of_cut = t.quantity_or(key::depth_of_cut, grain.depth_of_cut);
  grain.start = t.vec3(key::start);
  // A given start overrides depth_of_cut, except for an indentation (whose direction is read below,
  // read_path_kind checks it then).
  if (!grain.start && grain.depth_of_cut >= w.size.z) {
    t.fail(key::depth_of_cut, fmt::format("the grain would cut {} deep, through the whole block ({} deep)",
                                          with_unit(grain.depth_of_cut, Dimension::length),
                                          with_unit(w.size.z, Dimension::length)));
  }
  grain.start_gap = t.quantity_or(key::start_gap, grain.start_gap);
  grain.speed = t.quantity_or(key::speed, grain.speed);
  if (auto d = t.vec3(key::direction)) {
    if (norm2(*d) == 0.0) t.fail(key::direction, "the direction vector is zero");
    grain.direction = unit_vector(*d);
  }
  grain.friction = t.quantity_or(key::friction, grain.friction);
  grain.inclination = t.quantity_or(key::inclination, grain.inclination);
  if (!(std::abs(grain.inclination) < 0.5 * pi)) {
    t.fail(key::inclination,
           fmt::format("must be between -90 deg and 90 deg, got {:.6g} deg", grain.inclination * 180.0 / pi));
  }
  grain.stiffness_scale = t.quantity_or(key::stiffness_scale, grain.stiffness_scale);
  const bool analytic = geometry::GrainShapes::analytic(grain.shape);
  if (!analytic) grain.surface = setup::GrainSurface::mesh;
  if (auto i = t.choice(key::surface)) {
    grain.surface = static_cast<setup::GrainSurface>(*i);
    if (!analytic && grain.surface == setup::GrainSurface::analytic) {
      t.fail(key::surface, fmt::format("an {} grain has no analytic shape; its contact surface is its mesh (surface = "
                                       "\"mesh\")",
                                       geometry::GrainShapes::name(grain.shape)));
    }
  }
}

// The keys of one kind of path are mistakes on another, not silently ignored.
void refuse_on(const Section& t, std::initializer_list<const KeySpec*> keys, std::string_view why) {
  for (const KeySpec* k : keys) {
    if (t.has(*k)) t.fail(*k, why);
  }
}

// The arc: a wheel larger than the cut, turning faster than the table moves, in the x-z plane, its
// lowest point inside the block.
void read_arc_keys(const Section& t, setup::GrainSettings& grain) {
  namespace key = schema::tool;
  if (t.has(key::start)) {
    t.fail(key::start, "not used with path = \"arc\": the arc's lowest point is at depth_of_cut under the middle of "
                       "the top face, and start_gap places the grain in front of the block at t = 0");
  }
  if (grain.direction != Vec3{1.0, 0.0, 0.0}) {
    t.fail(key::direction, fmt::format("the arc lies in the x-z plane, the grain moving along +x at its lowest point: "
                                       "direction must be [1, 0, 0], got {}",
                                       vec_text(grain.direction, Dimension::dimensionless)));
  }
  if (!grain.wheel_radius) t.fail(key::wheel_radius, "missing; path = \"arc\" needs the wheel's radius");
  if (!(*grain.wheel_radius > grain.depth_of_cut)) {
    t.fail(key::wheel_radius, fmt::format("{} is below the depth of cut {}: the wheel cannot cut that deep",
                                          with_unit(*grain.wheel_radius, Dimension::length),
                                          with_unit(grain.depth_of_cut, Dimension::length)));
  }
  if (!(grain.feed < grain.speed)) {
    t.fail(key::feed, fmt::format("{} is not below the grain's speed {}: the grain would not move forward at the "
                                  "bottom of the wheel",
                                  with_unit(grain.feed, Dimension::speed), with_unit(grain.speed, Dimension::speed)));
  }
  if (!(grain.depth_of_cut > 0.0)) {
    t.fail(key::depth_of_cut, "the arc's lowest point is on the top surface (depth 0): the grain never reaches "
                              "into the workpiece");
  }
}

// tool.path and the keys of an indentation (hold, unload) and of the arc (wheel_radius, feed).
void read_path_kind(const Section& t, const setup::WorkpieceSettings& w, setup::GrainSettings& grain) {
  namespace key = schema::tool;
  if (auto i = t.choice(key::path)) grain.path = static_cast<setup::GrainPathKind>(*i);
  const bool indentation = setup::is_indentation(grain);
  // Values first (their range checks name the key whatever the path), then whether they apply.
  grain.hold = t.quantity_or(key::hold, grain.hold);
  grain.unload = t.boolean(key::unload).value_or(grain.unload);
  grain.wheel_radius = t.quantity(key::wheel_radius);
  grain.feed = t.quantity_or(key::feed, grain.feed);
  if (!indentation) {
    refuse_on(t, {&key::hold, &key::unload},
              "applies only to an indentation (path = \"straight\" with a direction into the surface, z < 0)");
  }
  if (grain.path != setup::GrainPathKind::arc) refuse_on(t, {&key::wheel_radius, &key::feed}, "applies only to path = \"arc\"");
  if (indentation) {
    if (grain.inclination != 0.0) {
      t.fail(key::inclination, "an indentation is not tilted: give the tilted direction itself as tool.direction");
    }
    if (grain.depth_of_cut >= w.size.z) {
      t.fail(key::depth_of_cut, fmt::format("the grain would turn {} deep, at or below the block's bottom ({} deep)",
                                            with_unit(grain.depth_of_cut, Dimension::length),
                                            with_unit(w.size.z, Dimension::length)));
    }
  }
  if (grain.path == setup::GrainPathKind::arc) read_arc_keys(t, grain);
}

// The grain must start outside the block and its path must reach it.
void check_placement(const Section& t, const setup::WorkpieceSettings& w, const setup::GrainSettings& grain) {
  const Box block = block_of(w);
  // Without a start, an indentation and the arc are placed by the set-up (setup/grain_paths.hpp),
  // which checks them.
  if (!grain.start && (grain.path == setup::GrainPathKind::arc || setup::is_indentation(grain))) return;
  const Vec3 reference = grain.start.value_or(Vec3{-grain.start_gap, 0.0, -grain.depth_of_cut});
  const KeySpec& where_key = grain.start ? schema::tool::start : schema::tool::direction;
  if (grain.start && block.strictly_inside(*grain.start, 0.5 * w.spacing)) {
    t.fail(schema::tool::start,
           fmt::format("the grain's reference point {} is inside the block ({}); start it outside, e.g. at x < 0 or "
                       "z > 0",
                       vec_text(*grain.start, Dimension::length), block.text()));
  }
  if (!block.ray_hits(reference, grain.direction)) {
    t.fail(where_key, fmt::format("the grain's path from {} along {} never reaches the block ({})",
                                  vec_text(reference, Dimension::length),
                                  vec_text(grain.direction, Dimension::dimensionless), block.text()));
  }
}

}  // namespace

setup::GrainSettings read_grain(const Section& t, const setup::WorkpieceSettings& w) {
  static constexpr auto shape_keys = geometry::GrainShapes::all_keys();
  t.allow_only({schema::tool::keys, shape_keys});
  setup::GrainSettings grain;
  read_shape(t, grain);
  read_path_and_contact(t, w, grain);
  read_path_kind(t, w, grain);
  check_placement(t, w, grain);
  return grain;
}

void read_grains(const Section& root, setup::Case& c) {
  const toml::node* list = root.find("tools");
  if (root.has("tool") && list) {
    root.ctx().fail(*list, "tools",
                    "a case has either one grain in [tool] or several in [[tools]], not both; move the [tool] "
                    "table into the list as its first [[tools]] entry");
  }
  if (auto grain_table = root.subsection("tool")) {
    c.grains.push_back(read_grain(*grain_table, c.workpiece));
    return;
  }
  if (!list) return;
  const toml::array* tables = list->as_array();
  if (!tables || tables->empty() || !tables->is_array_of_tables()) {
    root.ctx().fail(*list, "tools",
                    "expected an array of tables: one [[tools]] table per grain, each with the keys of [tool]");
  }
  c.grain_list = true;
  for (std::size_t k = 0; k < tables->size(); ++k) {
    const Section t(root.ctx(), *(*tables)[k].as_table(), c.grain_table(k));
    c.grains.push_back(read_grain(t, c.workpiece));
  }
}

}  // namespace scribesph::io::detail
