#pragma once
// energy.csv: the energy balance and the workpiece's momentum, one row per sample; every run writes
// it. Columns: io::energy_columns (docs/outputs.md).
#include "driver/tables/table.hpp"
#include "io/output_columns.hpp"

namespace scribesph::driver {

class EnergyTable final : public Table {
 public:
  static bool wanted(const RunModel&) { return true; }
  explicit EnergyTable(const TableSetUp&)
      : Table("energy.csv", io::energy_columns, &io::OutputBookkeeping::energy_rows) {}

  void row(io::CsvWriter& csv, const SampleView& sample) override;
};

}  // namespace scribesph::driver
