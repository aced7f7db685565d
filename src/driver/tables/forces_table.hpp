#pragma once
// forces.csv: the force on the grain and the grain's reference point, one row per sample; written
// when the run has a grain. Columns: io::forces_columns (docs/outputs.md); with several grains
// ([[tools]]) those are the totals (the force on all grains together, the first grain's position,
// penetration and travel; fn_path_N and ft_path_N the sum of each grain's force in its own path's
// frame), followed by five columns per grain k = 1, 2, ...: io::grain_force_columns. Each row's F_n
// and F_t also go into the force histories summary.json's figures come from
// (driver/force_history.hpp), each grain's with its own travel; on a restart the histories of the
// rows before the checkpoint are read back from the file.
#include <string>
#include <string_view>
#include <vector>

#include "driver/tables/table.hpp"
#include "io/output_columns.hpp"

namespace scribesph::driver {

// The column names of forces.csv for `grains` grains (held here, so that they outlive the table's
// view of them).
struct ForcesColumns {
  explicit ForcesColumns(std::size_t grains);
  std::vector<std::string> names;
  std::vector<std::string_view> views;
};

class ForcesTable final : private ForcesColumns, public Table {
 public:
  static bool wanted(const RunModel& model);
  explicit ForcesTable(const TableSetUp& set_up);

  void row(io::CsvWriter& csv, const SampleView& sample) override;
  void continued(const io::CsvWriter& csv, std::size_t rows) override;

 private:
  const RunModel& model_;
  ForceHistory& history_;
  std::vector<ForceHistory>& grain_histories_;
  std::vector<Vec3> directions_;  // each grain's horizontal travel direction (its ft_N)
  std::vector<double> cells_;     // scratch: one row
};

}  // namespace scribesph::driver
