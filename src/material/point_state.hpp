#pragma once
// The state of one material point and the increment that drives it: what every material model reads
// and writes. Nothing here knows about particles or neighbours.
#include "core/tensor.hpp"

namespace scribesph::material {

struct PointState {
  SymTensor3 deviatoric_stress;           // s, Pa
  double pressure = 0.0;                  // P, Pa, positive in compression; stress = s - P I
  double effective_plastic_strain = 0.0;  // ε_p, accumulated
  double damage = 0.0;                    // D in [0, 1]
  double bulking_pressure = 0.0;          // ΔP, Pa (JH-2), used from the next step on
  bool failed = false;                    // failed points carry no shear and no tension

  SCRIBESPH_HD SymTensor3 stress() const {
    SymTensor3 s = deviatoric_stress;
    s.xx -= pressure;
    s.yy -= pressure;
    s.zz -= pressure;
    return s;
  }
};

// One step n -> n+1 of a point: rate of deformation d, spin w, time step, and the density at n+1.
struct PointIncrement {
  SymTensor3 rate_of_deformation;  // d, 1/s
  Spin spin;                       // w, 1/s
  double dt = 0.0;                 // s
  double density = 0.0;            // ρ_{n+1}, kg/m^3
};

// What an update reports besides the new state.
struct PointUpdate {
  double sound_speed = 0.0;              // m/s, for the time step
  double strength = 0.0;                 // σ_y used in the return, Pa (+inf for elastic models)
  double plastic_strain_increment = 0.0; // Δε_p of this step
};

}  // namespace scribesph::material
