#include "verify/problems.hpp"

#include <algorithm>
#include <stdexcept>

namespace scribesph::verify {

// Filled during static initialisation by each family's file, kept in the table's order.
static std::vector<Problem>& registry() {
  static std::vector<Problem> registered;
  return registered;
}

bool register_problems(const std::vector<Problem>& family) {
  for (const Problem& p : family) {
    const auto by_order = [](int order, const Problem& q) { return order < q.order; };
    registry().insert(std::upper_bound(registry().begin(), registry().end(), p.order, by_order), p);
  }
  return true;
}

const std::vector<Problem>& problems() { return registry(); }

std::vector<Check> run_problem(const std::string& name, bool quick) {
  for (const Problem& p : problems())
    if (p.name == name) return p.run(quick);
  throw std::invalid_argument("no verification problem '" + name + "'");
}

}  // namespace scribesph::verify
