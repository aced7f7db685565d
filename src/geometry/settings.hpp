#pragma once
// The settings the geometry builders take, as plain data in SI: the fibres and pores of the
// workpiece ([workpiece.fibers], [workpiece.porosity]) and the grain ([tool]: its shape and depth),
// with the meaning of every field in docs/case-file.md. setup/case.hpp gathers them into a Case; they
// live here so that geometry needs nothing of the layers above it.
#include <array>
#include <optional>
#include <string>

#include "core/vec3.hpp"
#include "geometry/grain_shape_list.hpp"

namespace scribesph::geometry {

enum class FiberOrientation { transversal, normal, longitudinal, vector };
enum class FiberPacking { square, hexagonal };

struct FiberSettings {
  std::string material;
  double diameter = 15e-6;
  double pitch = 17e-6;
  FiberOrientation orientation = FiberOrientation::transversal;
  Vec3 axis{0.0, 1.0, 0.0};  // unit vector along the fibre axes (set for every orientation)
  FiberPacking packing = FiberPacking::square;
  std::array<double, 2> offset{0.0, 0.0};  // m, shift of the fibre array in its cross-section plane

  friend bool operator==(const FiberSettings&, const FiberSettings&) = default;
};

enum class PoreLocation { matrix, interface, anywhere };

struct PorositySettings {
  double volume_fraction = 0.0;
  double pore_diameter = 3e-6;
  unsigned long long seed = 1;
  PoreLocation location = PoreLocation::anywhere;

  friend bool operator==(const PorositySettings&, const PorositySettings&) = default;
};

// Particle positions displaced off the lattice ([workpiece.jitter], docs/studies.md, "Ensembles"):
// each component by a uniform random fraction in [-amplitude, amplitude] of the particle's own
// spacing, drawn from a hash of `seed` and the particle's place in the block (not from a stream), so
// the displacement of a particle does not depend on the thread or rank count. A realisation of the
// same case that differs only at round-off level and above: an ensemble's third source of scatter.
struct JitterSettings {
  double amplitude = 0.0;  // fraction of the spacing, [0, max_jitter]
  unsigned long long seed = 1;

  friend bool operator==(const JitterSettings&, const JitterSettings&) = default;
};
inline constexpr double max_jitter = 0.3;
// The amplitude studies' ensembles use unless told (docs/studies.md, "The jitter amplitude";
// scribesph verify --only jitter_bar measures what it changes).
inline constexpr double recommended_jitter = 0.01;

// A graded block ([workpiece.grading], docs/grading.md): levels of cubic lattices doubling the
// spacing outward from a fine box. levels = 1 is the uniform block. The fine box defaults to the
// grain's swept volume over the run grown by `margin` (setup/grading.hpp), the margin to
// `default_margin_smoothing_lengths` fine smoothing lengths.
struct GradingSettings {
  int levels = 1;
  std::optional<Vec3> fine_min, fine_max;  // m, block coordinates; both or neither
  std::optional<double> margin;            // m
  int layers = 4;                          // each level's own layers around the next finer one

  friend bool operator==(const GradingSettings&, const GradingSettings&) = default;
};
inline constexpr double default_margin_smoothing_lengths = 3.0;

// The grain's shape: which shape and its own keys' values (geometry/grain_shape_list.hpp), and how
// deep it is set (the default heights of the shapes follow the depth). setup::GrainSettings adds the
// path, the motion and the contact to them.
struct GrainShapeSettings {
  GrainShapeParameters shape;          // the first shape of the list (tetra) unless set
  double depth_of_cut = 10e-6;
  std::optional<Vec3> start;           // reference point at t = 0; overrides depth_of_cut, start_gap

  friend bool operator==(const GrainShapeSettings&, const GrainShapeSettings&) = default;
};

}  // namespace scribesph::geometry
