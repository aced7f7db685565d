#pragma once
// How far a mistyped name is from a valid one, for "did you mean ...?" suggestions in error messages.
#include <cstddef>
#include <string_view>

namespace scribesph {

// Levenshtein distance, case-insensitive (ASCII).
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace scribesph
