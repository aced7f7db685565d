#include "io/case_section.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <vector>

#include "core/edit_distance.hpp"
#include "core/error.hpp"

namespace scribesph::io::detail {
namespace {

// An example value of a dimension for messages: "\"1 um\"".
std::string example(Dimension d) {
  switch (d) {
    case Dimension::length: return "\"1 um\"";
    case Dimension::time: return "\"3 us\"";
    case Dimension::speed: return "\"20 m/s\"";
    case Dimension::pressure: return "\"170 GPa\"";
    case Dimension::density: return "\"3163 kg/m^3\"";
    case Dimension::rate: return "\"1 1/s\"";
    case Dimension::frequency: return "\"100 MHz\"";
    case Dimension::angle: return "\"5 deg\"";
    case Dimension::energy: return "\"1 J\"";
    case Dimension::force: return "\"1 N\"";
    case Dimension::dimensionless: break;
  }
  return "0.5";
}

// `hint`, or "'name' is a key of [section]; " before it when the name is a key of another section
// than `path` (a key in the wrong table); a material takes any key, so it is never the answer.
std::string with_section_hint(std::string_view name, std::string_view path, std::string hint) {
  if (hint.starts_with("did you mean")) return hint;
  for (const schema::SectionSpec& s : schema::sections) {
    if (s.path == path || s.path == schema::materials_path) continue;
    const bool found =
        std::any_of(s.keys.begin(), s.keys.end(), [&](const KeySpec* k) { return k->name == name; });
    if (found) return fmt::format("'{}' is a key of [{}]; {}", name, s.path, hint);
  }
  return hint;
}

}  // namespace

// ---- Words for messages ------------------------------------------------------------------------

std::string quoted_list(std::span<const std::string_view> words) {
  std::string out;
  for (std::string_view w : words) out += fmt::format("{}'{}'", out.empty() ? "" : ", ", w);
  return out;
}

std::string suggestion(std::string_view word, std::span<const std::string_view> candidates) {
  std::string_view best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (std::string_view c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) best_distance = d, best = c;
  }
  const std::size_t tolerance = std::max<std::size_t>(2, word.size() / 3);
  if (!best.empty() && best_distance <= tolerance) return fmt::format("did you mean '{}'?", best);
  return fmt::format("expected one of {}", quoted_list(candidates));
}

std::string_view type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

std::string with_unit(double value, Dimension d) {
  const std::string_view unit = units::si_unit(d);
  return unit.empty() ? fmt::format("{:.6g}", value) : fmt::format("{:.6g} {}", value, unit);
}

std::string vec_text(const Vec3& v, Dimension d) {
  const std::string_view unit = units::si_unit(d);
  return fmt::format("[{:.6g}, {:.6g}, {:.6g}]{}{}", v.x, v.y, v.z, unit.empty() ? "" : " ", unit);
}

std::string element_key(const std::string& key, std::size_t i) { return fmt::format("{}[{}]", key, i); }

// ---- TOML text ---------------------------------------------------------------------------------

bool is_bare_key_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
}

std::string toml_basic_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          out += fmt::format("\\u{:04X}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

Vec3 unit_vector(const Vec3& v) {
  const double n2 = norm2(v);
  if (std::abs(n2 - 1.0) <= 8.0 * std::numeric_limits<double>::epsilon()) return v;
  return v / std::sqrt(n2);
}

// ---- Context -----------------------------------------------------------------------------------

std::string Context::where(const toml::node& n) const {
  const toml::source_region& region = n.source();
  if (region.path && region.path->starts_with(set_marker)) return fmt::format("{}: {}", source_, *region.path);
  if (region.begin.line > 0) return fmt::format("{}:{}", source_, region.begin.line);
  return source_;
}

void Context::fail(const toml::node& n, std::string_view key, std::string_view reason) const {
  throw InputError(fmt::format("{}: {}: {}", where(n), key, reason));
}

void Context::fail_here(std::string_view key, std::string_view reason) const {
  throw InputError(fmt::format("{}: {}: {}", source_, key, reason));
}

// ---- Conversions -------------------------------------------------------------------------------

double to_quantity(const Context& ctx, const toml::node& n, const std::string& key, Dimension d) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) {
    if (!std::isfinite(f->get())) ctx.fail(n, key, fmt::format("must be finite, got {}", f->get()));
    return f->get();
  }
  if (const auto* s = n.as_string()) {
    try {
      return units::parse(s->get(), d, key);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", ctx.where(n), e.what()));
    }
  }
  if (d == Dimension::dimensionless) ctx.fail(n, key, fmt::format("expected a number, got {}", type_name(n)));
  ctx.fail(n, key,
           fmt::format("expected a {} (a number in {} or a string with a unit such as {}), got {}", units::name(d),
                       units::si_unit(d), example(d), type_name(n)));
}

