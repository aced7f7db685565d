#pragma once
// The time-series tables a run can write, one line each. driver::Sampler opens those a run has
// (each type's wanted(model)) in this order and writes them at every sample; nothing else names the
// tables. Adding a table is its file(s) and one line here (docs/architecture.md, "Adding an output
// table"); tests append a table of their own (TableList::append).
#include <cstddef>
#include <memory>
#include <type_traits>
#include <vector>

#include "driver/tables/energy_table.hpp"
#include "driver/tables/forces_table.hpp"
#include "driver/tables/probes_table.hpp"
#include "driver/tables/table.hpp"

namespace scribesph::driver {

// The table types, in order: the order the Sampler writes, flushes and closes them.
template <class... Types>
struct TableList {
  static constexpr std::size_t size = sizeof...(Types);
  template <class... More>
  using append = TableList<Types..., More...>;
};

// One table a line:
// clang-format off
using Tables = TableList<
    EnergyTable,
    ProbesTable,
    ForcesTable>;
// clang-format on

namespace detail {
template <class... Types>
std::vector<std::unique_ptr<Table>> make_tables(TableList<Types...>, const TableSetUp& set_up) {
  static_assert((std::is_base_of_v<Table, Types> && ...), "a table of the list derives from driver::Table");
  std::vector<std::unique_ptr<Table>> tables;
  ((Types::wanted(set_up.model) ? tables.push_back(std::make_unique<Types>(set_up)) : void()), ...);
  return tables;
}
}  // namespace detail

// The tables of `List` that the run of set_up.model writes, in the list's order.
template <class List>
std::vector<std::unique_ptr<Table>> make_tables(const TableSetUp& set_up) {
  return detail::make_tables(List{}, set_up);
}

}  // namespace scribesph::driver
