#include "driver/run_outputs.hpp"

#include <fmt/format.h>

#include <optional>
#include <utility>

#include "core/error.hpp"
#include "driver/run_model.hpp"

namespace scribesph::driver {
namespace fs = std::filesystem;
namespace {

// The writer of `table` in `dir`: a new file, or on a restart the file continued at the rows the
// checkpoint counts (and cut back to them).
io::CsvWriter open_table(const fs::path& dir, Table& table, const io::OutputBookkeeping* restored) {
  const fs::path file = dir / table.file();
  if (!restored) return io::CsvWriter::create(file, table.columns());
  const std::optional<std::uint64_t> rows = table.recorded_rows(*restored);
  if (!rows) {
    throw RunError(
        fmt::format("cannot continue '{}': the checkpoint counts no rows of it (written by a run "
                    "without this table)",
                    file.string()));
  }
  io::CsvWriter csv = io::CsvWriter::append(file, table.columns(), *rows);
  table.continued(csv, *rows);
  return csv;
}

}  // namespace

Sampler::Sampler(const fs::path& dir, const setup::OutputSettings& output, const RunModel& model,
                 const io::OutputBookkeeping* restored, MakeTables make)
    : schedule_(1.0 / output.force_sample_rate, restored ? restored->next_sample_time : 0.0),
      history_(model.grain_setup() ? model.grain_setup()->travel_to_block : 0.0,
               model.grain_setup() ? model.grain_setup()->travel_through_block : 0.0) {
  if (model.grain_count() > 1) {
    for (const setup::Grain& g : model.grain_setups()) {
      grain_histories_.emplace_back(g.travel_to_block, g.travel_through_block);
    }
  }
  for (std::unique_ptr<Table>& table : make({model, history_, grain_histories_})) {
    io::CsvWriter csv = open_table(dir, *table, restored);
    tables_.push_back({std::move(table), std::move(csv)});
  }
}

void Sampler::sample_if_due(const RunModel& model) {
  if (schedule_.take(model.solver().time())) sample(model);
}

void Sampler::sample(const RunModel& model) {
  sample(model, model.solver().energy_momentum(), model.particles());
}

void Sampler::sample(const RunModel& model, const sph::EnergyMomentum& energy,
                     const sph::Particles& particles) {
  const SampleView view{model, model.solver().time(), energy, particles};
  for (OpenTable& t : tables_) t.table->row(t.csv, view);
}

void Sampler::flush() {
  for (OpenTable& t : tables_) t.csv.flush();
}

void Sampler::sync() {
  for (OpenTable& t : tables_) t.csv.sync();
}

void Sampler::close() {
  for (OpenTable& t : tables_) t.csv.close();
}

// The fields of the built-in tables a run does not have keep their value: zero, as a run has the
// same tables from its start to every restart.
void Sampler::record(io::OutputBookkeeping& book) const {
  book.next_sample_time = schedule_.next();
  for (const OpenTable& t : tables_) t.table->record_rows(book, t.csv.rows());
}

FrameSchedule::FrameSchedule(const fs::path& dir, double interval, const io::OutputBookkeeping* restored)
    : schedule_(interval, restored ? restored->next_frame_time : 0.0),
      frames_(restored ? FrameWriter(dir, restored->frames_written, restored->last_frame_time) : FrameWriter(dir)) {}

void FrameSchedule::write_if_due(const sph::Particles& particles, double time) {
  if (schedule_.take(time)) frames_.write(particles, time);
}

void FrameSchedule::write_final(const sph::Particles& particles, double time) {
  if (frames_.count() == 0 || frames_.last_time() < time) frames_.write(particles, time);
}

void FrameSchedule::record(io::OutputBookkeeping& book) const {
  book.frames_written = frames_.count();
  book.last_frame_time = frames_.last_time();
  book.next_frame_time = schedule_.next();
}

}  // namespace scribesph::driver
