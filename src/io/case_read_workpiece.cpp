// [workpiece], [[workpiece.velocity_region]], [workpiece.fibers], [workpiece.porosity] and
// [workpiece.grading]: the keys through their schema (case_schema.hpp), and the checks that span keys
// (a box inside the block, a fibre thicker than the spacing and thinner than the pitch, pores at an
// interface that exists, a fine box inside the block).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "io/case_read_sections.hpp"

namespace scribesph::io::detail {
namespace {

std::vector<std::string_view> material_names(const std::vector<setup::MaterialSettings>& materials) {
  std::vector<std::string_view> names;
  for (const auto& m : materials) names.push_back(m.name);
  return names;
}

// A key naming a material under [materials].
std::string read_material_reference(const Section& s, const KeySpec& k,
                                    const std::vector<setup::MaterialSettings>& materials) {
  const std::optional<std::string> name = s.text(k);
  if (!name) s.fail(k, "missing; name a material defined under [materials]");
  const std::vector<std::string_view> names = material_names(materials);
  if (std::find(names.begin(), names.end(), *name) != names.end()) return *name;
  if (names.empty()) {
    s.fail(k, fmt::format("material '{}' is not defined: there is no [materials] section; add "
                          "[materials.{}] with its model",
                          *name, *name));
  }
  s.fail(k, fmt::format("material '{}' is not defined under [materials]; {}", *name, suggestion(*name, names)));
}

// The tables of velocity_region: one [workpiece.velocity_region] or an array [[...]].
std::vector<const toml::table*> region_tables(const Section& wp, const toml::node& node) {
  std::vector<const toml::table*> tables;
  if (const toml::table* t = node.as_table()) {
    tables.push_back(t);  // [workpiece.velocity_region] written for a single region
  } else if (const toml::array* a = node.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::table* t = a->get(i)->as_table();
      if (t == nullptr) {
        wp.fail_element(schema::workpiece::velocity_region.name, i,
                        fmt::format("expected a table with min, max, velocity, got {}", type_name(*a->get(i))));
      }
      tables.push_back(t);
    }
  } else {
    wp.fail(schema::workpiece::velocity_region,
            fmt::format("expected [[workpiece.velocity_region]] tables, got {}", type_name(node)));
  }
  return tables;
}

setup::VelocityRegion read_velocity_region(const Section& r, const Box& block, double spacing) {
  namespace key = schema::velocity_region;
  r.allow_only({key::keys});
  for (const KeySpec* k : key::keys) {
    if (!r.has(*k)) r.fail(*k, "missing; a velocity region needs min, max and velocity");
  }
  setup::VelocityRegion region;
  region.min = *r.vec3(key::min);
  region.max = *r.vec3(key::max);
  region.velocity = *r.vec3(key::velocity);
  for (int c = 0; c < 3; ++c) {
    if (!(region.min[c] < region.max[c])) {
      r.fail(key::max, fmt::format("must be greater than min in every component, got min {} and max {}",
                                   vec_text(region.min, Dimension::length), vec_text(region.max, Dimension::length)));
    }
  }
  const double tolerance = 0.5 * spacing;
  if (!block.contains(region.min, tolerance) || !block.contains(region.max, tolerance)) {
    r.fail(block.contains(region.min, tolerance) ? key::max : key::min,
           fmt::format("the region {} .. {} reaches outside the block ({})", vec_text(region.min, Dimension::length),
                       vec_text(region.max, Dimension::length), block.text()));
  }
  return region;
}

std::vector<setup::VelocityRegion> read_velocity_regions(const Section& wp, const Box& block, double spacing) {
  std::vector<setup::VelocityRegion> regions;
  const std::string_view name = schema::workpiece::velocity_region.name;
  const toml::node* node = wp.find(name);
  if (node == nullptr) return regions;
  const std::vector<const toml::table*> tables = region_tables(wp, *node);
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const Section r(wp.ctx(), *tables[i], node->is_array() ? element_key(wp.key(name), i) : wp.key(name));
    regions.push_back(read_velocity_region(r, block, spacing));
  }
  return regions;
}

void read_fiber_orientation(const Section& f, setup::FiberSettings& fibers) {
  const KeySpec& k = schema::fibers::orientation;
  const toml::node* n = f.find(k.name);
  if (n == nullptr) return;
  if (n->is_array()) {
    const Vec3 v = to_vec3(f.ctx(), *n, f.key(k.name), Dimension::dimensionless);
    if (norm2(v) == 0.0) f.fail(k, "the fibre axis vector is zero");
    fibers.orientation = setup::FiberOrientation::vector;
    fibers.axis = unit_vector(v);
  } else if (n->is_string()) {
    const std::size_t i = *f.choice(k);
    constexpr std::array<setup::FiberOrientation, 3> kinds{setup::FiberOrientation::transversal,
                                                           setup::FiberOrientation::normal,
                                                           setup::FiberOrientation::longitudinal};
    constexpr std::array<Vec3, 3> axes{Vec3{0, 1, 0}, Vec3{0, 0, 1}, Vec3{1, 0, 0}};
    static_assert(kinds.size() == schema::fibers::orientations.size());
    fibers.orientation = kinds[i];
    fibers.axis = axes[i];
  } else {
    f.fail(k, fmt::format("expected \"transversal\", \"normal\", \"longitudinal\" or an axis [x, y, z], got {}",
                          type_name(*n)));
  }
}

