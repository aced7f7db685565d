// --set section.key=value: the command line's overrides of a case, applied to the parsed TOML before
// it is read, so that a value set this way is checked like one in the file (its messages name the
// --set argument instead of a line).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "io/case_reader.hpp"
#include "io/case_section.hpp"

namespace scribesph::io {
namespace {

using detail::is_bare_key_char;
using detail::set_marker;
using detail::toml_basic_string;
using detail::type_name;

struct PathPart {
  std::string key;
  std::vector<std::size_t> indices;  // "[i]" after the key
};


std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())) != 0) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())) != 0) s.remove_suffix(1);
  return s;
}

// One --set argument, for messages: "case.toml: --set tool.speed=20 GPa: <reason>".
struct SetArgument {
  std::string_view source;
  const std::string& text;
  [[noreturn]] void fail(std::string_view reason) const {
    throw InputError(fmt::format("{}: --set {}: {}", source, text, reason));
  }
};

// "workpiece.velocity_region[0].velocity" -> {workpiece}, {velocity_region, [0]}, {velocity}.
std::vector<PathPart> parse_set_path(std::string_view path, const SetArgument& arg) {
  std::vector<PathPart> parts;
  std::size_t i = 0;
  while (true) {
    PathPart part;
    while (i < path.size() && is_bare_key_char(path[i])) part.key += path[i++];
    if (part.key.empty()) {
      arg.fail(fmt::format("'{}' is not a dotted key path such as tool.speed", path));
    }
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string_view::npos) arg.fail(fmt::format("unclosed '[' in '{}'", path));
      const std::string_view digits = path.substr(i + 1, close - i - 1);
      const bool all_digits = !digits.empty() && digits.size() < 10 &&
                              std::all_of(digits.begin(), digits.end(), [](char c) {
                                return std::isdigit(static_cast<unsigned char>(c)) != 0;
                              });
      if (!all_digits) arg.fail(fmt::format("'[{}]' in '{}' is not an array index", digits, path));
      std::size_t index = 0;
      for (char c : digits) index = index * 10 + static_cast<std::size_t>(c - '0');
      part.indices.push_back(index);
      i = close + 1;
    }
    parts.push_back(std::move(part));
    if (i == path.size()) break;
    if (path[i] != '.') arg.fail(fmt::format("unexpected '{}' in '{}'", path[i], path));
    ++i;
  }
  return parts;
}


// The value of --set as a one-entry table {v = ...}, its nodes tagged with the --set argument.
toml::table parse_set_value(std::string_view value, const std::string& tag) {
  try {
    toml::table t = toml::parse(fmt::format("v = {}", value), std::string_view(tag));
    if (t.size() == 1 && t.contains("v")) return t;
  } catch (const toml::parse_error&) {
    // Not a TOML value: taken as a string below.
  }
  return toml::parse(fmt::format("v = {}", toml_basic_string(value)), std::string_view(tag));
}

void assign(toml::table& parent, const std::string& key, toml::node& value) {
  value.visit([&](auto& concrete) { parent.insert_or_assign(key, std::move(concrete)); });
}
void assign(toml::array& parent, std::size_t index, toml::node& value) {
  value.visit([&](auto& concrete) {
    parent.replace(parent.cbegin() + static_cast<std::ptrdiff_t>(index), std::move(concrete));
  });
}

void apply_override(toml::table& root, const std::string& text, std::string_view source) {
  const SetArgument arg{source, text};
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) arg.fail("expected section.key=value, e.g. tool.speed=\"40 m/s\"");
  const std::string_view path = trim(std::string_view(text).substr(0, eq));
  const std::string_view value_text = trim(std::string_view(text).substr(eq + 1));
  if (value_text.empty()) arg.fail("no value after '='");
  const std::vector<PathPart> parts = parse_set_path(path, arg);
  toml::table parsed = parse_set_value(value_text, std::string(set_marker) + text);
  toml::node& value = *parsed.get("v");

  toml::node* current = &root;
  std::string walked;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const PathPart& part = parts[p];
    toml::table* table = current->as_table();
    if (table == nullptr) arg.fail(fmt::format("'{}' is {}, not a table", walked, type_name(*current)));
    walked += (walked.empty() ? "" : ".") + part.key;
    const bool last_part = p + 1 == parts.size();
    if (last_part && part.indices.empty()) {
      assign(*table, part.key, value);
      return;
    }
    toml::node* next = table->get(part.key);
    if (next == nullptr) {
      if (!part.indices.empty()) arg.fail(fmt::format("'{}' does not exist, so it has no elements", walked));
      table->insert(part.key, toml::table{});
      next = table->get(part.key);
    }
    for (std::size_t k = 0; k < part.indices.size(); ++k) {
      toml::array* array = next->as_array();
      if (array == nullptr) arg.fail(fmt::format("'{}' is {}, not an array", walked, type_name(*next)));
      const std::size_t index = part.indices[k];
      if (index >= array->size()) {
        arg.fail(fmt::format("'{}' has {} element(s); index {} is out of range", walked, array->size(),
                         index));
      }
      walked += fmt::format("[{}]", index);
      if (last_part && k + 1 == part.indices.size()) {
        assign(*array, index, value);
        return;
      }
      next = array->get(index);
    }
    current = next;
  }
}

}  // namespace

void apply_overrides(toml::table& table, const std::vector<std::string>& set_args,
                     std::string_view source) {
  for (const std::string& arg : set_args) apply_override(table, arg, source);
}

}  // namespace scribesph::io
