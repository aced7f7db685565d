#pragma once
// The particles of the workpiece as a structure of arrays: one std::vector per field, index = particle.
// Written by the model set-up, advanced by the solver, read by the outputs.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/tensor.hpp"
#include "core/vec3.hpp"
#include "material/point_state.hpp"

namespace scribesph::sph {

// Per-particle flags (bit mask).
enum ParticleFlag : std::uint8_t {
  flag_fixed = 1u << 0,    // held at zero velocity (a fixed face)
  flag_eroded = 1u << 1,   // failed and removed from the interactions ("erode" failure mode)
};

struct Particles {
  // Kinematics
  std::vector<Vec3> position;      // m
  std::vector<Vec3> velocity;      // m/s
  std::vector<Vec3> acceleration;  // m/s², from the last force evaluation
  // Two parts of `acceleration` that the energy account follows through the kicks (Solver::kick):
  // the dissipative pair terms' (artificial viscosity and stress), whose work is heat, and the
  // external force's (the grain's), whose work is what the particles received from it.
  std::vector<Vec3> dissipative_acceleration;  // m/s²
  std::vector<Vec3> external_acceleration;     // m/s²
  // Mass and density
  std::vector<double> mass;               // kg, constant
  // m, constant: h_i = smoothing_factor × the particle's lattice spacing (one value for the uniform
  // block; a graded block's levels double it, docs/grading.md). 0 means the solver's h: the solver
  // fills such entries when it is built, so particles set up without it are the uniform block.
  std::vector<double> smoothing_length;
  std::vector<double> density;            // kg/m³, current
  std::vector<double> reference_density;  // kg/m³, ρ0 of the particle's material
  // Material
  std::vector<std::uint16_t> material;            // index into the solver's material table
  std::vector<material::PointState> state;        // the material library's point state
  std::vector<double> sound_speed;                // m/s, from the last material update
  std::vector<double> specific_internal_energy;   // J/kg, accumulated stress power (incl. dissipation)
  std::vector<double> external_work;              // J, work the external force did on the particle
  // Identity and boundary
  std::vector<std::uint32_t> id;     // the particle's index at set-up (stable across reordering)
  std::vector<std::uint8_t> flags;   // ParticleFlag bits
  std::vector<std::uint8_t> faces;   // face-group bits at set-up (geometry::Face), for output

  std::size_t size() const { return position.size(); }

  void resize(std::size_t n) {
    position.resize(n);
    velocity.resize(n);
    acceleration.resize(n);
    dissipative_acceleration.resize(n);
    external_acceleration.resize(n);
    mass.resize(n);
    smoothing_length.resize(n);
    density.resize(n);
    reference_density.resize(n);
    material.resize(n);
    state.resize(n);
    sound_speed.resize(n);
    specific_internal_energy.resize(n);
    external_work.resize(n);
    id.resize(n);
    flags.resize(n);
    faces.resize(n);
  }

  // Calls f(field) for every per-particle field (a domain decomposition moves them all between
  // processes; a field added above must be added here too).
  template <class F>
  void for_each_field(F&& f) { visit_fields(*this, f); }
  template <class F>
  void for_each_field(F&& f) const { visit_fields(*this, f); }
  template <class P, class F>
  static void visit_fields(P& p, F& f) {
    f(p.position); f(p.velocity); f(p.acceleration);
    f(p.dissipative_acceleration); f(p.external_acceleration);
    f(p.mass); f(p.smoothing_length); f(p.density); f(p.reference_density);
    f(p.material); f(p.state); f(p.sound_speed); f(p.specific_internal_energy); f(p.external_work);
    f(p.id); f(p.flags); f(p.faces);
  }

  bool is_fixed(std::size_t i) const { return (flags[i] & flag_fixed) != 0; }
  bool is_eroded(std::size_t i) const { return (flags[i] & flag_eroded) != 0; }
};

// The index of the particle nearest to x (the first of equals); 0 when there are no particles.
inline std::size_t nearest_particle(const Particles& p, const Vec3& x) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (norm2(p.position[i] - x) < norm2(p.position[best] - x)) best = i;
  return best;
}

}  // namespace scribesph::sph
