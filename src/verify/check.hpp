#pragma once
// One row of a verification problem's outcome: a measured quantity, what theory (or an independent
// computation) expects, and how close it has to be. A problem (src/verify/problems.hpp) returns one
// row per assertion, so `scribesph verify` and the test suite check exactly the same things.
#include <cstddef>
#include <string>
#include <vector>

namespace scribesph::verify {

enum class Comparison {
  within,  // |measured − expected| ≤ tolerance
  below,   // measured < expected (an upper bound: drifts, residuals)
  above,   // measured > expected (a precondition: the problem really went where it should)
};

struct Check {
  std::string quantity;    // what is measured, e.g. "F/F_Hertz at a = 4 spacings"
  double measured = 0.0;   // NaN: the measurement could not be made (the note says why); never passes
  double expected = 0.0;   // the closed form, or the bound for below/above
  double tolerance = 0.0;  // within only
  std::string unit;        // "" for dimensionless
  Comparison comparison = Comparison::within;
  bool pass = false;
  std::string note;  // how it was measured, or why it could not be

  // Sets `pass` from the numbers (call again after changing them).
  void evaluate();
};

Check within(std::string quantity, double measured, double expected, double tolerance, std::string unit = "",
             std::string note = "");
Check below(std::string quantity, double measured, double bound, std::string unit = "",
            std::string note = "");
Check above(std::string quantity, double measured, double bound, std::string unit = "",
            std::string note = "");

bool all_pass(const std::vector<Check>& checks);

// How many values of `a` and `b` differ in any byte (all of the longer one's if the sizes differ): the
// measure of the thread-count problems, which ask for identical bits.
std::size_t count_differing(const std::vector<double>& a, const std::vector<double>& b);

// "within", "below", "above".
const char* comparison_name(Comparison c);

}  // namespace scribesph::verify
