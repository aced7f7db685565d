#include "driver/continuation.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include "core/error.hpp"
#include "io/case_reader.hpp"

namespace scribesph::driver {
namespace fs = std::filesystem;
namespace {

// The tables a continued pass may change (its grains: [tool] or [[tools]]).
bool may_change(std::string_view top) {
  return top == "tool" || top == "tools" || top == "run" || top == "output";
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

}  // namespace

Continuation load_continuation(const fs::path& run_dir, const setup::Case& next) {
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
  const toml::table first = io::parse_case_text(c.state.case_text, first_source);
  const toml::table here = io::parse_case_text(io::write_resolved_case(next), next.source);
  std::string first_value, here_value;
  if (const std::optional<std::string> key = first_difference(first, here, "", first_value, here_value)) {
    throw InputError(fmt::format("{}: {}: {} here, {} in the run it continues ({}); a continued pass changes only "
                                 "[tool], [run] and [output]",
                                 next.source, *key, here_value, first_value, first_source));
  }
  start_afresh(c.state);
  return c;
}

}  // namespace scribesph::driver
