#include "study/study_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace scribesph::study {
namespace fs = std::filesystem;
namespace {

// "file:12: key: reason" (no line when the node has none).
[[noreturn]] void fail(const std::string& source, const toml::node* n, const std::string& key,
                       const std::string& reason) {
  if (n != nullptr && n->source().begin.line > 0) {
    throw InputError(fmt::format("{}:{}: {}: {}", source, n->source().begin.line, key, reason));
  }
  throw InputError(fmt::format("{}: {}: {}", source, key, reason));
}

std::size_t line_of(const toml::node& n) { return n.source().begin.line; }

using Entries = std::vector<std::pair<std::string, const toml::node*>>;

// toml++ keeps a table's keys sorted by name; the order of sweep axes and overrides is the file's.
void sort_by_position(Entries& entries) {
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    const toml::source_position pa = a.second->source().begin, pb = b.second->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
}

void flatten_into(const toml::table& t, const std::string& prefix, Entries& out) {
  for (auto&& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = v.as_table()) {
      flatten_into(*sub, key, out);
    } else {
      out.emplace_back(key, &v);
    }
  }
}

// Nested tables flattened to dotted case keys, in the file's order: [set] workpiece.spacing = ...
// and [set] "workpiece.spacing" = ... both give "workpiece.spacing".
void flatten(const toml::table& t, const std::string& prefix, Entries& out) {
  Entries entries;
  flatten_into(t, prefix, entries);
  sort_by_position(entries);
  out.insert(out.end(), entries.begin(), entries.end());
}

const toml::table* table_at(const std::string& source, const toml::table& parent, std::string_view key,
                            const std::string& name) {
  const toml::node* n = parent.get(key);
  if (n == nullptr) return nullptr;
  if (const toml::table* t = n->as_table()) return t;
  fail(source, n, name, "expected a table");
}

std::string text_at(const std::string& source, const toml::table& t, std::string_view key,
                    const std::string& name, const std::string& fallback) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return fallback;
  if (const auto* s = n->as_string()) return s->get();
  fail(source, n, name, "expected a string");
}

int positive_int_at(const std::string& source, const toml::table& t, std::string_view key,
                    const std::string& name, int fallback) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return fallback;
  const auto* i = n->as_integer();
  if (i == nullptr || i->get() < 1 || i->get() > 4096) fail(source, n, name, "expected a whole number >= 1");
  return static_cast<int>(i->get());
}

void allow_only(const std::string& source, const toml::table& t, const std::string& section,
                std::initializer_list<std::string_view> keys) {
  for (auto&& [k, v] : t) {
    if (std::find(keys.begin(), keys.end(), k.str()) != keys.end()) continue;
    std::string list;
    for (std::string_view allowed : keys) list += fmt::format("{}'{}'", list.empty() ? "" : ", ", allowed);
    fail(source, &v, section.empty() ? std::string(k.str()) : section + "." + std::string(k.str()),
         fmt::format("unknown key '{}'; expected one of {}", k.str(), list));
  }
}

// One axis of the product: a label and the overrides for each of its values.
struct Axis {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> set;     // per value: the --set arguments
  std::vector<std::vector<std::string>> values;  // per value: one label per key
  std::vector<std::string> labels;               // per value: used in variant names
  std::string short_name;                        // used in variant names
};

