#include "driver/continuation.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include "core/error.hpp"
#include "io/case_reader.hpp"
#include "io/json_writer.hpp"

namespace scribesph::driver {
namespace fs = std::filesystem;
namespace {

// The tables a continued pass may change (its grains: [tool] or [[tools]]; how it starts).
bool may_change(std::string_view top) {
  return top == "tool" || top == "tools" || top == "run" || top == "output" || top == "continue";
}

// A value to the last bit (toml++'s own TOML text of it), for the comparison.
std::string exact(const toml::node* n) {
  if (!n) return {};
  std::ostringstream out;
  n->visit([&](const auto& v) { out << v; });
  return out.str();
}

// A value as the messages show it: numbers to 6 significant digits (the resolved case holds them
// to the last bit), arrays element by element.
std::string shown(const toml::node* n) {
  if (!n) return "(not set)";
  if (const auto* f = n->as_floating_point()) return fmt::format("{:.6g}", f->get());
  if (const auto* a = n->as_array()) {
    std::string out;
    for (const toml::node& e : *a) out += (out.empty() ? "" : ", ") + shown(&e);
    return "[" + out + "]";
  }
  return exact(n);
}

// The first key (dotted) whose value differs between two resolved cases, outside may_change; or
// nothing. Both tables are io::write_resolved_case's, so every default is written out.
std::optional<std::string> first_difference(const toml::table& a, const toml::table& b, const std::string& prefix,
                                            std::string& a_value, std::string& b_value) {
  auto visit_key = [&](std::string_view key) -> std::optional<std::string> {
    const std::string path = prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
    if (prefix.empty() && may_change(key)) return std::nullopt;
    const toml::node* x = a.get(key);
    const toml::node* y = b.get(key);
    if (x && y && x->is_table() && y->is_table()) {
      return first_difference(*x->as_table(), *y->as_table(), path, a_value, b_value);
    }
    if (!x || !y || exact(x) != exact(y)) {
      a_value = shown(x);
      b_value = shown(y);
      return path;
    }
    return std::nullopt;
  };
  for (const auto& [key, node] : a) {
    if (auto d = visit_key(key.str())) return d;
  }
  for (const auto& [key, node] : b) {
    if (!a.contains(key.str())) {
      if (auto d = visit_key(key.str())) return d;
    }
  }
  return std::nullopt;
}

void check_tables(const toml::table& first, const toml::table& here, const std::string& next_source,
                  const std::string& first_source) {
  std::string first_value, here_value;
  if (const std::optional<std::string> key = first_difference(first, here, "", first_value, here_value)) {
    throw InputError(fmt::format("{}: {}: {} here, {} in the run it continues ({}); a continued pass changes only "
                                 "[tool], [run], [output] and [continue]",
                                 next_source, *key, here_value, first_value, first_source));
  }
}

// [continue] drop_debris: the eroded particles at rest, their kinetic energy out of the model.
DroppedDebris stop_debris(sph::Particles& p) {
  DroppedDebris d;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_eroded(i)) continue;
    ++d.count;
    d.mass += p.mass[i];
    d.kinetic_energy += 0.5 * p.mass[i] * dot(p.velocity[i], p.velocity[i]);
    p.velocity[i] = Vec3{};
    p.acceleration[i] = Vec3{};
    p.dissipative_acceleration[i] = Vec3{};
  }
  return d;
}

// A fresh run's start from an end state: see load_continuation.
void start_afresh(io::Checkpoint& s) {
  s.solver.time = 0.0;
  s.solver.steps = 0;
  s.solver.reaction_impulse = Vec3{};
  s.solver.neighbour_builds = 0;
  s.grains.clear();
  sph::Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.acceleration[i] -= p.external_acceleration[i];
    p.external_acceleration[i] = Vec3{};
    p.external_work[i] = 0.0;
  }
  s.output = io::OutputBookkeeping{};
}