setup::FiberSettings read_fibers(const Section& f, const setup::WorkpieceSettings& w,
                                 const std::vector<setup::MaterialSettings>& materials) {
  namespace key = schema::fibers;
  f.allow_only({key::keys});
  setup::FiberSettings fibers;
  fibers.material = read_material_reference(f, key::material, materials);
  fibers.diameter = f.quantity_or(key::diameter, fibers.diameter);
  fibers.pitch = f.quantity_or(key::pitch, fibers.pitch);
  if (fibers.diameter > fibers.pitch) {
    f.fail(key::diameter, fmt::format("fibres of diameter {} overlap at a pitch of {}; the diameter must not exceed "
                                      "the pitch",
                                      with_unit(fibers.diameter, Dimension::length),
                                      with_unit(fibers.pitch, Dimension::length)));
  }
  if (fibers.diameter < w.spacing) {
    f.fail(key::diameter, fmt::format("fibres of diameter {} are thinner than the particle spacing {} and cannot "
                                      "be resolved",
                                      with_unit(fibers.diameter, Dimension::length),
                                      with_unit(w.spacing, Dimension::length)));
  }
  read_fiber_orientation(f, fibers);
  if (auto i = f.choice(key::packing)) {
    fibers.packing = *i == 0 ? setup::FiberPacking::square : setup::FiberPacking::hexagonal;
  }
  if (const toml::node* n = f.find(key::offset.name)) {
    const std::string name = f.key(key::offset.name);
    const toml::array& a = to_array(f.ctx(), *n, name, "an array of 2 lengths");
    if (a.size() != 2) {
      f.fail(key::offset, fmt::format("expected 2 values (the shift in the fibres' cross-section plane), got {}",
                                      a.size()));
    }
    for (std::size_t i = 0; i < 2; ++i) fibers.offset[i] = to_quantity(f.ctx(), a[i], element_key(name, i), key::offset.dimension);
  }
  return fibers;
}

setup::PorositySettings read_porosity(const Section& p, bool has_fibers) {
  namespace key = schema::porosity;
  p.allow_only({key::keys});
  setup::PorositySettings porosity;
  porosity.volume_fraction = p.quantity_or(key::volume_fraction, porosity.volume_fraction);
  porosity.pore_diameter = p.quantity_or(key::pore_diameter, porosity.pore_diameter);
  if (const toml::node* n = p.find(key::seed.name)) {
    const auto* i = n->as_integer();
    if (i == nullptr) p.fail(key::seed, fmt::format("expected an integer, got {}", type_name(*n)));
    if (i->get() < 0) p.fail(key::seed, fmt::format("must not be negative, got {}", i->get()));
    porosity.seed = static_cast<unsigned long long>(i->get());
  }
  if (auto i = p.choice(key::location)) {
    constexpr std::array<setup::PoreLocation, 3> kinds{setup::PoreLocation::matrix, setup::PoreLocation::interface,
                                                       setup::PoreLocation::anywhere};
    static_assert(kinds.size() == key::locations.size());
    porosity.location = kinds[*i];
  }
  if (porosity.location == setup::PoreLocation::interface && !has_fibers) {
    p.fail(key::location, "pores at the fibre interface need [workpiece.fibers]");
  }
  return porosity;
}

setup::JitterSettings read_jitter(const Section& j) {
  namespace key = schema::jitter;
  j.allow_only({key::keys});
  setup::JitterSettings jitter;
  jitter.amplitude = j.quantity_or(key::amplitude, jitter.amplitude);
  if (const toml::node* n = j.find(key::seed.name)) {
    const auto* i = n->as_integer();
    if (i == nullptr) j.fail(key::seed, fmt::format("expected an integer, got {}", type_name(*n)));
    if (i->get() < 0) j.fail(key::seed, fmt::format("must not be negative, got {}", i->get()));
    jitter.seed = static_cast<unsigned long long>(i->get());
  }
  return jitter;
}

void read_size_and_spacing(const Section& s, setup::WorkpieceSettings& w) {
  namespace key = schema::workpiece;
  if (auto size = s.vec3(key::size)) w.size = *size;
  for (int i = 0; i < 3; ++i) {
    if (!(w.size[i] > 0.0)) {
      s.fail_element(key::size.name, static_cast<std::size_t>(i),
                     fmt::format("every edge of the block must be greater than zero, got {}",
                                 with_unit(w.size[i], Dimension::length)));
    }
  }
  w.spacing = s.quantity_or(key::spacing, w.spacing);
  const double shortest = std::min({w.size.x, w.size.y, w.size.z});
  if (w.spacing > shortest) {
    s.fail(key::spacing, fmt::format("the spacing {} is larger than the block's shortest edge {}",
                                     with_unit(w.spacing, Dimension::length), with_unit(shortest, Dimension::length)));
  }
}