std::string last_component(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

const toml::array& values_array(const std::string& source, const toml::node& n, const std::string& key) {
  const toml::array* a = n.as_array();
  if (a == nullptr) fail(source, &n, key, "expected a list of values, e.g. [\"10 um\", \"15 um\"]");
  if (a->empty()) fail(source, &n, key, "the list of values is empty");
  return *a;
}

std::vector<Axis> read_axes(const std::string& source, const toml::table& root) {
  std::vector<Axis> axes;
  if (const toml::table* sweep = table_at(source, root, "sweep", "sweep")) {
    std::vector<std::pair<std::string, const toml::node*>> entries;
    flatten(*sweep, "", entries);
    for (const auto& [key, node] : entries) {
      const toml::array& a = values_array(source, *node, "sweep." + key);
      Axis axis;
      axis.keys = {key};
      axis.short_name = last_component(key);
      for (const toml::node& v : a) {
        axis.set.push_back({key + "=" + toml_text(v)});
        axis.values.push_back({value_label(v)});
        axis.labels.push_back(safe_name(value_label(v)));
      }
      axes.push_back(std::move(axis));
    }
  }
  if (const toml::node* linked = root.get("linked")) {
    const toml::array* list = linked->as_array();
    if (list == nullptr || !list->is_array_of_tables()) {
      fail(source, linked, "linked", "expected [[linked]] tables");
    }
    std::size_t index = 0;
    for (const toml::node& entry : *list) {
      const std::string name = fmt::format("linked[{}]", index++);
      const toml::table& t = *entry.as_table();
      Axis axis;
      const toml::array* labels = nullptr;
      std::vector<std::pair<std::string, const toml::node*>> entries;
      for (auto&& [k, v] : t) {
        if (k.str() == "labels") {
          labels = &values_array(source, v, name + ".labels");
          continue;
        }
        if (k.str() == "name") {
          if (!v.is_string()) fail(source, &v, name + ".name", "expected a string");
          axis.short_name = v.as_string()->get();
          continue;
        }
        if (const toml::table* sub = v.as_table()) {
          flatten(*sub, std::string(k.str()), entries);
        } else {
          entries.emplace_back(std::string(k.str()), &v);
        }
      }
      sort_by_position(entries);
      if (entries.empty()) fail(source, &entry, name, "no keys: give two or more case keys with lists of values");
      std::size_t count = 0;
      for (const auto& [key, node] : entries) {
        const toml::array& a = values_array(source, *node, name + "." + key);
        if (count == 0) count = a.size();
        if (a.size() != count) {
          fail(source, node, name + "." + key,
               fmt::format("has {} values, but the first key of this [[linked]] has {}; linked keys step "
                           "together and need lists of one length", a.size(), count));
        }
      }
      if (labels != nullptr && labels->size() != count) {
        fail(source, labels, name + ".labels", fmt::format("has {} labels for {} values", labels->size(), count));
      }
      for (const auto& [key, node] : entries) axis.keys.push_back(key);
      if (axis.short_name.empty()) axis.short_name = last_component(entries.front().first);
      for (std::size_t i = 0; i < count; ++i) {
        std::vector<std::string> set, values;
        for (const auto& [key, node] : entries) {
          const toml::node& v = *node->as_array()->get(i);
          set.push_back(key + "=" + toml_text(v));
          values.push_back(value_label(v));
        }
        axis.labels.push_back(labels ? safe_name(value_label(*labels->get(i))) : safe_name(values.front()));
        axis.set.push_back(std::move(set));
        axis.values.push_back(std::move(values));
      }
      axes.push_back(std::move(axis));
    }
  }
  return axes;
}

std::vector<std::string> read_set_table(const std::string& source, const toml::table& t) {
  std::vector<std::pair<std::string, const toml::node*>> entries;
  flatten(t, "", entries);
  std::vector<std::string> set;
  for (const auto& [key, node] : entries) set.push_back(key + "=" + toml_text(*node));
  (void)source;
  return set;
}

}  // namespace

