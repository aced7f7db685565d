#pragma once
// The [solver] section of a case as plain data, in SI (docs/case-file.md): what the case reader
// fills and solver_parameters() (sph/solver.hpp) turns into the solver's parameters. Kept apart from
// the solver so that setup/case.hpp can hold it without the solver's headers.
#include <optional>

namespace scribesph::sph {

enum class KernelKind { wendland_c2, cubic_spline };
enum class FailureMode { erode, fluid };

struct SolverSettings {
  KernelKind kernel = KernelKind::wendland_c2;
  double smoothing_factor = 1.3;  // h = smoothing_factor * spacing
  double cfl = 0.55;              // 0.8 x the measured stability limit 0.6875 (docs/stability.md)
  FailureMode failure = FailureMode::erode;
  double viscosity_alpha = 1.0;      // Monaghan artificial viscosity, linear term
  double viscosity_beta = 2.0;       // quadratic term
  double artificial_stress = 0.3;    // Gray-Monaghan epsilon; 0 switches it off
  // Verlet skin as a fraction of the support radius 2h. 0.08: with h = 1.3 Δp the list radius
  // 2.81 Δp stays inside the lattice shell at √8 Δp = 2.83 Δp, 12 neighbours that the support never
  // reaches (0.1 listed them: 86 entries a particle on the 46³ benchmark block instead of 75);
  // measured 5 % faster end to end
  // on the impact benchmark despite the more frequent rebuilds (docs/performance.md).
  double neighbour_skin = 0.08;
  double max_speed_factor = 1.0;     // blow-up if a particle is faster than this times the sound speed

  friend bool operator==(const SolverSettings&, const SolverSettings&) = default;
};

// Instruction set of the pair loops (sph/pair_sums.hpp).
enum class SimdIsa { sse2, avx2, avx512 };

// The one set of parameters every stepper reads (the CPU solver, and the GPU backend through
// gpu::BackendInput): the case's [solver] settings as the case reader filled them, and what the
// set-up adds (sph::solver_parameters).
struct SolverParameters : SolverSettings {
  double spacing = 1e-6;          // initial particle spacing Δp, m (workpiece.spacing)
  double min_dt_fraction = 1e-3;  // blow-up: dt below this fraction of the first step's dt
  // Instruction set of the pair loops; unset: the widest the CPU has. Every choice gives the same
  // bits; tests set it to compare them.
  std::optional<SimdIsa> simd;
};

// The list radius of a particle of smoothing length h, 2 h (1 + skin): its support plus the skin.
// One expression for the CPU solver's lists, the halos (parallel/decomposition) and the GPU backend.
inline double list_radius_of(const SolverParameters& parameters, double h) {
  const double support = 2.0 * h;
  return support + parameters.neighbour_skin * support;
}

}  // namespace scribesph::sph