std::string to_text(const Context& ctx, const toml::node& n, const std::string& key) {
  if (const auto* s = n.as_string()) return s->get();
  ctx.fail(n, key, fmt::format("expected a string, got {}", type_name(n)));
}

const toml::array& to_array(const Context& ctx, const toml::node& n, const std::string& key, std::string_view what) {
  if (const auto* a = n.as_array()) return *a;
  ctx.fail(n, key, fmt::format("expected {}, got {}", what, type_name(n)));
}

Vec3 to_vec3(const Context& ctx, const toml::node& n, const std::string& key, Dimension d) {
  const std::string what = d == Dimension::dimensionless
                               ? std::string("an array of 3 numbers [x, y, z]")
                               : fmt::format("an array of 3 {} values [x, y, z]", units::name(d));
  const toml::array& a = to_array(ctx, n, key, what);
  if (a.size() != 3) ctx.fail(n, key, fmt::format("expected 3 values [x, y, z], got {}", a.size()));
  Vec3 v;
  for (std::size_t i = 0; i < 3; ++i) v[static_cast<int>(i)] = to_quantity(ctx, a[i], element_key(key, i), d);
  return v;
}

// ---- Section -----------------------------------------------------------------------------------

void Section::fail(std::string_view k, std::string_view reason) const {
  const toml::node* n = find(k);
  if (n != nullptr) ctx_->fail(*n, key(k), reason);
  if (path_.empty()) ctx_->fail_here(key(k), reason);  // the root has no useful line
  ctx_->fail(*table_, key(k), reason);
}

void Section::fail_element(std::string_view k, std::size_t i, std::string_view reason) const {
  const toml::array* a = find(k)->as_array();
  ctx_->fail(*a->get(i), element_key(key(k), i), reason);
}

void Section::allow_only(std::initializer_list<std::span<const KeySpec* const>> allowed) const {
  std::vector<std::string_view> valid;
  for (auto span : allowed) {
    for (const KeySpec* k : span) valid.push_back(k->name);
  }
  for (auto&& [k, node] : *table_) {
    const std::string_view name = k.str();
    if (std::find(valid.begin(), valid.end(), name) != valid.end()) continue;
    const std::string hint = with_section_hint(name, path_, suggestion(name, valid));
    ctx_->fail(node, key(name), fmt::format("unknown key '{}'; {}", name, hint));
  }
}

void Section::allow_top_level() const {
  const std::span<const std::string_view> valid = schema::top_level;
  for (auto&& [k, node] : *table_) {
    const std::string_view name = k.str();
    if (std::find(valid.begin(), valid.end(), name) != valid.end()) continue;
    const std::string reason = node.is_table() ? fmt::format("unknown section [{}]", name)
                                               : fmt::format("unknown top-level key '{}'", name);
    const std::string hint = with_section_hint(name, path_, suggestion(name, valid));
    ctx_->fail(node, key(name), fmt::format("{}; {}", reason, hint));
  }
}

void Section::check(const KeySpec& k, double v) const {
  const schema::Range& r = k.range;
  switch (r.bound) {
    case schema::Bound::none: return;
    case schema::Bound::positive:
      if (!(v > 0.0)) fail(k, fmt::format("must be greater than zero, got {}", with_unit(v, k.dimension)));
      return;
    case schema::Bound::non_negative:
      if (!(v >= 0.0)) fail(k, fmt::format("must not be negative, got {}", with_unit(v, k.dimension)));
      return;
    case schema::Bound::interval: {
      const bool ok = (r.lo_open ? v > r.lo : v >= r.lo) && (r.hi_open ? v < r.hi : v <= r.hi);
      if (!ok) {
        fail(k, fmt::format("must be in {}{:.6g}, {:.6g}{}{}, got {:.6g}", r.lo_open ? "(" : "[", r.lo, r.hi,
                            r.hi_open ? ")" : "]", r.hint, v));
      }
      return;
    }
  }
}