std::string toml_text(const toml::node& value) {
  // Floats in their shortest round-trip form (0.1, not toml++'s 0.10000000000000001), kept a float.
  if (const auto* f = value.as_floating_point(); f != nullptr && std::isfinite(f->get())) {
    std::string text = fmt::format("{}", f->get());
    if (text.find_first_of(".eE") == std::string::npos) text += ".0";
    return text;
  }
  std::ostringstream out;
  value.visit([&](const auto& v) {
    if constexpr (toml::is_table<decltype(v)>) {
      out << toml::toml_formatter{v, toml::format_flags::none};
    } else if constexpr (toml::is_array<decltype(v)>) {
      out << toml::toml_formatter{v, toml::format_flags::none};
    } else {
      out << toml::toml_formatter{v, toml::format_flags::none};
    }
  });
  std::string s = out.str();
  // The formatter may end inline tables and arrays with a newline; --set reads one line.
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string value_label(const toml::node& value) {
  if (const auto* s = value.as_string()) return s->get();
  if (const auto* i = value.as_integer()) return fmt::format("{}", i->get());
  if (const auto* f = value.as_floating_point()) return fmt::format("{}", f->get());
  if (const auto* b = value.as_boolean()) return b->get() ? "true" : "false";
  return toml_text(value);
}

std::string safe_name(std::string_view text) {
  std::string out;
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '.' || c == '-' || c == '_') {
      out += c;
    } else if (c == ' ') {
      continue;  // "15 um" -> "15um"
    } else {
      out += '_';
    }
  }
  return out.empty() ? "_" : out;
}

Study read_study(const fs::path& file, const std::vector<std::string>& extra_set) {
  toml::table table;
  try {
    table = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", file.string(), where.line, where.column,
                                 e.description()));
  }
  fs::path folder = file.parent_path();
  return parse_study(table, file.string(), folder, extra_set);
}

namespace {

// study.columns: case keys to show beside the axes' keys (already in `columns`).
void read_columns(const std::string& source, const toml::table& st, std::vector<std::string>& columns) {
  const toml::node* extra = st.get("columns");
  if (extra == nullptr) return;
  const toml::array* a = extra->as_array();
  if (a == nullptr) fail(source, extra, "study.columns", "expected a list of case keys");
  for (const toml::node& k : *a) {
    if (!k.is_string()) fail(source, &k, "study.columns", "expected a list of case keys (strings)");
    const std::string key = k.as_string()->get();
    if (std::find(columns.begin(), columns.end(), key) == columns.end()) columns.push_back(key);
  }
}

// A variant before the axes cross it: an explicit [[variant]] or the unnamed variant of the base case.
struct Seed {
  std::string name;
  fs::path base;
  std::vector<std::string> set;
  std::size_t line = 0;
  std::string continue_from;  // an earlier seed's name, or empty
};

Seed read_variant(const std::string& source, const toml::node& entry, const std::string& key,
                  const fs::path& folder, const std::string& base_text) {
  const toml::table& t = *entry.as_table();
  allow_only(source, t, key, {"name", "base", "set", "continue_from"});
  Seed seed;
  seed.line = line_of(entry);
  const toml::node* name = t.get("name");
  if (name == nullptr || !name->is_string() || name->as_string()->get().empty()) {
    fail(source, name ? name : &entry, key + ".name", "missing; every [[variant]] needs a name");
  }
  seed.name = name->as_string()->get();
  if (safe_name(seed.name) != seed.name) {
    fail(source, name, key + ".name",
         fmt::format("'{}' is not usable as a folder name; use letters, digits, '.', '-', '_' (e.g. '{}')",
                     seed.name, safe_name(seed.name)));
  }
  const std::string b = text_at(source, t, "base", key + ".base", base_text);
  if (b.empty()) fail(source, &entry, key + ".base", "missing; give [study] base or a base for this variant");
  seed.base = folder / b;
  if (const toml::node* set = t.get("set")) {
    if (const toml::table* st2 = set->as_table()) {
      seed.set = read_set_table(source, *st2);
    } else {
      fail(source, set, key + ".set", "expected a table of case keys, e.g. set = { \"materials.matrix.FS\" = 0.3 }");
    }
  }
  seed.continue_from = text_at(source, t, "continue_from", key + ".continue_from", "");
  return seed;
}

// continue_from names a variant defined before this one (so that the study runs it first).
void check_continue_from(const std::string& source, const toml::array& list, const std::vector<Seed>& seeds) {
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const std::string& from = seeds[i].continue_from;
    if (from.empty()) continue;
    bool earlier = false;
    for (std::size_t j = 0; j < i; ++j) earlier = earlier || seeds[j].name == from;
    if (earlier) continue;
    bool later = false;
    for (std::size_t j = i; j < seeds.size(); ++j) later = later || seeds[j].name == from;
    fail(source, list[i].as_table()->get("continue_from"), fmt::format("variant[{}].continue_from", i),
         later ? fmt::format("'{}' is not defined before this variant; a variant continues one above it in the file",
                             from)
               : fmt::format("no [[variant]] is named '{}'", from));
  }
}

