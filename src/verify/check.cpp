#include "verify/check.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

namespace scribesph::verify {

void Check::evaluate() {
  switch (comparison) {
    case Comparison::within:
      pass = std::fabs(measured - expected) <= tolerance;  // false for NaN
      return;
    case Comparison::below:
      pass = measured < expected;
      return;
    case Comparison::above:
      pass = measured > expected;
      return;
  }
  pass = false;
}

namespace {
Check make(std::string quantity, double measured, double expected, double tolerance, std::string unit,
           Comparison comparison, std::string note) {
  Check c{std::move(quantity), measured,   expected, tolerance,
          std::move(unit),     comparison, false,    std::move(note)};
  c.evaluate();
  return c;
}
}  // namespace

Check within(std::string quantity, double measured, double expected, double tolerance, std::string unit,
             std::string note) {
  return make(std::move(quantity), measured, expected, tolerance, std::move(unit), Comparison::within,
              std::move(note));
}

Check below(std::string quantity, double measured, double bound, std::string unit, std::string note) {
  return make(std::move(quantity), measured, bound, 0.0, std::move(unit), Comparison::below, std::move(note));
}

Check above(std::string quantity, double measured, double bound, std::string unit, std::string note) {
  return make(std::move(quantity), measured, bound, 0.0, std::move(unit), Comparison::above, std::move(note));
}

bool all_pass(const std::vector<Check>& checks) {
  for (const Check& c : checks)
    if (!c.pass) return false;
  return !checks.empty();
}

std::size_t count_differing(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::max(a.size(), b.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += std::memcmp(&a[i], &b[i], sizeof(double)) != 0;
  return n;
}

const char* comparison_name(Comparison c) {
  switch (c) {
    case Comparison::within:
      return "within";
    case Comparison::below:
      return "below";
    case Comparison::above:
      return "above";
  }
  return "?";
}

}  // namespace scribesph::verify
