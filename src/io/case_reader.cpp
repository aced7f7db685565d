// Case files: TOML text -> a checked setup::Case in SI. Every key is read through its schema
// (io/case_schema.hpp): this file reads [run], [solver], [materials] and [output] and puts the case
// together; [workpiece] and [tool] have files of their own (case_read_workpiece.cpp,
// case_read_grain.cpp), --set is case_overrides.cpp, the resolved case case_writer.cpp.
#include "io/case_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>

#include "core/error.hpp"
#include "io/case_read_sections.hpp"
#include "material/registry.hpp"

namespace scribesph::io {
namespace {

using namespace detail;
using setup::Case;
namespace fs = std::filesystem;

setup::RunSettings read_run(const std::optional<Section>& s) {
  setup::RunSettings run;
  if (!s) return run;
  s->allow_only({schema::run::keys});
  run.end_time = s->quantity(schema::run::end_time);
  run.travel = s->quantity(schema::run::travel);
  return run;
}

setup::SolverSettings read_solver(const std::optional<Section>& s) {
  namespace key = schema::solver;
  setup::SolverSettings solver;
  if (!s) return solver;
  s->allow_only({key::keys});
  if (auto i = s->choice(key::kernel)) {
    solver.kernel = *i == 0 ? setup::KernelKind::wendland_c2 : setup::KernelKind::cubic_spline;
  }
  if (auto i = s->choice(key::failure)) {
    solver.failure = *i == 0 ? setup::FailureMode::erode : setup::FailureMode::fluid;
  }
  solver.smoothing_factor = s->quantity_or(key::smoothing_factor, solver.smoothing_factor);
  solver.cfl = s->quantity_or(key::cfl, solver.cfl);
  solver.viscosity_alpha = s->quantity_or(key::viscosity_alpha, solver.viscosity_alpha);
  solver.viscosity_beta = s->quantity_or(key::viscosity_beta, solver.viscosity_beta);
  solver.artificial_stress = s->quantity_or(key::artificial_stress, solver.artificial_stress);
  solver.neighbour_skin = s->quantity_or(key::neighbour_skin, solver.neighbour_skin);
  solver.max_speed_factor = s->quantity_or(key::max_speed_factor, solver.max_speed_factor);
  return solver;
}

// A material parameter as text: strings as written, numbers in their shortest exact form.
std::string override_text(const Context& ctx, const toml::node& n, const std::string& key) {
  if (const auto* s = n.as_string()) return s->get();
  if (const auto* i = n.as_integer()) return fmt::format("{}", i->get());
  if (const auto* f = n.as_floating_point()) {
    if (!std::isfinite(f->get())) ctx.fail(n, key, fmt::format("must be finite, got {}", f->get()));
    return fmt::format("{}", f->get());
  }
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  ctx.fail(n, key,
           fmt::format("a material parameter is a number or a string with a unit, got {}",
                       type_name(n)));
}

// Creates the model once, so that a parameter out of range or inconsistent with another is reported
// here, at the line of the parameter (or of the material's table when the value came from a preset),
// like every other key. The registry's messages read "<key>: <parameter>: <reason>".
void check_material(const Section& m, const toml::table& t, const setup::MaterialSettings& material) {
  const std::string& context = m.path();
  try {
    (void)material::make_model(material.model, material.preset, material.overrides, context);
  } catch (const InputError& e) {
    std::string_view what = e.what();
    if (what.rfind(context + ": ", 0) == 0) what.remove_prefix(context.size() + 2);
    const std::size_t colon = what.find(": ");
    if (colon != std::string_view::npos && t.contains(what.substr(0, colon))) {
      m.fail(what.substr(0, colon), what.substr(colon + 2));
    }
    m.ctx().fail(t, context, what);
  }
}

std::vector<setup::MaterialSettings> read_materials(const std::optional<Section>& s) {
  std::vector<setup::MaterialSettings> materials;
  if (!s) return materials;
  for (auto&& [name_key, node] : s->table()) {
    const std::string name(name_key.str());
    const toml::table* t = node.as_table();
    if (t == nullptr) {
      s->fail(name, fmt::format("expected a table [materials.{}] with model = \"jh2\" or \"elastic\", "
                                "got {}",
                                name, type_name(node)));
    }
    const Section m(s->ctx(), *t, s->key(name));
    setup::MaterialSettings material;
    material.name = name;
    const std::optional<std::string> model = m.text(schema::material::model);
    if (!model) m.fail(schema::material::model, "missing; give the material model, e.g. model = \"jh2\"");
    if (model->empty()) m.fail(schema::material::model, "must not be empty");
    material.model = *model;
    material.preset = m.text(schema::material::preset).value_or("");
    for (auto&& [parameter_key, value] : *t) {
      const std::string parameter(parameter_key.str());
      if (parameter == schema::material::model.name || parameter == schema::material::preset.name) continue;
      material.overrides.emplace_back(parameter, override_text(m.ctx(), value, m.key(parameter)));
    }
    materials.push_back(std::move(material));
  }
  return materials;
}

setup::OutputSettings read_output(const std::optional<Section>& s, const setup::WorkpieceSettings& w) {
  namespace key = schema::output;
  setup::OutputSettings out;
  if (!s) return out;
  s->allow_only({key::keys});
  if (auto dir = s->text(key::directory)) {
    if (dir->empty()) s->fail(key::directory, "must not be empty");
    out.directory = *dir;
  }
  out.force_sample_rate = s->quantity_or(key::force_sample_rate, out.force_sample_rate);
  out.frame_interval = s->quantity_or(key::frame_interval, out.frame_interval);
  out.checkpoint_interval = s->quantity(key::checkpoint_interval);
  out.final_state = s->boolean(key::final_state).value_or(false);
  if (const toml::node* n = s->find(key::probes.name)) {
    const std::string name = s->key(key::probes.name);
    const toml::array& a = to_array(s->ctx(), *n, name, "an array of points [[x, y, z], ...]");
    const Box block = block_of(w);
    const double tolerance = 1e-6 * w.spacing;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_array()) {
        s->fail_element(key::probes.name, i,
                        fmt::format("expected a point [x, y, z], got {} (probes is a list of points: "
                                    "[[x, y, z], ...])",
                                    type_name(a[i])));
      }
      const Vec3 p = to_vec3(s->ctx(), a[i], element_key(name, i), key::probes.dimension);
      if (!block.contains(p, tolerance)) {
        s->fail_element(key::probes.name, i,
                        fmt::format("the probe {} is outside the block ({})", vec_text(p, Dimension::length),
                                    block.text()));
      }
      out.probes.push_back(p);
    }
  }
  return out;
}