// The explicit variants, or one unnamed variant of the base case; their base files must exist.
std::vector<Seed> read_seeds(const std::string& source, const toml::table& root, const toml::table* head,
                             const fs::path& folder, const std::string& base_text) {
  std::vector<Seed> seeds;
  if (const toml::node* variants = root.get("variant")) {
    const toml::array* list = variants->as_array();
    if (list == nullptr || !list->is_array_of_tables()) fail(source, variants, "variant", "expected [[variant]] tables");
    std::size_t index = 0;
    for (const toml::node& entry : *list) {
      seeds.push_back(read_variant(source, entry, fmt::format("variant[{}]", index++), folder, base_text));
    }
    check_continue_from(source, *list, seeds);
  } else {
    if (base_text.empty()) fail(source, head, "study.base", "missing; name the base case file");
    seeds.push_back({"", folder / base_text, {}, head ? line_of(*head) : 0, ""});
  }
  for (const Seed& seed : seeds) {
    std::error_code ec;
    if (!fs::is_regular_file(seed.base, ec)) {
      throw InputError(fmt::format("{}:{}: base: the case file '{}' does not exist", source, seed.line,
                                   seed.base.string()));
    }
  }
  return seeds;
}

// The product: every seed crossed with every value of every axis (the last axis varies fastest).
// Each variant's --set: the common [set], the seed's, the axes' values, then `extra_set`.
std::vector<Variant> cross(const std::vector<Seed>& seeds, const std::vector<Axis>& axes,
                           const std::vector<std::string>& common, const std::vector<std::string>& extra_set) {
  std::vector<Variant> variants;
  std::size_t combinations = 1;
  for (const Axis& axis : axes) combinations *= axis.set.size();
  for (const Seed& seed : seeds) {
    for (std::size_t k = 0; k < combinations; ++k) {
      std::vector<std::size_t> index(axes.size(), 0);
      std::size_t rest = k;
      for (std::size_t a = axes.size(); a-- > 0;) {
        index[a] = rest % axes[a].set.size();
        rest /= axes[a].set.size();
      }
      Variant v;
      v.base = seed.base;
      v.line = seed.line;
      if (seeds.size() > 1) v.level.push_back(static_cast<std::size_t>(&seed - seeds.data()));
      v.set = common;
      v.set.insert(v.set.end(), seed.set.begin(), seed.set.end());
      std::string suffix;  // the axes' part of the name: a continued variant's source has the same
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const Axis& axis = axes[a];
        v.set.insert(v.set.end(), axis.set[index[a]].begin(), axis.set[index[a]].end());
        v.values.insert(v.values.end(), axis.values[index[a]].begin(), axis.values[index[a]].end());
        v.level.push_back(index[a]);
        suffix += fmt::format("_{}-{}", safe_name(axis.short_name), axis.labels[index[a]]);
      }
      v.set.insert(v.set.end(), extra_set.begin(), extra_set.end());
      const std::string name = seed.name.empty() && !suffix.empty() ? suffix.substr(1) : seed.name + suffix;
      v.name = name.empty() ? "base" : name;
      if (!seed.continue_from.empty()) v.continue_from = seed.continue_from + suffix;
      variants.push_back(std::move(v));
    }
  }
  return variants;
}

