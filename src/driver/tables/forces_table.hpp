#pragma once
// forces.csv: the force on the grain and the grain's reference point, one row per sample; written
// when the run has a grain. Columns: io::forces_columns (docs/outputs.md). Each row's F_n and F_t
// also go into the force history summary.json's figures come from (driver/force_history.hpp); on a
// restart the history of the rows before the checkpoint is read back from the file.
#include "driver/tables/table.hpp"
#include "io/output_columns.hpp"

namespace scribesph::driver {

class ForcesTable final : public Table {
 public:
  static bool wanted(const RunModel& model);
  explicit ForcesTable(const TableSetUp& set_up)
      : Table("forces.csv", io::forces_columns, &io::OutputBookkeeping::force_rows),
        model_(set_up.model),
        history_(set_up.history) {}

  void row(io::CsvWriter& csv, const SampleView& sample) override;
  void continued(const io::CsvWriter& csv, std::size_t rows) override;

 private:
  const RunModel& model_;
  ForceHistory& history_;
};

}  // namespace scribesph::driver