// [continue] groove_width when the case leaves it to be measured: `summary`'s groove.width_m (the
// continued run's summary.json, read from `file`; null when it could not be read).
void resolve_groove_width(const nlohmann::json& summary, const fs::path& file, setup::Case& next) {
  setup::ContinueSettings& k = next.continuation;
  if (k.groove_offset == 0.0 || k.groove_width) return;
  const nlohmann::json* width = summary.is_object() && summary.contains("groove") && summary["groove"].is_object() &&
                                        summary["groove"].contains("width_m")
                                    ? &summary["groove"]["width_m"]
                                    : nullptr;
  if (!width || !width->is_number() || !(width->get<double>() > 0.0)) {
    throw InputError(fmt::format("{}: continue.groove_offset: the width it counts in is measured from {} "
                                 "(groove.width_m), which {}; give continue.groove_width",
                                 next.source, file.string(),
                                 summary.is_object() ? "records no groove" : "cannot be read"));
  }
  k.groove_width = width->get<double>();
}

}  // namespace

nlohmann::json Continuation::record() const {
  nlohmann::json j;
  j["from"] = from.string();
  j["first_case_hash"] = first_case_hash.empty() ? nlohmann::json(nullptr) : nlohmann::json(first_case_hash);
  j["first_end_time_s"] = first_end_time;
  j["lateral_shift_m"] = lateral_shift;
  j["debris"] = debris ? nlohmann::json{{"count", debris->count},
                                        {"mass_kg", debris->mass},
                                        {"kinetic_energy_J", debris->kinetic_energy}}
                       : nlohmann::json(nullptr);
  j["relaxation"] = relaxation ? nlohmann::json{{"time_s", relaxation->time},
                                                {"steps", relaxation->steps},
                                                {"damping_time_s", relaxation->damping_time},
                                                {"kinetic_energy_before_J", relaxation->kinetic_before},
                                                {"kinetic_energy_after_J", relaxation->kinetic_after}}
                               : nlohmann::json(nullptr);
  return j;
}

void check_continues(const setup::Case& first, const setup::Case& next, const std::string& first_source) {
  check_tables(io::parse_case_text(io::write_resolved_case(first), first_source),
               io::parse_case_text(io::write_resolved_case(next), next.source), next.source, first_source);
}

void check_not_continued(const setup::Case& c) {
  const setup::ContinueSettings& k = c.continuation;
  if (k.is_default()) return;
  const char* key = k.groove_offset != 0.0 ? "groove_offset"
                    : k.groove_width       ? "groove_width"
                    : k.drop_debris        ? "drop_debris"
                                           : "relax_time";
  throw InputError(fmt::format("{}: continue.{}: [continue] is for a pass run with --continue-from RUN_DIR "
                               "(docs/grinding.md); this run starts on a fresh workpiece",
                               c.source, key));
}

Continuation load_continuation(const fs::path& run_dir, setup::Case& next, int threads) {
  Continuation c;
  c.from = run_dir;
  const fs::path file = run_dir / io::final_state_file_name;
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    throw InputError(fmt::format("--continue-from {}: no {} (run the first pass with [output] final_state = true)",
                                 run_dir.string(), io::final_state_file_name));
  }
  c.state = io::read_checkpoint(file);
  const std::string first_source = (run_dir / "case.toml").string();
  check_tables(io::parse_case_text(c.state.case_text, first_source),
               io::parse_case_text(io::write_resolved_case(next), next.source), next.source, first_source);
  const fs::path summary_file = run_dir / "summary.json";
  const nlohmann::json summary = io::read_json(summary_file);
  resolve_groove_width(summary, summary_file, next);
  c.lateral_shift = next.continuation.lateral_shift();
  c.first_end_time = c.state.solver.time;
  if (summary.is_object() && summary.contains("case_hash") && summary["case_hash"].is_string()) {
    c.first_case_hash = summary["case_hash"].get<std::string>();
  }
  start_afresh(c.state);
  if (next.continuation.relax_time > 0.0) {
    c.relaxation = relax_block(c.state, next, threads);
    start_afresh(c.state);  // the pass's clock starts after the relaxation
  }
  if (next.continuation.drop_debris) c.debris = stop_debris(c.state.particles);
  return c;
}

}  // namespace scribesph::driver