// The axes as the trends see them: the [[variant]] list (when it has two or more), then the axes.
std::vector<StudyAxis> study_axes(const std::vector<Seed>& seeds, const std::vector<Axis>& axes) {
  std::vector<StudyAxis> out;
  if (seeds.size() > 1) {
    StudyAxis v{"variant", {}};
    for (const Seed& s : seeds) v.labels.push_back(s.name);
    out.push_back(std::move(v));
  }
  for (const Axis& a : axes) {
    StudyAxis s{a.keys.front(), {}};
    for (const std::vector<std::string>& values : a.values) s.labels.push_back(values.front());
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<std::string> text_list_at(const std::string& source, const toml::table& t, std::string_view key,
                                      const std::string& name) {
  std::vector<std::string> out;
  const toml::node* n = t.get(key);
  if (n == nullptr) return out;
  const toml::array* a = n->as_array();
  if (a == nullptr) fail(source, n, name, "expected a list of strings");
  for (const toml::node& e : *a) {
    if (!e.is_string()) fail(source, &e, name, "expected a list of strings");
    out.push_back(e.as_string()->get());
  }
  return out;
}

constexpr std::array<std::string_view, 3> vary_names{"fiber_offset", "pore_seed", "jitter"};

// [ensemble]: realisations >= 2, vary from vary_names, a master seed, the jitter amplitude.
Ensemble read_ensemble(const std::string& source, const toml::table& e) {
  allow_only(source, e, "ensemble", {"realisations", "vary", "seed", "jitter"});
  Ensemble out;
  out.line = line_of(e);
  const toml::node* n = e.get("realisations");
  if (n == nullptr) fail(source, &e, "ensemble.realisations", "missing; give the number of realisations (>= 2)");
  const auto* count = n->as_integer();
  if (count == nullptr || count->get() < 2 || count->get() > 10000) {
    fail(source, n, "ensemble.realisations", "expected a whole number >= 2 (one realisation is no ensemble)");
  }
  out.realisations = static_cast<int>(count->get());
  const toml::node* vary = e.get("vary");
  if (vary == nullptr) fail(source, &e, "ensemble.vary", "missing; give a list of \"fiber_offset\", \"pore_seed\", \"jitter\"");
  for (const std::string& name : text_list_at(source, e, "vary", "ensemble.vary")) {
    const auto it = std::find(vary_names.begin(), vary_names.end(), name);
    if (it == vary_names.end()) {
      fail(source, vary, "ensemble.vary",
           fmt::format("unknown entry '{}'; expected \"fiber_offset\", \"pore_seed\" or \"jitter\"", name));
    }
    const auto what = static_cast<EnsembleVary>(it - vary_names.begin());
    if (std::find(out.vary.begin(), out.vary.end(), what) != out.vary.end()) {
      fail(source, vary, "ensemble.vary", fmt::format("'{}' is listed twice", name));
    }
    out.vary.push_back(what);
  }
  if (out.vary.empty()) fail(source, vary, "ensemble.vary", "the list is empty; the realisations would be one run");
  if (const toml::node* s = e.get("seed")) {
    const auto* i = s->as_integer();
    if (i == nullptr || i->get() < 0) fail(source, s, "ensemble.seed", "expected a whole number >= 0");
    out.seed = static_cast<unsigned long long>(i->get());
  }
  if (const toml::node* j = e.get("jitter")) {
    const std::optional<double> a = j->value<double>();
    if (!a || !(*a >= 0.0 && *a <= 0.3)) {
      fail(source, j, "ensemble.jitter", "expected a fraction of the spacing in [0, 0.3]");
    }
    out.jitter = *a;
  }
  return out;
}

TrendSettings read_trends(const std::string& source, const toml::table& t, const std::vector<StudyAxis>& axes) {
  allow_only(source, t, "trends", {"decreasing", "insensitive", "margin"});
  TrendSettings out;
  out.line = line_of(t);
  out.decreasing = text_list_at(source, t, "decreasing", "trends.decreasing");
  out.insensitive = text_list_at(source, t, "insensitive", "trends.insensitive");
  for (const auto* list : {&out.decreasing, &out.insensitive}) {
    for (const std::string& key : *list) {
      if (std::none_of(axes.begin(), axes.end(), [&](const StudyAxis& a) { return a.key == key; })) {
        std::string known;
        for (const StudyAxis& a : axes) known += fmt::format("{}'{}'", known.empty() ? "" : ", ", a.key);
        fail(source, t.get(list == &out.decreasing ? "decreasing" : "insensitive"),
             list == &out.decreasing ? "trends.decreasing" : "trends.insensitive",
             fmt::format("'{}' is not an axis of this study (axes: {})", key, known.empty() ? "none" : known));
      }
    }
  }
  if (const toml::node* m = t.get("margin")) {
    const std::optional<double> v = m->value<double>();
    if (!v || !(*v > 0.0 && *v < 1.0)) fail(source, m, "trends.margin", "expected a fraction in (0, 1), e.g. 0.1");
    out.margin = *v;
  }
  return out;
}

void require_distinct_names(const std::string& source, const std::vector<Variant>& variants) {
  for (std::size_t i = 0; i < variants.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (variants[i].name == variants[j].name) {
        throw InputError(fmt::format("{}:{}: variant: two variants are named '{}'; give [[linked]] labels or "
                                     "distinct [[variant]] names", source, variants[i].line, variants[i].name));
      }
    }
  }
}

}  // namespace

