#pragma once
// Inside the case reader: where a value came from (Context), one table of the case file with the
// keys its schema allows (Section), the conversions of single TOML nodes, and the words of the
// messages. Every conversion and range check of a key goes through its schema::KeySpec, so the
// name, dimension and range in a message are the schema's.
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "core/units.hpp"
#include "core/vec3.hpp"
#include "io/case_schema.hpp"

namespace scribesph::io::detail {

using units::Dimension;
using schema::KeySpec;

inline constexpr double pi = 3.14159265358979323846;
// Source paths of values that came from --set start with this, so messages can say so.
inline constexpr std::string_view set_marker = "--set ";

// ---- Words for messages ------------------------------------------------------------------------
std::string quoted_list(std::span<const std::string_view> words);
// "did you mean 'spacing'?" when a candidate is close, else the list of valid words.
std::string suggestion(std::string_view word, std::span<const std::string_view> candidates);
std::string_view type_name(const toml::node& n);
// A value with its SI unit: "-2e-06 m".
std::string with_unit(double value, Dimension d);
std::string vec_text(const Vec3& v, Dimension d);
std::string element_key(const std::string& key, std::size_t i);

// ---- TOML text ---------------------------------------------------------------------------------
bool is_bare_key_char(char c);
std::string toml_basic_string(std::string_view s);

// A unit vector along v; a vector that is already of unit length (to rounding) is kept bit for bit,
// so that a resolved case read again gives the same numbers.
Vec3 unit_vector(const Vec3& v);

// ---- Where a value came from -------------------------------------------------------------------
class Context {
 public:
  explicit Context(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }
  // "case.toml:12", "case.toml: --set tool.speed=20 GPa", or "case.toml" when the node has no line.
  std::string where(const toml::node& n) const;
  [[noreturn]] void fail(const toml::node& n, std::string_view key, std::string_view reason) const;
  [[noreturn]] void fail_here(std::string_view key, std::string_view reason) const;

 private:
  std::string source_;
};

// ---- Conversions of single nodes -----------------------------------------------------------------
// A quantity: a number in SI, or a string with a unit parsed by core/units.
double to_quantity(const Context& ctx, const toml::node& n, const std::string& key, Dimension d);
std::string to_text(const Context& ctx, const toml::node& n, const std::string& key);
const toml::array& to_array(const Context& ctx, const toml::node& n, const std::string& key, std::string_view what);
Vec3 to_vec3(const Context& ctx, const toml::node& n, const std::string& key, Dimension d);

// ---- A table of the case file ------------------------------------------------------------------
class Section {
 public:
  Section(const Context& ctx, const toml::table& table, std::string path)
      : ctx_(&ctx), table_(&table), path_(std::move(path)) {}

  const Context& ctx() const { return *ctx_; }
  const toml::table& table() const { return *table_; }
  const std::string& path() const { return path_; }
  std::string key(std::string_view k) const { return path_.empty() ? std::string(k) : path_ + "." + std::string(k); }
  const toml::node* find(std::string_view k) const { return table_->get(k); }
  bool has(std::string_view k) const { return find(k) != nullptr; }
  bool has(const KeySpec& k) const { return has(k.name); }

  // At the key's value if it is there, else at the table (a missing key).
  [[noreturn]] void fail(std::string_view k, std::string_view reason) const;
  [[noreturn]] void fail(const KeySpec& k, std::string_view reason) const { fail(k.name, reason); }
  [[noreturn]] void fail_element(std::string_view k, std::size_t i, std::string_view reason) const;

  // Rejects the first key not in the schema's lists, suggesting the closest one, or the section
  // a key of that name belongs to.
  void allow_only(std::initializer_list<std::span<const KeySpec* const>> allowed) const;
  void allow_top_level() const;

  // The key's value converted in its dimension and checked against its range; nullopt when absent.
  std::optional<double> quantity(const KeySpec& k) const;
  // The value, or `fallback` when absent; the result is range-checked either way.
  double quantity_or(const KeySpec& k, double fallback) const;
  // A TOML integer (not a float, not a string), range-checked; nullopt when absent.
  std::optional<long long> integer(const KeySpec& k) const;
  std::optional<std::string> text(const KeySpec& k) const { return text(k.name); }
  std::optional<std::string> text(std::string_view k) const;
  std::optional<Vec3> vec3(const KeySpec& k) const;
  // true or false (a TOML boolean, not a string).
  std::optional<bool> boolean(const KeySpec& k) const;
  std::optional<Section> subsection(std::string_view k) const;
  std::optional<Section> subsection(const KeySpec& k) const { return subsection(k.name); }
  // A string naming one of the key's choices; returns its index.
  std::optional<std::size_t> choice(const KeySpec& k) const;

  // The range checks of a KeySpec's Range, failing at the key with the value in SI.
  void check(const KeySpec& k, double v) const;

 private:
  const Context* ctx_;
  const toml::table* table_;
  std::string path_;
};

// ---- The workpiece block, for geometry checks ----------------------------------------------------
struct Box {
  Vec3 lo, hi;
  bool contains(const Vec3& p, double tolerance) const;
  bool strictly_inside(const Vec3& p, double margin) const;
  // Whether the ray p + t d, t >= 0, meets the box (slab test).
  bool ray_hits(const Vec3& p, const Vec3& d) const;
  std::string text() const;
};

}  // namespace scribesph::io::detail
