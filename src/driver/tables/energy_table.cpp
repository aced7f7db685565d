#include "driver/tables/energy_table.hpp"

#include "driver/run_model.hpp"

namespace scribesph::driver {

void EnergyTable::row(io::CsvWriter& csv, const SampleView& s) {
  const sph::EnergyMomentum& e = s.energy;
  // The penalty springs hold part of the grain's work (a fifth of it in a frictionless indentation):
  // the balance counts it, so total_J stays constant up to the time integration's error.
  // Friction turns the rest of the interface's share into heat; erosion carries energy out of the
  // model (docs/outputs.md, energy.csv).
  // With several grains ([[tools]]) the work and the springs' energy are the sums over the grains.
  const double work = s.model.contact_work(), spring = s.model.spring_energy();
  // What the interfaces kept of the grains' work is the work less what the particles received
  // through the kicks (sph/kick_work.hpp): the springs' energy, and the rest dissipated
  // (contact::GrainContact::friction_heat, here over all grains).
  const double heat = s.model.grain_count() > 0 ? work - e.external_work - spring : 0.0;
  const double total = e.total_kinetic() + e.total_internal() + spring + heat - work;
  csv.row(s.time, e.kinetic, e.internal, work, total, e.momentum.x, e.momentum.y, e.momentum.z, spring, heat,
          e.eroded_kinetic, e.eroded_internal);
}

}  // namespace scribesph::driver
