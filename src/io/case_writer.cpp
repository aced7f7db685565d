// The resolved case: a setup::Case written back as TOML, every quantity as an SI number with its
// unit in a comment, so that read_case gives back the same numbers. Each key's name and unit come
// from its schema::KeySpec (case_schema.hpp); only the order and the values are written here.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/case_read_sections.hpp"
#include "io/case_reader.hpp"
#include "io/case_section.hpp"

namespace scribesph::io {
namespace {

using detail::is_bare_key_char;
using detail::toml_basic_string;
using schema::KeySpec;
using units::Dimension;

// A double as a TOML float that reads back to the same bits.
std::string toml_number(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // "20" -> "20.0"; inf/nan never get here
  return s;
}

std::string toml_vec(const Vec3& v) {
  return fmt::format("[{}, {}, {}]", toml_number(v.x), toml_number(v.y), toml_number(v.z));
}

std::string toml_key(std::string_view k) {
  const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), is_bare_key_char);
  return bare ? std::string(k) : toml_basic_string(k);
}

// A material override's text: unquoted when it is a TOML number that reads back as the same text.
std::string toml_override(const std::string& text) {
  try {
    const toml::table t = toml::parse(fmt::format("v = {}", text));
    if (t.size() == 1) {
      const toml::node* n = t.get("v");
      if (n != nullptr && n->is_integer() && fmt::format("{}", n->as_integer()->get()) == text) return text;
      if (n != nullptr && n->is_floating_point() && std::isfinite(n->as_floating_point()->get()) &&
          fmt::format("{}", n->as_floating_point()->get()) == text) {
        return text;
      }
    }
  } catch (const toml::parse_error&) {
  }
  return toml_basic_string(text);
}

class TomlWriter {
 public:
  void comment(std::string_view text) { out_ += fmt::format("# {}\n", text); }
  void header(std::string_view name, bool array_of_tables = false) {
    out_ += array_of_tables ? fmt::format("\n[[{}]]\n", name) : fmt::format("\n[{}]\n", name);
  }
  void raw(std::string_view key, std::string_view value, std::string_view unit = {}) {
    out_ += fmt::format("{} = {}{}{}\n", toml_key(key), value, unit.empty() ? "" : "  # ", unit);
  }
  void raw(const KeySpec& k, std::string_view value) { raw(k.name, value, units::si_unit(k.dimension)); }
  void number(const KeySpec& k, double v) { raw(k, toml_number(v)); }
  void vec(const KeySpec& k, const Vec3& v) { raw(k, toml_vec(v)); }
  void text(const KeySpec& k, std::string_view v) { raw(k.name, toml_basic_string(v)); }
  // The word of an enumerated key: its `index`-th choice.
  void choice(const KeySpec& k, std::size_t index) { text(k, k.choices[index]); }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

void write_run_and_solver(TomlWriter& out, const setup::RunSettings& r, const setup::SolverSettings& s) {
  namespace run = schema::run;
  namespace key = schema::solver;
  out.header("run");
  if (r.end_time) out.number(run::end_time, *r.end_time);
  if (r.travel) out.number(run::travel, *r.travel);

  out.header("solver");
  out.choice(key::kernel, s.kernel == setup::KernelKind::wendland_c2 ? 0 : 1);
  out.number(key::smoothing_factor, s.smoothing_factor);
  out.number(key::cfl, s.cfl);
  out.choice(key::failure, s.failure == setup::FailureMode::erode ? 0 : 1);
  out.number(key::viscosity_alpha, s.viscosity_alpha);
  out.number(key::viscosity_beta, s.viscosity_beta);
  out.number(key::artificial_stress, s.artificial_stress);
  out.number(key::neighbour_skin, s.neighbour_skin);
  out.number(key::max_speed_factor, s.max_speed_factor);
}

void write_fibers(TomlWriter& out, const setup::FiberSettings& f) {
  namespace key = schema::fibers;
  out.header("workpiece.fibers");
  out.text(key::material, f.material);
  out.number(key::diameter, f.diameter);
  out.number(key::pitch, f.pitch);
  switch (f.orientation) {
    case setup::FiberOrientation::transversal: out.choice(key::orientation, 0); break;
    case setup::FiberOrientation::normal: out.choice(key::orientation, 1); break;
    case setup::FiberOrientation::longitudinal: out.choice(key::orientation, 2); break;
    case setup::FiberOrientation::vector: out.raw(key::orientation.name, toml_vec(f.axis)); break;
  }
  out.choice(key::packing, f.packing == setup::FiberPacking::square ? 0 : 1);
  out.raw(key::offset, fmt::format("[{}, {}]", toml_number(f.offset[0]), toml_number(f.offset[1])));
}

void write_workpiece(TomlWriter& out, const setup::WorkpieceSettings& w) {
  namespace key = schema::workpiece;
  out.header("workpiece");
  out.vec(key::size, w.size);
  out.number(key::spacing, w.spacing);
  out.text(key::material, w.material);
  std::string faces;
  for (const std::string& f : w.fixed) faces += (faces.empty() ? "" : ", ") + toml_basic_string(f);
  out.raw(key::fixed, fmt::format("[{}]", faces));
  out.vec(key::initial_velocity, w.initial_velocity);
  for (const setup::VelocityRegion& r : w.velocity_regions) {
    out.header("workpiece.velocity_region", true);
    out.vec(schema::velocity_region::min, r.min);
    out.vec(schema::velocity_region::max, r.max);
    out.vec(schema::velocity_region::velocity, r.velocity);
  }
  if (w.fibers) write_fibers(out, *w.fibers);
  if (w.porosity) {
    namespace pk = schema::porosity;
    const setup::PorositySettings& p = *w.porosity;
    out.header("workpiece.porosity");
    out.number(pk::volume_fraction, p.volume_fraction);
    out.number(pk::pore_diameter, p.pore_diameter);
    out.raw(pk::seed, fmt::format("{}", p.seed));
    out.choice(pk::location, static_cast<std::size_t>(p.location));
  }
  if (w.grading) {
    namespace gk = schema::grading;
    const setup::GradingSettings& g = *w.grading;
    out.header("workpiece.grading");
    out.raw(gk::levels, fmt::format("{}", g.levels));
    if (g.fine_min) out.vec(gk::fine_min, *g.fine_min);
    if (g.fine_max) out.vec(gk::fine_max, *g.fine_max);
    if (g.margin) out.number(gk::margin, *g.margin);
    out.raw(gk::layers, fmt::format("{}", g.layers));
  }
  if (w.jitter) {
    out.header("workpiece.jitter");
    out.number(schema::jitter::amplitude, w.jitter->amplitude);
    out.raw(schema::jitter::seed, fmt::format("{}", w.jitter->seed));
  }
}

void write_materials(TomlWriter& out, const std::vector<setup::MaterialSettings>& materials) {
  for (const setup::MaterialSettings& m : materials) {
    out.header("materials." + toml_key(m.name));
    out.text(schema::material::model, m.model);
    if (!m.preset.empty()) out.text(schema::material::preset, m.preset);
    for (const auto& [name, text] : m.overrides) out.raw(name, toml_override(text));
  }
}

// A grain shape's own keys into the [tool] table (geometry/grain_shape.hpp).
class ShapeKeys final : public geometry::ShapeKeyWriter {
 public:
  explicit ShapeKeys(TomlWriter& out) : out_(out) {}
  void number(const KeySpec& k, double v) override { out_.number(k, v); }
  void vec(const KeySpec& k, const Vec3& v) override { out_.vec(k, v); }
  void text(const KeySpec& k, std::string_view v) override { out_.text(k, v); }
  // Degrees as written ("90 deg" reads back as exactly 90), no unit comment.
  void angles_deg(const KeySpec& k, const Vec3& d) override {
    out_.raw(k.name, fmt::format("[\"{} deg\", \"{} deg\", \"{} deg\"]", d.x, d.y, d.z));
  }

