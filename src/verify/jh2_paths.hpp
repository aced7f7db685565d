#pragma once
// The closed form of JH-2's first yield in slow uniaxial strain (src/verify/jh2_paths.cpp has the
// derivation), for the tests that check the derivation's numbers against the SPEC.
namespace scribesph::verify {

// 2G|e| − σ_HEL A (P(|e|)/P_HEL + T*)^N along uniaxial strain of magnitude |e| (Table 1's K1, K2,
// P_HEL, σ_HEL, A, N with the given G and T*): negative while the path is elastic.
double jh2_uniaxial_yield_gap(double strain_magnitude, double shear_modulus, double t_star);

struct UniaxialYield {
  double strain_magnitude;  // |e| at first yield (NaN if [0.001, 0.05] does not bracket it)
  double stress_xx;         // σ_xx there, Pa (negative: compression)
};
UniaxialYield jh2_matrix_uniaxial_yield_closed_form();

}  // namespace scribesph::verify
