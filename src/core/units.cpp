#include "core/units.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fmt/format.h>

#include "core/error.hpp"

namespace scribesph::units {
namespace {

struct UnitEntry {
  std::string_view symbol;
  Dimension dimension;
  double to_si;
};

constexpr double pi = 3.14159265358979323846;

// Every unit accepted in case files and on the command line. Symbols are case-sensitive ("MPa" and
// "mPa" differ), except that both "um" and "µm" (and "us"/"µs") mean micro.
constexpr std::array unit_table{
    UnitEntry{"m", Dimension::length, 1.0},        UnitEntry{"mm", Dimension::length, 1e-3},
    UnitEntry{"um", Dimension::length, 1e-6},      UnitEntry{"µm", Dimension::length, 1e-6},
    UnitEntry{"nm", Dimension::length, 1e-9},      UnitEntry{"cm", Dimension::length, 1e-2},
    UnitEntry{"s", Dimension::time, 1.0},          UnitEntry{"ms", Dimension::time, 1e-3},
    UnitEntry{"us", Dimension::time, 1e-6},        UnitEntry{"µs", Dimension::time, 1e-6},
    UnitEntry{"ns", Dimension::time, 1e-9},        UnitEntry{"min", Dimension::time, 60.0},
    UnitEntry{"m/s", Dimension::speed, 1.0},       UnitEntry{"mm/s", Dimension::speed, 1e-3},
    UnitEntry{"m/min", Dimension::speed, 1.0 / 60.0}, UnitEntry{"mm/min", Dimension::speed, 1e-3 / 60.0},
    UnitEntry{"um/s", Dimension::speed, 1e-6},     UnitEntry{"km/s", Dimension::speed, 1e3},
    UnitEntry{"Pa", Dimension::pressure, 1.0},     UnitEntry{"kPa", Dimension::pressure, 1e3},
    UnitEntry{"MPa", Dimension::pressure, 1e6},    UnitEntry{"GPa", Dimension::pressure, 1e9},
    UnitEntry{"kg/m^3", Dimension::density, 1.0},  UnitEntry{"kg/m3", Dimension::density, 1.0},
    UnitEntry{"g/cm^3", Dimension::density, 1e3},  UnitEntry{"g/cm3", Dimension::density, 1e3},
    UnitEntry{"1/s", Dimension::rate, 1.0},        UnitEntry{"/s", Dimension::rate, 1.0},
    UnitEntry{"Hz", Dimension::frequency, 1.0},    UnitEntry{"kHz", Dimension::frequency, 1e3},
    UnitEntry{"MHz", Dimension::frequency, 1e6},   UnitEntry{"GHz", Dimension::frequency, 1e9},
    UnitEntry{"rad", Dimension::angle, 1.0},       UnitEntry{"deg", Dimension::angle, pi / 180.0},
    UnitEntry{"J", Dimension::energy, 1.0},        UnitEntry{"uJ", Dimension::energy, 1e-6},
    UnitEntry{"nJ", Dimension::energy, 1e-9},      UnitEntry{"N", Dimension::force, 1.0},
    UnitEntry{"mN", Dimension::force, 1e-3},       UnitEntry{"uN", Dimension::force, 1e-6},
};

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string_view name(Dimension d) {
  switch (d) {
    case Dimension::dimensionless: return "dimensionless";
    case Dimension::length: return "length";
    case Dimension::time: return "time";
    case Dimension::speed: return "speed";
    case Dimension::pressure: return "pressure";
    case Dimension::density: return "density";
    case Dimension::rate: return "rate";
    case Dimension::frequency: return "frequency";
    case Dimension::angle: return "angle";
    case Dimension::energy: return "energy";
    case Dimension::force: return "force";
  }
  return "?";
}

std::string_view si_unit(Dimension d) {
  switch (d) {
    case Dimension::dimensionless: return "";
    case Dimension::length: return "m";
    case Dimension::time: return "s";
    case Dimension::speed: return "m/s";
    case Dimension::pressure: return "Pa";
    case Dimension::density: return "kg/m^3";
    case Dimension::rate: return "1/s";
    case Dimension::frequency: return "Hz";
    case Dimension::angle: return "rad";
    case Dimension::energy: return "J";
    case Dimension::force: return "N";
  }
  return "";
}

double parse_number(std::string_view text, std::string_view key) {
  const std::string_view t = trim(text);
  double value = 0.0;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (!t.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (t.empty() || ec != std::errc{} || ptr != last || !std::isfinite(value)) {
    throw InputError(fmt::format("{}: '{}' is not a number", key, text));
  }
  return value;
}

double parse(std::string_view text, Dimension dimension, std::string_view key) {
  const std::string_view t = trim(text);
  // Split the longest numeric prefix from the unit.
  double value = 0.0;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (t.empty() || ec != std::errc{} || !std::isfinite(value)) {
    throw InputError(fmt::format("{}: '{}' is not a number with a unit (expected a {} such as '{}')",
                                 key, text, name(dimension),
                                 dimension == Dimension::dimensionless ? "0.5" : fmt::format("1 {}", si_unit(dimension))));
  }
  const std::string_view unit = trim(std::string_view(ptr, static_cast<std::size_t>(last - ptr)));
  if (unit.empty()) return value;  // plain SI number
  for (const UnitEntry& u : unit_table) {
    if (u.symbol != unit) continue;
    if (u.dimension != dimension) {
      throw InputError(fmt::format("{}: '{}' is a {}, but a {} is expected (in {})", key, text,
                                   name(u.dimension), name(dimension),
                                   dimension == Dimension::dimensionless ? "no unit" : si_unit(dimension)));
    }
    // Sub-unit factors (1e-6, 1/60) are applied as divisions by their exact integer inverse, so that
    // "40 um" is the double nearest to 4e-5 rather than 40 * 1e-6 = 3.9999999999999996e-05.
    const double inverse = std::round(1.0 / u.to_si);
    if (u.to_si < 1.0 && std::fabs(inverse * u.to_si - 1.0) < 1e-15) return value / inverse;
    return value * u.to_si;
  }
  throw InputError(fmt::format("{}: unknown unit '{}' in '{}' (expected a {}{}{})", key, unit, text,
                               name(dimension), dimension == Dimension::dimensionless ? "" : ", e.g. ",
                               si_unit(dimension)));
}

}  // namespace scribesph::units