 private:
  TomlWriter& out_;
};

void write_grain(TomlWriter& out, const setup::GrainSettings& t, bool in_list) {
  namespace key = schema::tool;
  out.header(in_list ? "tools" : "tool", in_list);
  out.text(key::shape, geometry::GrainShapes::name(t.shape));
  ShapeKeys keys(out);
  geometry::GrainShapes::write(t.shape, keys);
  out.number(key::depth_of_cut, t.depth_of_cut);
  out.number(key::start_gap, t.start_gap);
  out.number(key::speed, t.speed);
  out.vec(key::direction, t.direction);
  if (t.start) out.vec(key::start, *t.start);
  out.number(key::friction, t.friction);
  out.number(key::inclination, t.inclination);
  out.number(key::stiffness_scale, t.stiffness_scale);
  out.choice(key::surface, t.surface == setup::GrainSurface::mesh ? 1 : 0);
  // The path's keys only where they differ from the defaults, so that a scribe's resolved case (and
  // its case hash, which studies resume by) reads as before these keys existed.
  if (t.path != setup::GrainPathKind::straight) out.choice(key::path, static_cast<std::size_t>(t.path));
  if (t.hold != 0.0) out.number(key::hold, t.hold);
  if (t.unload) out.raw(key::unload.name, "true");
  if (t.wheel_radius) out.number(key::wheel_radius, *t.wheel_radius);
  if (t.feed != 0.0) out.number(key::feed, t.feed);
}

void write_output(TomlWriter& out, const setup::OutputSettings& o) {
  namespace key = schema::output;
  out.header("output");
  out.text(key::directory, o.directory);
  out.number(key::force_sample_rate, o.force_sample_rate);
  out.number(key::frame_interval, o.frame_interval);
  if (o.checkpoint_interval) out.number(key::checkpoint_interval, *o.checkpoint_interval);
  if (o.final_state) out.raw(key::final_state.name, "true");
  std::string probes;
  for (const Vec3& p : o.probes) probes += (probes.empty() ? "" : ", ") + toml_vec(p);
  out.raw(key::probes, fmt::format("[{}]", probes));
}

// Only when set: a case that does not continue another run is written as before.
void write_continue(TomlWriter& out, const setup::ContinueSettings& c) {
  namespace key = schema::continuation;
  if (c.is_default()) return;
  out.header("continue");
  out.number(key::groove_offset, c.groove_offset);
  if (c.groove_width) out.number(key::groove_width, *c.groove_width);
  if (c.drop_debris) out.raw(key::drop_debris.name, "true");
  if (c.relax_time != 0.0) out.number(key::relax_time, c.relax_time);
}

}  // namespace

std::string write_resolved_case(const setup::Case& c) {
  TomlWriter out;
  std::string source = c.source;
  std::replace(source.begin(), source.end(), '\n', ' ');
  out.comment("The resolved case, as scribesph read it: every quantity in SI (m, s, m/s, Pa, Hz, rad).");
  out.comment(fmt::format("Read from: {}", source));
  out.comment("Run it again with `scribesph run case.toml`; the schema is docs/case-file.md.");
  write_run_and_solver(out, c.run, c.solver);
  write_workpiece(out, c.workpiece);
  write_materials(out, c.materials);
  for (const setup::GrainSettings& g : c.grains) write_grain(out, g, c.grain_list);
  write_output(out, c.output);
  write_continue(out, c.continuation);
  return out.take();
}

}  // namespace scribesph::io
