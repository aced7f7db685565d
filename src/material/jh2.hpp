#pragma once
// Johnson-Holmquist-2 ceramic model (Johnson & Holmquist 1994, "An improved computational
// constitutive model for brittle materials", AIP Conf. Proc. 309), exactly as SPEC.md's
// "JH-2 as we implement it" fixes it (11 steps; see Jh2Model::update and docs/materials.md).
//
// Units: SI throughout; pressure positive in compression; the normalised quantities
//   sigma* = sigma / sigma_HEL,  P* = P / P_HEL,  T* = T / P_HEL,  eps_rate* = eps_rate / EPSI,
// with sigma_HEL = 1.5 (HEL - P_HEL).
//
// The point-wise pieces are free functions below, so that tests (and other models) can call each
// one on its own; the model composes them.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>

#include "material/jh2_point.hpp"
#include "material/model.hpp"
#include "material/model_description.hpp"

namespace scribesph::material {

// The 19 parameters, named as in the case file and in the paper's Table 1.
struct Jh2Parameters {
  double A = 0.0;      // intact strength coefficient
  double B = 0.0;      // fractured strength coefficient
  double C = 0.0;      // strain-rate coefficient
  double M = 0.0;      // fractured strength pressure exponent
  double N = 0.0;      // intact strength pressure exponent
  double EPSI = 1.0;   // reference strain rate eps_rate_0, 1/s
  double SFMAX = 0.0;  // cap of the normalised fractured strength sigma*_f,max
  double BETA = 1.0;   // fraction of lost elastic energy converted to bulking
  double D1 = 0.0;     // failure-strain coefficient
  double D2 = 0.0;     // failure-strain exponent
  double HEL = 0.0;    // Hugoniot elastic limit, Pa
  double PHEL = 0.0;   // pressure at the HEL, Pa
  double K1 = 0.0;     // EOS coefficients, Pa
  double K2 = 0.0;
  double K3 = 0.0;
  double FS = 0.0;       // failure criterion: < 0 tensile (step 2), > 0 plastic strain (step 10), 0 off
  double density = 0.0;  // rho0, kg/m^3
  double G = 0.0;        // shear modulus, Pa
  double T = 0.0;        // maximum hydrostatic tension, Pa

  // sigma_HEL = 1.5 (HEL - P_HEL): the equivalent stress at the HEL (uniaxial strain, elastic:
  // HEL = P_HEL + 2/3 sigma_HEL).
  double sigma_hel() const { return 1.5 * (HEL - PHEL); }

  // Reads every parameter from a resolved set and checks it; throws InputError "NAME: reason".
  static Jh2Parameters from(const ParameterSet& values);
  // The checks alone (the same as `from`).
  void validate() const;
};

// The constants of the update's hot path, computed once from the parameters.
Jh2Constants jh2_constants(const Jh2Parameters& p);


class Jh2Model final : public Model {
 public:
  explicit Jh2Model(const Jh2Parameters& p);

  std::string_view name() const override { return "jh2"; }
  double reference_density() const override { return p_.density; }
  double bulk_modulus() const override { return p_.K1; }
  double shear_modulus() const override { return p_.G; }
  double reference_sound_speed() const override;
  const Jh2Parameters& parameters() const { return p_; }
  // K1 = bulk, G = shear, ρ0 = density, and K2, K3 scaled by bulk / K1 (the EOS keeps its shape);
  // the strength and damage constants kept.
  std::unique_ptr<Model> with_moduli(double bulk, double shear, double density) const override;

  // sigma_y of step 6 at the state's pressure and damage, with the rate factor of d; 0 if failed.
  double strength(const PointState& state, const SymTensor3& rate_of_deformation) const override;

  // The SPEC's 11 steps (jh2_point_update, material/jh2_point.hpp); allocation-free. A point already
  // failed, or failing in tension at step 2, skips steps 3-9 and reports strength 0.
  PointUpdate update(PointState& state, const PointIncrement& increment) const override;

  // The POD form of the parameters that the shared update takes (material/jh2_point.hpp).
  const Jh2Constants& constants() const { return c_; }
  // `update` is Jh2Point's, which the GPU backend runs.
  std::optional<DevicePoint> device_point() const override { return DevicePoint::of<Jh2Point>(c_); }

 private:
  Jh2Parameters p_;
  Jh2Constants c_;
};

// The registry entry ("jh2"): the 19 parameters, the presets sic_matrix and sic_fiber, the factory.
ModelDescription describe_jh2();

}  // namespace scribesph::material
