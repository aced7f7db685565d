#pragma once
// One time-series table of a run (energy.csv, probes.csv, forces.csv, ...): its file, its columns,
// the row(s) it writes for one sample, and where a checkpoint counts its rows. The tables a run can
// write are a compile-time list (driver/tables/table_list.hpp); driver::Sampler opens those the run
// has, with their CsvWriters, and calls each at every sample. Adding a table is its file and one line
// in that list (docs/architecture.md, "Adding an output table").
//
// A table type T of the list provides, besides deriving from Table:
//   static bool wanted(const RunModel&);   whether a run of this model writes it
//   explicit T(const TableSetUp&);         the table for the run
// Host only: one virtual call per table and sample, none per particle pair.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/csv_writer.hpp"
#include "sph/particles.hpp"
#include "sph/solver.hpp"

namespace scribesph::driver {

class ForceHistory;
class RunModel;

// What a table is made from: the run's model, and the force histories summary.json's figures come
// from (the forces table fills them): the total's, and with several grains each grain's.
struct TableSetUp {
  const RunModel& model;
  ForceHistory& history;
  std::vector<ForceHistory>& grain_histories;
};

// What one sample reads: the model at `time`, the workpiece's energies and momentum, and the
// particles the probes index (this process's; a distributed run's rank 0 passes those it gathered,
// driver/loop_outputs.cpp).
struct SampleView {
  const RunModel& model;
  double time;
  const sph::EnergyMomentum& energy;
  const sph::Particles& particles;
};

// Where a checkpoint counts a table's rows: a fixed field of io::OutputBookkeeping (the tables of
// checkpoint format version 2: energy.csv, probes.csv, forces.csv), or, for any other table, the
// entry of its file name in io::OutputBookkeeping::table_rows.
using RowsField = std::uint64_t io::OutputBookkeeping::*;

class Table {
 public:
  virtual ~Table() = default;
  Table(const Table&) = delete;
  Table& operator=(const Table&) = delete;

  // The file's name in the output folder, e.g. "energy.csv".
  std::string_view file() const { return file_; }
  std::span<const std::string_view> columns() const { return columns_; }

  // The row(s) of one sample.
  virtual void row(io::CsvWriter& csv, const SampleView& sample) = 0;
  // Called once on a restart, after `csv` has been continued at its `rows` recorded rows (and cut
  // back to them): a table that keeps state besides its file reads it back here.
  virtual void continued(const io::CsvWriter& /*csv*/, std::size_t /*rows*/) {}

  // The rows `book` counts for this table; none when it has no count of this table (a checkpoint
  // of a run without it).
  std::optional<std::uint64_t> recorded_rows(const io::OutputBookkeeping& book) const;
  // Records `rows` as this table's count in `book`.
  void record_rows(io::OutputBookkeeping& book, std::uint64_t rows) const;

 protected:
  // `columns` must outlive the table (a constexpr array of the table's file); `fixed`, for the
  // tables of format version 2 only, names the field of io::OutputBookkeeping counting its rows.
  Table(std::string_view file, std::span<const std::string_view> columns, RowsField fixed = nullptr)
      : file_(file), columns_(columns), fixed_(fixed) {}

 private:
  std::string_view file_;
  std::span<const std::string_view> columns_;
  RowsField fixed_;
};

}  // namespace scribesph::driver