std::optional<double> Section::quantity(const KeySpec& k) const {
  const toml::node* n = find(k.name);
  if (n == nullptr) return std::nullopt;
  const double v = to_quantity(*ctx_, *n, key(k.name), k.dimension);
  check(k, v);
  return v;
}

double Section::quantity_or(const KeySpec& k, double fallback) const {
  const toml::node* n = find(k.name);
  const double v = n == nullptr ? fallback : to_quantity(*ctx_, *n, key(k.name), k.dimension);
  check(k, v);
  return v;
}

std::optional<long long> Section::integer(const KeySpec& k) const {
  const toml::node* n = find(k.name);
  if (n == nullptr) return std::nullopt;
  const auto* i = n->as_integer();
  if (i == nullptr) ctx_->fail(*n, key(k.name), fmt::format("expected an integer, got {}", type_name(*n)));
  check(k, static_cast<double>(i->get()));
  return i->get();
}

std::optional<std::string> Section::text(std::string_view k) const {
  const toml::node* n = find(k);
  if (n == nullptr) return std::nullopt;
  return to_text(*ctx_, *n, key(k));
}

std::optional<bool> Section::boolean(const KeySpec& k) const {
  const toml::node* n = find(k.name);
  if (n == nullptr) return std::nullopt;
  if (const auto* b = n->as_boolean()) return b->get();
  ctx_->fail(*n, key(k.name), fmt::format("expected true or false, got {}", type_name(*n)));
}

std::optional<Vec3> Section::vec3(const KeySpec& k) const {
  const toml::node* n = find(k.name);
  if (n == nullptr) return std::nullopt;
  return to_vec3(*ctx_, *n, key(k.name), k.dimension);
}

std::optional<Section> Section::subsection(std::string_view k) const {
  const toml::node* n = find(k);
  if (n == nullptr) return std::nullopt;
  const toml::table* t = n->as_table();
  if (t == nullptr) ctx_->fail(*n, key(k), fmt::format("expected a table [{}], got {}", key(k), type_name(*n)));
  return Section(*ctx_, *t, key(k));
}

std::optional<std::size_t> Section::choice(const KeySpec& k) const {
  const std::optional<std::string> t = text(k.name);
  if (!t) return std::nullopt;
  for (std::size_t i = 0; i < k.choices.size(); ++i) {
    if (k.choices[i] == *t) return i;
  }
  fail(k, fmt::format("unknown {} '{}'; {}", k.choice_noun, *t, suggestion(*t, k.choices)));
}

// ---- Box ---------------------------------------------------------------------------------------

bool Box::contains(const Vec3& p, double tolerance) const {
  for (int i = 0; i < 3; ++i) {
    if (p[i] < lo[i] - tolerance || p[i] > hi[i] + tolerance) return false;
  }
  return true;
}

bool Box::strictly_inside(const Vec3& p, double margin) const {
  for (int i = 0; i < 3; ++i) {
    if (p[i] <= lo[i] + margin || p[i] >= hi[i] - margin) return false;
  }
  return true;
}

bool Box::ray_hits(const Vec3& p, const Vec3& d) const {
  double t_enter = 0.0, t_leave = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (p[i] < lo[i] || p[i] > hi[i]) return false;
      continue;
    }
    double t0 = (lo[i] - p[i]) / d[i], t1 = (hi[i] - p[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_leave = std::min(t_leave, t1);
  }
  return t_enter <= t_leave;
}

std::string Box::text() const {
  return fmt::format("x in [{:.6g}, {:.6g}], y in [{:.6g}, {:.6g}], z in [{:.6g}, {:.6g}] m", lo.x, hi.x, lo.y, hi.y,
                     lo.z, hi.z);
}

}  // namespace scribesph::io::detail
