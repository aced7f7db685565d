#include "driver/tables/probes_table.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

#include "driver/run_model.hpp"

namespace scribesph::driver {

bool ProbesTable::wanted(const RunModel& model) { return !model.probes().empty(); }

// The probes index the sample's particles as they index the model's (a distributed run's rank 0
// gathers the probed particles to their own index).
void ProbesTable::row(io::CsvWriter& csv, const SampleView& s) {
  const std::vector<std::size_t>& probes = s.model.probes();
  for (std::size_t k = 0; k < probes.size(); ++k) {
    const std::size_t i = probes[k];
    const material::PointState& st = s.particles.state[i];
    const Vec3 x = s.particles.position[i], v = s.particles.velocity[i];
    csv.row(s.time, static_cast<std::int64_t>(k), x.x, x.y, x.z, v.x, v.y, v.z, st.pressure,
            std::sqrt(1.5 * ddot(st.deviatoric_stress, st.deviatoric_stress)), st.effective_plastic_strain,
            st.damage);
  }
}

}  // namespace scribesph::driver