// [workpiece.grading]: the keys, and the checks that need the block (a fine box inside it, a
// coarsest cube no larger than its thinnest side) and the solver (a margin of at least one fine
// smoothing length). The layout itself is geometry::make_graded_lattice's, from setup/grading.
setup::GradingSettings read_grading(const Section& g, const setup::WorkpieceSettings& w, double smoothing_factor) {
  namespace key = schema::grading;
  g.allow_only({key::keys});
  setup::GradingSettings grading;
  if (auto n = g.integer(key::levels)) grading.levels = static_cast<int>(*n);
  if (auto n = g.integer(key::layers)) grading.layers = static_cast<int>(*n);
  const double thinnest = std::min({w.size.x, w.size.y, w.size.z});
  const double coarsest = std::ldexp(w.spacing, grading.levels - 1);
  if (coarsest > thinnest * (1.0 + 1e-12)) {
    g.fail(key::levels, fmt::format("{} levels make the coarsest cubes {} across, more than the block's thinnest "
                                    "side {}",
                                    grading.levels, with_unit(coarsest, Dimension::length),
                                    with_unit(thinnest, Dimension::length)));
  }
  grading.fine_min = g.vec3(key::fine_min);
  grading.fine_max = g.vec3(key::fine_max);
  if (grading.fine_min.has_value() != grading.fine_max.has_value()) {
    g.fail(grading.fine_min ? key::fine_max : key::fine_min,
           "missing; the fine box needs both fine_min and fine_max (or neither, for the grain's swept volume)");
  }
  if (grading.fine_min) {
    for (int c = 0; c < 3; ++c) {
      if (!((*grading.fine_min)[c] < (*grading.fine_max)[c])) {
        g.fail(key::fine_max, fmt::format("must be greater than fine_min in every component, got fine_min {} and "
                                          "fine_max {}",
                                          vec_text(*grading.fine_min, Dimension::length),
                                          vec_text(*grading.fine_max, Dimension::length)));
      }
    }
    const Box block = block_of(w);
    const double tolerance = 0.5 * w.spacing;
    for (const KeySpec* k : {&key::fine_min, &key::fine_max}) {
      const Vec3& corner = k == &key::fine_min ? *grading.fine_min : *grading.fine_max;
      if (!block.contains(corner, tolerance)) {
        g.fail(*k, fmt::format("the corner {} lies outside the block ({})", vec_text(corner, Dimension::length),
                               block.text()));
      }
    }
  }
  grading.margin = g.quantity(key::margin);
  const double h = smoothing_factor * w.spacing;
  if (grading.margin && *grading.margin < h * (1.0 - 1e-12)) {
    g.fail(key::margin, fmt::format("{} is less than one smoothing length of the fine level ({}: smoothing_factor "
                                    "× spacing); the fine particles next to the cut would see the coarse level",
                                    with_unit(*grading.margin, Dimension::length), with_unit(h, Dimension::length)));
  }
  return grading;
}

std::vector<std::string> read_fixed_faces(const Section& s) {
  const KeySpec& k = schema::workpiece::fixed;
  const toml::node* n = s.find(k.name);
  const std::string name = s.key(k.name);
  const toml::array& a = to_array(s.ctx(), *n, name, "an array of face names");
  std::vector<std::string> faces;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string face = to_text(s.ctx(), a[i], element_key(name, i));
    if (std::find(k.choices.begin(), k.choices.end(), face) == k.choices.end()) {
      s.fail_element(k.name, i, fmt::format("unknown face '{}'; {}", face, suggestion(face, k.choices)));
    }
    faces.push_back(face);
  }
  return faces;
}

}  // namespace

Box block_of(const setup::WorkpieceSettings& w) {
  return {{0.0, -0.5 * w.size.y, -w.size.z}, {w.size.x, 0.5 * w.size.y, 0.0}};
}

setup::WorkpieceSettings read_workpiece(const std::optional<Section>& s, const Context& ctx,
                                        const std::vector<setup::MaterialSettings>& materials,
                                        double smoothing_factor) {
  namespace key = schema::workpiece;
  setup::WorkpieceSettings w;
  if (!s) ctx.fail_here("workpiece.material", "missing: the case has no [workpiece] section");
  s->allow_only({key::keys});
  read_size_and_spacing(*s, w);
  w.material = read_material_reference(*s, key::material, materials);
  if (s->has(key::fixed)) w.fixed = read_fixed_faces(*s);
  if (auto v = s->vec3(key::initial_velocity)) w.initial_velocity = *v;
  w.velocity_regions = read_velocity_regions(*s, block_of(w), w.spacing);
  if (auto f = s->subsection(key::fibers)) w.fibers = read_fibers(*f, w, materials);
  if (auto p = s->subsection(key::porosity)) w.porosity = read_porosity(*p, w.fibers.has_value());
  if (auto g = s->subsection(key::grading)) w.grading = read_grading(*g, w, smoothing_factor);
  if (auto j = s->subsection(key::jitter)) w.jitter = read_jitter(*j);
  return w;
}

}  // namespace scribesph::io::detail
