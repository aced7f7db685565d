#include "driver/tables/table.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace scribesph::driver {
namespace {

// The entry of `file` in a bookkeeping's table_rows (const or not), or its end.
template <class Rows>
auto find_listed(Rows& rows, std::string_view file) {
  return std::find_if(rows.begin(), rows.end(), [&](const io::TableRows& r) { return r.file == file; });
}

}  // namespace

std::optional<std::uint64_t> Table::recorded_rows(const io::OutputBookkeeping& book) const {
  if (fixed_) return book.*fixed_;
  const auto it = find_listed(book.table_rows, file_);
  if (it == book.table_rows.end()) return std::nullopt;
  return it->rows;
}

void Table::record_rows(io::OutputBookkeeping& book, std::uint64_t rows) const {
  if (fixed_) {
    book.*fixed_ = rows;
    return;
  }
  const auto it = find_listed(book.table_rows, file_);
  if (it != book.table_rows.end()) {
    it->rows = rows;
  } else {
    book.table_rows.push_back({std::string(file_), rows});
  }
}

}  // namespace scribesph::driver
