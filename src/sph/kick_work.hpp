#pragma once
// What one kick's parts of the acceleration do to the energy account, written once for the CPU
// solver and the GPU backend (docs/stability.md, "Impulsive starts").
//
// A kick of length h takes a particle from v to v' = v + a h. Its kinetic energy changes by exactly
// m a . (v + v')/2 h (the kinetic energy is quadratic in v), so the work of each part a_k of a on
// that kick is exactly m a_k . (v + v')/2 h:
//   - the dissipative pair terms' part a_d (artificial viscosity and stress) takes -a_d . (v + v')/2 h
//     per unit mass from the motion: their heat, added to the specific internal energy;
//   - the external force's part a_e (the grain) gives a_e . (v + v')/2 h per unit mass: the work the
//     particle received from it, which the account subtracts from the grain's work to find what the
//     interface kept (springs) and dissipated (friction heat).
// Each force evaluation acts over two half kicks, the second of the step that computed it and the
// first of the next; both are counted when they happen, the start's force over the first half kick
// too, so the account closes up to the conservative terms' second-order error, also at an impulsive
// start where the first kicks change the velocity by a finite amount. Summed over the particles the
// heat is frame-independent (the pair terms conserve momentum); per particle it is bookkeeping.
#include "core/hd.hpp"
#include "core/vec3.hpp"

namespace scribesph::sph {

struct KickWork {
  double heat = 0.0;      // J/kg, the dissipative part's
  double external = 0.0;  // J/kg, the external part's
};

SCRIBESPH_HD inline KickWork kick_work(const Vec3& dissipative, const Vec3& external, const Vec3& before,
                                       const Vec3& after, double half_dt) {
  const Vec3 mean_displacement = (before + after) * (0.5 * half_dt);
  return {-dot(dissipative, mean_displacement), dot(external, mean_displacement)};
}

}  // namespace scribesph::sph
