#include "contact/grain_set.hpp"

#include <algorithm>
#include <limits>

namespace scribesph::contact {

void GrainSet::advance_to(double time) {
  for (GrainContact* g : grains_) g->advance_to(time);
}

void GrainSet::evaluate(const sph::Particles& particles, double time, double dt, std::span<Vec3> force) {
  for (GrainContact* g : grains_) g->evaluate(particles, time, dt, force);
}

double GrainSet::stable_dt(const sph::Particles& particles) const {
  double dt = std::numeric_limits<double>::infinity();
  for (const GrainContact* g : grains_) dt = std::min(dt, g->stable_dt(particles));
  return dt;
}

void GrainSet::use_domain(const sph::Domain* domain) {
  for (GrainContact* g : grains_) g->use_domain(domain);
}

void GrainSet::redistribute(const sph::Domain& domain) {
  for (GrainContact* g : grains_) g->redistribute(domain);
}

}  // namespace scribesph::contact