// [continue]: read in every case; only a pass run with --continue-from may set it (the driver checks).
setup::ContinueSettings read_continue(const std::optional<Section>& s) {
  namespace key = schema::continuation;
  setup::ContinueSettings out;
  if (!s) return out;
  s->allow_only({key::keys});
  out.groove_offset = s->quantity_or(key::groove_offset, out.groove_offset);
  out.groove_width = s->quantity(key::groove_width);
  out.drop_debris = s->boolean(key::drop_debris).value_or(false);
  out.relax_time = s->quantity_or(key::relax_time, out.relax_time);
  return out;
}

}  // namespace

toml::table parse_case_text(std::string_view text, std::string source_name) {
  try {
    return toml::parse(text, std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    const toml::source_position at = e.source().begin;
    std::string description(e.description());
    std::replace(description.begin(), description.end(), '\n', ' ');  // messages are one line
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", source_name, at.line, at.column,
                                 description));
  }
}

toml::table load_case_table(const std::filesystem::path& file) {
  std::error_code error;
  if (!fs::is_regular_file(file, error)) {
    throw InputError(fmt::format("{}: cannot read the case file: {}", file.string(),
                                 fs::exists(file, error) ? "not a regular file" : "no such file"));
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw InputError(fmt::format("{}: cannot read the case file", file.string()));
  return parse_case_text(text.str(), file.string());
}

setup::Case read_case(const toml::table& table, std::string source) {
  const Context ctx(std::move(source));
  const Section root(ctx, table, "");
  root.allow_top_level();

  Case c;
  c.source = ctx.source();
  c.materials = read_materials(root.subsection("materials"));
  const std::optional<Section> run = root.subsection("run");
  c.run = read_run(run);
  c.solver = read_solver(root.subsection("solver"));
  c.workpiece = read_workpiece(root.subsection("workpiece"), ctx, c.materials, c.solver.smoothing_factor);
  read_grains(root, c);
  c.output = read_output(root.subsection("output"), c.workpiece);
  c.continuation = read_continue(root.subsection("continue"));

  if (!c.run.end_time && !c.run.travel) {
    const std::string reason =
        "the run has no end: give run.end_time (e.g. \"3 us\") or run.travel (e.g. \"60 um\")";
    if (run) ctx.fail(run->table(), "run.end_time", reason);
    ctx.fail_here("run.end_time", reason);
  }
  if (c.run.travel && c.grains.empty()) {
    run->fail(schema::run::travel, "run.travel is the grain's travel, but the case has no [tool] (or [[tools]])");
  }
  return c;
}

setup::Case load_case(const std::filesystem::path& file, const std::vector<std::string>& set_args) {
  const std::string source = file.empty() ? std::string(builtin_demo_source) : file.string();
  toml::table table = file.empty() ? parse_case_text(builtin_demo_case_text(), source) : load_case_table(file);
  apply_overrides(table, set_args, source);
  setup::Case c = read_case(table, source);
  check_materials(table, c);
  return c;
}

void check_materials(const toml::table& table, const setup::Case& c) {
  const Context ctx(c.source);
  const Section root(ctx, table, "");
  const std::optional<Section> materials = root.subsection("materials");
  if (!materials) return;
  for (const setup::MaterialSettings& m : c.materials) {
    const toml::table* t = materials->table().get_as<toml::table>(m.name);
    if (t != nullptr) check_material(Section(ctx, *t, materials->key(m.name)), *t, m);
  }
}

}  // namespace scribesph::io
