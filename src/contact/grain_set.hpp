#pragma once
// Several grains as one external force on the workpiece ([[tools]], docs/grinding.md "Several
// grains"): each grain is a contact::GrainContact with its own surface, path, penalty law and
// per-particle contact state (the tangential traction of particle i against grain k is grain k's
// entry i, so that a particle touching two grains keeps two histories), and the set forwards every
// call to them in the case's order.
//
// Per force evaluation: grain 1 adds its forces into the particles' force array, then grain 2, ...;
// each sums its own force on the grain, work and spring energy as it does alone. A particle in
// contact with two grains receives F_1 + F_2 in that order. The grains do not touch each other.
// The set's time-step limit is the smallest of the grains'. With a Domain (docs/mpi.md) each grain
// gathers its own contributions, and a migration moves each grain's per-particle state.
//
// A run with one grain passes that grain to the solver itself, not a set of one; the set exists for
// two or more.
#include <span>
#include <vector>

#include "contact/grain_contact.hpp"
#include "sph/external_force.hpp"

namespace scribesph::contact {

class GrainSet final : public sph::ExternalForce {
 public:
  // The grains, in order; they must outlive the set.
  explicit GrainSet(std::vector<GrainContact*> grains) : grains_(std::move(grains)) {}

  void advance_to(double time) override;
  void evaluate(const sph::Particles& particles, double time, double dt, std::span<Vec3> force) override;
  double stable_dt(const sph::Particles& particles) const override;
  void use_domain(const sph::Domain* domain) override;
  void redistribute(const sph::Domain& domain) override;

  std::span<GrainContact* const> grains() const { return grains_; }

 private:
  std::vector<GrainContact*> grains_;
};

}  // namespace scribesph::contact
