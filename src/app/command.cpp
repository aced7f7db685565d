#include "app/command.hpp"

#include <algorithm>

namespace scribesph::app {
namespace {
std::vector<Command>& table() {
  static std::vector<Command> t;
  return t;
}
}  // namespace

bool register_command(Command command) {
  table().push_back(std::move(command));
  return true;
}

std::vector<Command> commands() {
  std::vector<Command> c = table();
  std::sort(c.begin(), c.end(), [](const Command& a, const Command& b) { return a.order < b.order; });
  return c;
}

}  // namespace scribesph::app
