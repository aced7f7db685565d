#pragma once
// What a key of an input file is, as data: its type, dimension, range or choices, whether it is
// required, its default as a user would write it, and one line of help. The case file's schema
// (io/case_schema.hpp) is made of these; they live here, at the bottom of the layers, so that a part
// of the model that owns keys of its own (a grain shape, geometry/grain_shape.hpp) can declare them
// next to its code.
#include <span>
#include <string_view>

#include "core/units.hpp"

namespace scribesph::schema {

using units::Dimension;

enum class ValueKind {
  quantity,  // a number in SI or a string with a unit
  number,    // a plain number (dimensionless)
  integer,
  text,            // a string
  vector,          // [x, y, z], each a quantity of the key's dimension
  text_list,       // an array of strings
  point_list,      // an array of vectors
  pair,            // an array of 2 quantities
  angles,          // an array of 3 angles
  text_or_vector,  // a word or an axis [x, y, z]
  table,           // a sub-table (its own section)
  table_list,      // an array of sub-tables (its own section)
  any,             // anything (the free parameters of a material)
  boolean,         // true or false
};

enum class Bound { none, positive, non_negative, interval };

struct Range {
  Bound bound = Bound::none;
  double lo = 0.0, hi = 0.0;
  bool lo_open = false, hi_open = false;
  std::string_view hint{};  // appended to an interval's message: " (a volume fraction, not a percentage)"
};

inline constexpr Range positive{Bound::positive};
inline constexpr Range non_negative{Bound::non_negative};
constexpr Range interval(double lo, double hi, bool lo_open, bool hi_open, std::string_view hint = {}) {
  return {Bound::interval, lo, hi, lo_open, hi_open, hint};
}

struct KeySpec {
  std::string_view name;
  ValueKind kind = ValueKind::quantity;
  Dimension dimension = Dimension::dimensionless;
  Range range{};
  std::span<const std::string_view> choices{};
  std::string_view choice_noun{};  // in "unknown <noun> 'x'": "kernel", "failure mode"
  bool required = false;
  std::string_view default_text{};  // the page's default column: `"1 um"`, 0.55, none
  std::string_view range_text{};    // the page's range column where words are needed; else derived
  std::string_view help{};          // the page's meaning column
};

}  // namespace scribesph::schema
