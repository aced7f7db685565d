#include "driver/tables/forces_table.hpp"

#include <fmt/format.h>

#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "driver/force_history.hpp"
#include "driver/run_model.hpp"

namespace scribesph::driver {

bool ForcesTable::wanted(const RunModel& model) { return model.grain() != nullptr; }

void ForcesTable::row(io::CsvWriter& csv, const SampleView& s) {
  const contact::GrainContact& grain = *s.model.grain();
  const double t = s.time;
  const Vec3 r = grain.position(t), f = grain.force_on_grain();
  const double fn = normal_force(f), ft = tangential_force(f, s.model.travel_direction());
  const contact::GrainPath& path = grain.path();
  const double fn_path = dot(f, path.normal(t)) + 0.0, ft_path = tangential_force(f, path.tangent(t));
  csv.row(t, r.x, r.y, r.z, f.x, f.y, f.z, fn, ft, path.penetration(t), fn_path, ft_path);
  history_.add({t, s.model.travel_at(t), fn, ft});
}

// The force history of the rows of forces.csv before a checkpoint (`rows` of them), read back from
// the file: the shortest decimal form written there reads back to the same doubles, so the peaks
// and means of a restarted run are those of the uninterrupted one.
void ForcesTable::continued(const io::CsvWriter& csv, std::size_t rows) {
  std::ifstream in(csv.path());
  std::string line;
  std::getline(in, line);  // header, checked by CsvWriter::append
  for (std::size_t k = 0; k < rows && std::getline(in, line); ++k) {
    const std::vector<double> cells = io::read_numbers(line);
    if (cells.size() != io::forces_columns.size()) {
      throw RunError(
          fmt::format("cannot continue '{}': row {} has {} cells", csv.path().string(), k + 1, cells.size()));
    }
    history_.add({cells[0], model_.travel_at(cells[0]), cells[7], cells[8]});
  }
}

}  // namespace scribesph::driver
