#pragma once
// What a run records as it goes: the time-series tables of driver/tables/table_list.hpp that the run
// has (energy.csv; probes.csv with probes; forces.csv with a grain) with their sampling schedule and
// the force history summary.json's figures come from, and the field frames with theirs. Each is due
// on its own schedule in simulated time (Every); on a restart each continues from the checkpoint's
// bookkeeping: the tables cut back to the rows written before it, frames.pvd to its frames, the
// force history read back from forces.csv. Columns and their meaning: docs/outputs.md.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <vector>

#include "driver/force_history.hpp"
#include "driver/frame_writer.hpp"
#include "driver/tables/table_list.hpp"
#include "io/checkpoint.hpp"
#include "io/csv_writer.hpp"
#include "setup/case.hpp"
#include "sph/solver.hpp"

namespace scribesph::driver {

class RunModel;

// An event recurring in simulated time: due once the time reaches next(), which then moves past it
// in steps of the interval.
class Every {
 public:
  Every(double interval, double next) : interval_(interval), next_(next) {}
  // True when due at `time` (and moves next() past it).
  bool take(double time) {
    if (time < next_) return false;
    while (next_ <= time) next_ += interval_;
    return true;
  }
  double next() const { return next_; }

 private:
  double interval_;
  double next_;
};

// The tables, sampled every 1 / output.force_sample_rate of simulated time.
class Sampler {
 public:
  // What makes the run's tables: make_tables<List> of a TableList (a test passes a longer list).
  using MakeTables = std::vector<std::unique_ptr<Table>> (*)(const TableSetUp&);

  // Creates the tables of the list that the run has in `dir`, or with `restored` (a checkpoint's
  // bookkeeping) continues them; a table the bookkeeping does not count is a RunError naming it.
  Sampler(const std::filesystem::path& dir, const setup::OutputSettings& output, const RunModel& model,
          const io::OutputBookkeeping* restored, MakeTables make = &make_tables<Tables>);

  // A row in each table when a sample is due at the model's time.
  void sample_if_due(const RunModel& model);
  // Whether a sample is due at `time` (without taking it: the GPU loop copies the state back first).
  bool is_due(double time) const { return !(time < schedule_.next()); }
  // True when a sample is due at `time`, moving the schedule past it: for a caller that gathers the
  // sample's data before calling sample() (a distributed run's rank 0).
  bool due(double time) { return schedule_.take(time); }
  // Hands the rows to the operating system (a live plot sees them); sync() also to the disk.
  void flush();
  void sync();
  // The end of the run: everything written, errors reported (RunError).
  void close();
  // The rows of each table and the next sample, into a checkpoint's bookkeeping.
  void record(io::OutputBookkeeping& book) const;

  const ForceHistory& history() const { return history_; }
  // With several grains, grain k's force history (its own travel and means window); else empty.
  const std::vector<ForceHistory>& grain_histories() const { return grain_histories_; }

  // A row in each table for the model's time, with the energies `energy` and the probes' fields
  // from `particles` (indexed as the probes are): a distributed run's rank 0 gathers them.
  void sample(const RunModel& model, const sph::EnergyMomentum& energy, const sph::Particles& particles);

 private:
  void sample(const RunModel& model);

  // A table the run has and the writer of its file.
  struct OpenTable {
    std::unique_ptr<Table> table;
    io::CsvWriter csv;
  };

  Every schedule_;
  ForceHistory history_;  // before tables_: the forces table holds a reference to it
  std::vector<ForceHistory> grain_histories_;  // likewise
  std::vector<OpenTable> tables_;
};

// The frames, written every output.frame_interval of simulated time, and always at the end.
class FrameSchedule {
 public:
  FrameSchedule(const std::filesystem::path& dir, double interval, const io::OutputBookkeeping* restored);

  void write_if_due(const sph::Particles& particles, double time);
  bool is_due(double time) const { return !(time < schedule_.next()); }
  // The final state, unless the last frame already shows it.
  void write_final(const sph::Particles& particles, double time);
  void record(io::OutputBookkeeping& book) const;

  std::size_t count() const { return frames_.count(); }
  std::filesystem::path last() const { return frames_.last(); }
  // A distributed run's frames as pieces (docs/mpi.md): due() takes the schedule as
  // write_if_due() would, add_pieces() records the frame whose pieces have been written.
  bool due(double time) { return schedule_.take(time); }
  void add_pieces(double time, int ranks, std::span<const io::PointField> fields) {
    frames_.add_pieces(time, ranks, fields);
  }

 private:
  Every schedule_;
  FrameWriter frames_;
};

}  // namespace scribesph::driver
