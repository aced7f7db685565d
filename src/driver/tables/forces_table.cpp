#include "driver/tables/forces_table.hpp"

#include <fmt/format.h>

#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "driver/force_history.hpp"
#include "driver/run_model.hpp"

namespace scribesph::driver {

ForcesColumns::ForcesColumns(std::size_t grains) {
  for (const std::string_view c : io::forces_columns) names.emplace_back(c);
  if (grains > 1) {
    for (std::size_t k = 1; k <= grains; ++k) {
      for (const std::string_view c : io::grain_force_columns) names.push_back(fmt::format("grain{}_{}", k, c));
    }
  }
  views.assign(names.begin(), names.end());
}

bool ForcesTable::wanted(const RunModel& model) { return model.grain() != nullptr; }

ForcesTable::ForcesTable(const TableSetUp& set_up)
    : ForcesColumns(set_up.model.grain_count()),
      Table("forces.csv", views, &io::OutputBookkeeping::force_rows),
      model_(set_up.model),
      history_(set_up.history),
      grain_histories_(set_up.grain_histories) {
  if (!grain_histories_.empty()) {
    for (std::size_t k = 0; k < model_.grain_count(); ++k) {
      directions_.push_back(setup::horizontal_travel_direction(&model_.grain(k)));
    }
  }
}

void ForcesTable::row(io::CsvWriter& csv, const SampleView& s) {
  const contact::GrainContact& first = *s.model.grain();
  const double t = s.time;
  const Vec3 r = first.position(t);
  const std::size_t grains = s.model.grain_count();
  // The totals: with one grain its own figures, bit for bit as before several grains existed.
  Vec3 f = first.force_on_grain();
  const contact::GrainPath& path = first.path();
  double fn_path = dot(f, path.normal(t)) + 0.0, ft_path = tangential_force(f, path.tangent(t));
  for (std::size_t k = 1; k < grains; ++k) {
    const contact::GrainContact& g = s.model.grain(k);
    const Vec3 fk = g.force_on_grain();
    f += fk;
    fn_path += dot(fk, g.path().normal(t));
    ft_path += tangential_force(fk, g.path().tangent(t));
  }
  const double fn = normal_force(f), ft = tangential_force(f, s.model.travel_direction());
  history_.add({t, s.model.travel_at(t), fn, ft});
  if (grains == 1) {
    csv.row(t, r.x, r.y, r.z, f.x, f.y, f.z, fn, ft, path.penetration(t), fn_path, ft_path);
    return;
  }
  cells_ = {t, r.x, r.y, r.z, f.x, f.y, f.z, fn, ft, path.penetration(t), fn_path + 0.0, ft_path + 0.0};
  for (std::size_t k = 0; k < grains; ++k) {
    const contact::GrainContact& g = s.model.grain(k);
    const Vec3 fk = g.force_on_grain();
    const double fn_k = normal_force(fk), ft_k = tangential_force(fk, directions_[k]);
    cells_.insert(cells_.end(), {fk.x + 0.0, fk.y + 0.0, fk.z + 0.0, fn_k, ft_k});
    grain_histories_[k].add({t, setup::travel(&g, t), fn_k, ft_k});
  }
  std::vector<io::CsvCell> cells(cells_.begin(), cells_.end());
  csv.write_row(cells);
}

// The force histories of the rows of forces.csv before a checkpoint (`rows` of them), read back from
// the file: the shortest decimal form written there reads back to the same doubles, so the peaks
// and means of a restarted run are those of the uninterrupted one.
void ForcesTable::continued(const io::CsvWriter& csv, std::size_t rows) {
  std::ifstream in(csv.path());
  std::string line;
  std::getline(in, line);  // header, checked by CsvWriter::append
  const std::size_t per_grain = io::grain_force_columns.size(), totals = io::forces_columns.size();
  for (std::size_t k = 0; k < rows && std::getline(in, line); ++k) {
    const std::vector<double> cells = io::read_numbers(line);
    if (cells.size() != columns().size()) {
      throw RunError(
          fmt::format("cannot continue '{}': row {} has {} cells", csv.path().string(), k + 1, cells.size()));
    }
    const double t = cells[0];
    history_.add({t, model_.travel_at(t), cells[7], cells[8]});
    for (std::size_t g = 0; g < grain_histories_.size(); ++g) {
      const std::size_t at = totals + g * per_grain;
      grain_histories_[g].add({t, setup::travel(&model_.grain(g), t), cells[at + 3], cells[at + 4]});
    }
  }
}

}  // namespace scribesph::driver
