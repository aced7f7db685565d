#include "driver/tables/energy_table.hpp"

#include "driver/run_model.hpp"

namespace scribesph::driver {

void EnergyTable::row(io::CsvWriter& csv, const SampleView& s) {
  const contact::GrainContact* grain = s.model.grain();
  const sph::EnergyMomentum& e = s.energy;
  // The penalty springs hold part of the grain's work (a fifth of it in a frictionless indentation):
  // the balance counts it, so total_J stays constant up to the time integration's error.
  // Friction turns the rest of the interface's share into heat; erosion carries energy out of the
  // model (docs/outputs.md, energy.csv).
  const double work = grain ? grain->contact_work() : 0.0;
  const double spring = grain ? grain->spring_energy() : 0.0;
  // What the interface kept of the grain's work is the work less what the particles received
  // through the kicks (sph/kick_work.hpp): the springs' energy, and the rest dissipated.
  const double heat = grain ? grain->friction_heat(e.external_work) : 0.0;
  const double total = e.total_kinetic() + e.total_internal() + spring + heat - work;
  csv.row(s.time, e.kinetic, e.internal, work, total, e.momentum.x, e.momentum.y, e.momentum.z, spring, heat,
          e.eroded_kinetic, e.eroded_internal);
}

}  // namespace scribesph::driver
