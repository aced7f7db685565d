#pragma once
// The groove a run leaves (docs/outputs.md, "groove.csv"): the free surface across the grain's path
// at three stations along it, and how deep the damage reaches below it, as a confocal cross-section
// of the paper's Fig. 4 would show them.
//
// The stations lie at 1/4, 1/2 and 3/4 of the segment that the grain's reference point (its lowest
// point: setup/grain.hpp) swept over the block in the horizontal plane, from its position at t = 0 to
// the end, clipped to the block's x–y extent (an indentation: the one point, three times). At each,
// the live (not eroded) particles within one fine spacing of the station along the path are binned
// across it, one fine spacing a bin; in each bin
//   surface depth = −max (z_i + s_i / 2)                        (0: the original surface; < 0: pile-up)
//   damaged depth = −min (z_i − s_i / 2) over D_i ≥ damage_threshold (empty where none is damaged)
// with s_i the particle's own spacing (a graded block's coarse cubes reach further).
#include <string>
#include <vector>

#include "core/vec3.hpp"
#include "sph/particles.hpp"

namespace scribesph::driver {

inline constexpr double groove_damage_threshold = 0.5;  // D at which a particle counts as damaged
inline constexpr double groove_fractions[] = {0.25, 0.5, 0.75};

struct GrooveStation {
  Vec3 point;   // on the path, z = 0
  Vec3 along;   // horizontal unit vector along the path (+x when the path has no horizontal extent)
  Vec3 across;  // horizontal unit vector across it: along rotated by +90° about z
};

// The stations of the segment start → end (horizontal parts) clipped to [0, lx] × [−ly/2, ly/2].
// Empty when the segment misses the block.
std::vector<GrooveStation> groove_stations(const Vec3& start, const Vec3& end, double lx, double ly);

// One station's bins: w_i = (first + i) · spacing across the path; surface[i] and damaged[i] hold
// max (z + s/2) and max (−(z − s/2)) (so that processes reduce both with a max), −inf when empty.
struct GrooveBins {
  GrooveStation station;
  double spacing = 0.0;
  long first = 0;
  std::vector<double> surface, damaged;
};

// The bins of particles [0, count) at `station`, spanning `half_width` on either side of the path;
// `spacing` is the fine spacing, `fine_h` its smoothing length (s_i = spacing · h_i / fine_h).
GrooveBins groove_bins(const sph::Particles& p, std::size_t count, const GrooveStation& station, double spacing,
                       double fine_h, double half_width);

struct GrooveFigures {
  double width = 0.0;          // m, across the bins whose surface is at least spacing/2 below z = 0
  double depth = 0.0;          // m, the largest surface depth
  double area = 0.0;           // m², Σ max(surface depth, 0) · spacing
  double damaged_depth = 0.0;  // m, the largest damaged depth (0 without damage)
};
GrooveFigures groove_figures(const GrooveBins& bins);

// groove.csv: station, x_m, y_m, across_m, surface_depth_m, damaged_depth_m (a row per non-empty bin).
std::string groove_csv(const std::vector<GrooveBins>& stations);

}  // namespace scribesph::driver
