#pragma once
// probes.csv: the fields at the case's [output] probes, one row per probe per sample; written when
// the case has probes. Columns: io::probes_columns (docs/outputs.md).
#include "driver/tables/table.hpp"
#include "io/output_columns.hpp"

namespace scribesph::driver {

class ProbesTable final : public Table {
 public:
  static bool wanted(const RunModel& model);
  explicit ProbesTable(const TableSetUp&)
      : Table("probes.csv", io::probes_columns, &io::OutputBookkeeping::probe_rows) {}

  void row(io::CsvWriter& csv, const SampleView& sample) override;
};

}  // namespace scribesph::driver
