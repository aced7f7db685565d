#pragma once
// The homogenised material of a graded block's coarse levels (docs/grading.md, "Materials on the
// levels"): a level too coarse to resolve the fibres (or the pores) carries one material whose
// elastic constants are those of the mixture, and whose strength and damage constants are the
// matrix's (those levels are meant to stay elastic: the fine box holds the cut).
//
// Fibres, volume fraction phi of the solid (Voigt-Reuss-Hill; Hill 1952, Proc. Phys. Soc. A 65, 349):
//   X_V = phi X_f + (1 - phi) X_m,   X_R = 1 / (phi / X_f + (1 - phi) / X_m),   X_H = (X_V + X_R) / 2
// for X = K and X = G; density phi rho_f + (1 - phi) rho_m (exact).
// Pores, volume fraction p of the whole, spherical and empty: the Hashin-Shtrikman upper bound, which
// for voids in a solid is also the Mori-Tanaka estimate (Hashin & Shtrikman 1963, J. Mech. Phys.
// Solids 11, 127):
//   K* = K (1 - p) / (1 + p K / K_s),   K_s = 4G/3,
//   G* = G (1 - p) / (1 + p G / G_s),   G_s = G (9K + 8G) / (6 (K + 2G)),
// density (1 - p) rho. Both bounds of the fibre rule and the closed forms are tested
// (tests/material/test_homogenise.cpp).
#include <memory>

#include "material/model.hpp"

namespace scribesph::material {

struct ElasticModuli {
  double bulk = 0.0;     // K, Pa
  double shear = 0.0;    // G, Pa
  double density = 0.0;  // rho0, kg/m^3

  friend bool operator==(const ElasticModuli&, const ElasticModuli&) = default;
};

ElasticModuli moduli_of(const Model& model);

// The Voigt (iso-strain) and Reuss (iso-stress) bounds and their Hill mean, fibre fraction phi in [0, 1].
ElasticModuli voigt_moduli(const ElasticModuli& fiber, const ElasticModuli& matrix, double phi);
ElasticModuli reuss_moduli(const ElasticModuli& fiber, const ElasticModuli& matrix, double phi);
ElasticModuli hill_moduli(const ElasticModuli& fiber, const ElasticModuli& matrix, double phi);

// The solid with a volume fraction p in [0, 1) of empty spherical pores (Hashin-Shtrikman upper bound).
ElasticModuli with_spherical_pores(const ElasticModuli& solid, double p);

// The matrix model with the mixture's elastic constants (Model::with_moduli). Throws InputError
// naming the matrix model when it cannot be homogenised.
std::unique_ptr<Model> homogenised_model(const Model& matrix, const ElasticModuli& mixture);

}  // namespace scribesph::material