Study parse_study(const toml::table& root, const std::string& source, const fs::path& folder,
                  const std::vector<std::string>& extra_set) {
  allow_only(source, root, "",
             {"study", "set", "sweep", "linked", "variant", "ensemble", "trends", "calibration", "parameter"});
  Study s;
  s.source = source;
  const toml::table* head = table_at(source, root, "study", "study");
  static const toml::table empty;
  const toml::table& st = head ? *head : empty;
  allow_only(source, st, "study",
             {"name", "description", "base", "output", "jobs", "threads", "columns", "measured", "archive"});
  s.name = text_at(source, st, "name", "study.name", fs::path(source).stem().string());
  s.description = text_at(source, st, "description", "study.description", "");
  s.output = text_at(source, st, "output", "study.output", "results/" + safe_name(s.name));
  s.jobs = positive_int_at(source, st, "jobs", "study.jobs", 1);
  s.threads = positive_int_at(source, st, "threads", "study.threads", 1);
  const std::string base_text = text_at(source, st, "base", "study.base", "");
  if (const std::string a = text_at(source, st, "archive", "study.archive", ""); !a.empty()) s.archive = folder / a;
  if (const std::string m = text_at(source, st, "measured", "study.measured", ""); !m.empty()) {
    s.measured = folder / m;
    std::error_code ec;
    if (!fs::is_regular_file(s.measured, ec)) {
      fail(source, st.get("measured"), "study.measured", fmt::format("the file '{}' does not exist", s.measured.string()));
    }
  }

  std::vector<std::string> common;
  if (const toml::table* set = table_at(source, root, "set", "set")) common = read_set_table(source, *set);

  const std::vector<Axis> axes = read_axes(source, root);
  for (const Axis& a : axes) s.columns.insert(s.columns.end(), a.keys.begin(), a.keys.end());
  read_columns(source, st, s.columns);

  const std::vector<Seed> seeds = read_seeds(source, root, head, folder, base_text);
  s.variants = cross(seeds, axes, common, extra_set);
  require_distinct_names(source, s.variants);
  s.axes = study_axes(seeds, axes);
  if (const toml::table* e = table_at(source, root, "ensemble", "ensemble")) s.ensemble = read_ensemble(source, *e);
  if (const toml::table* t = table_at(source, root, "trends", "trends")) s.trends = read_trends(source, *t, s.axes);
  return s;
}

}  // namespace scribesph::study
