#pragma once
// Physical quantities given as text: "1 um", "170 GPa", "20 m/s", or a plain number in SI.
// Inside the program everything is SI; units exist only at the boundary (case files, command line).
#include <string>
#include <string_view>

namespace scribesph::units {

enum class Dimension {
  dimensionless,
  length,     // m
  time,       // s
  speed,      // m/s
  pressure,   // Pa (also moduli and strengths)
  density,    // kg/m^3
  rate,       // 1/s (strain rate)
  frequency,  // Hz
  angle,      // rad
  energy,     // J
  force,      // N
};

std::string_view name(Dimension d);
// The SI unit written in messages and in resolved case files, e.g. "m/s".
std::string_view si_unit(Dimension d);

// Parses "<number> [unit]" into SI. A bare number is SI. Throws InputError naming `key` and the text
// when the number is malformed, the unit unknown, or the unit of another dimension.
double parse(std::string_view text, Dimension dimension, std::string_view key);

// Parses a number with no unit; `key` names it in the error.
double parse_number(std::string_view text, std::string_view key);

}  // namespace scribesph::units
