#pragma once
// A verification problem (src/verify/problems.hpp) inside a GoogleTest test: every check it returns
// must pass, and each is printed as `scribesph verify` would show it.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "verify/report.hpp"

namespace scribesph::testing {

inline std::string describe(const verify::Check& c) {
  std::string s = fmt::format("{}: measured {}, expected {}", c.quantity, verify::format_measured(c),
                              verify::format_expected(c));
  if (c.comparison == verify::Comparison::within) s += fmt::format(" {}", verify::format_tolerance(c));
  if (!c.unit.empty()) s += fmt::format(" {}", c.unit);
  if (!c.note.empty()) s += fmt::format(" ({})", c.note);
  return s;
}

inline void expect_all_pass(const std::vector<verify::Check>& checks) {
  ASSERT_FALSE(checks.empty());
  for (const verify::Check& c : checks) {
    std::cout << describe(c) << "\n";
    EXPECT_TRUE(c.pass) << describe(c);
  }
}

}  // namespace scribesph::testing
