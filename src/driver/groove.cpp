#include "driver/groove.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace scribesph::driver {
namespace {

constexpr double empty = -std::numeric_limits<double>::infinity();

// The part [t0, t1] of a + t (b − a), t in [0, 1], inside lo <= x <= hi (Liang–Barsky, one axis).
bool clip(double a, double b, double lo, double hi, double& t0, double& t1) {
  const double d = b - a;
  if (d == 0.0) return a >= lo && a <= hi;
  double ta = (lo - a) / d, tb = (hi - a) / d;
  if (ta > tb) std::swap(ta, tb);
  t0 = std::max(t0, ta);
  t1 = std::min(t1, tb);
  return t0 <= t1;
}

}  // namespace

std::vector<GrooveStation> groove_stations(const Vec3& start, const Vec3& end, double lx, double ly) {
  double t0 = 0.0, t1 = 1.0;
  if (!clip(start.x, end.x, 0.0, lx, t0, t1) || !clip(start.y, end.y, -0.5 * ly, 0.5 * ly, t0, t1)) return {};
  const Vec3 a{start.x + t0 * (end.x - start.x), start.y + t0 * (end.y - start.y), 0.0};
  const Vec3 b{start.x + t1 * (end.x - start.x), start.y + t1 * (end.y - start.y), 0.0};
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const Vec3 along = length > 0.0 ? Vec3{(b.x - a.x) / length, (b.y - a.y) / length, 0.0} : Vec3{1.0, 0.0, 0.0};
  std::vector<GrooveStation> out;
  for (const double f : groove_fractions) {
    out.push_back({{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), 0.0}, along, {-along.y, along.x, 0.0}});
  }
  return out;
}

GrooveBins groove_bins(const sph::Particles& p, std::size_t count, const GrooveStation& station, double spacing,
                       double fine_h, double half_width) {
  GrooveBins bins;
  bins.station = station;
  bins.spacing = spacing;
  const long n = static_cast<long>(std::ceil(half_width / spacing));
  bins.first = -n;
  bins.surface.assign(static_cast<std::size_t>(2 * n + 1), empty);
  bins.damaged = bins.surface;
  const long size = static_cast<long>(bins.surface.size());
  for (std::size_t i = 0; i < count; ++i) {
    if (p.is_eroded(i)) continue;
    // A particle stands for its cell, of its level's spacing (a graded block's coarse cubes are 2, 4,
    // ... fine spacings across): it is in the station's slab when its cell is, and in every bin whose
    // centre its cell covers, so that no bin across a coarse level sees only deeper cubes.
    const double half = 0.5 * spacing * p.smoothing_length[i] / fine_h;
    const Vec3 r = p.position[i] - station.point;
    if (std::abs(r.x * station.along.x + r.y * station.along.y) > std::max(spacing, half)) continue;
    const double w = r.x * station.across.x + r.y * station.across.y;
    long lo = std::lround(w / spacing), hi = lo;  // a fine particle: its nearest bin
    if (half > 0.5 * spacing * (1.0 + 1e-9)) {  // the bins whose centre is in [w - half, w + half)
      constexpr double snap = 1e-9;                // a cell edge on a bin centre, to round-off
      lo = static_cast<long>(std::ceil((w - half) / spacing - snap));
      hi = static_cast<long>(std::ceil((w + half) / spacing - snap)) - 1;
    }
    for (long k = std::max(lo - bins.first, 0L); k <= std::min(hi - bins.first, size - 1); ++k) {
      const auto u = static_cast<std::size_t>(k);
      bins.surface[u] = std::max(bins.surface[u], p.position[i].z + half);
      if (p.state[i].damage >= groove_damage_threshold) {
        bins.damaged[u] = std::max(bins.damaged[u], half - p.position[i].z);
      }
    }
  }
  return bins;
}

GrooveFigures groove_figures(const GrooveBins& bins) {
  GrooveFigures f;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < bins.surface.size(); ++i) {
    if (bins.surface[i] == empty) continue;
    const double depth = -bins.surface[i], w = static_cast<double>(bins.first + static_cast<long>(i)) * bins.spacing;
    f.depth = std::max(f.depth, depth);
    f.area += std::max(depth, 0.0) * bins.spacing;
    if (depth >= 0.5 * bins.spacing) lo = std::min(lo, w), hi = std::max(hi, w);
    if (bins.damaged[i] != empty) f.damaged_depth = std::max(f.damaged_depth, bins.damaged[i]);
  }
  if (hi >= lo) f.width = hi - lo + bins.spacing;
  return f;
}

std::string groove_csv(const std::vector<GrooveBins>& stations) {
  std::string out = "station,x_m,y_m,across_m,surface_depth_m,damaged_depth_m\n";
  for (std::size_t s = 0; s < stations.size(); ++s) {
    const GrooveBins& b = stations[s];
    for (std::size_t i = 0; i < b.surface.size(); ++i) {
      if (b.surface[i] == empty) continue;
      const double w = static_cast<double>(b.first + static_cast<long>(i)) * b.spacing;
      const Vec3 x = b.station.point + w * b.station.across;
      out += fmt::format("{},{},{},{},{},{}\n", s + 1, x.x, x.y, w, 0.0 - b.surface[i],
                         b.damaged[i] == empty ? std::string() : fmt::format("{}", b.damaged[i]));
    }
  }
  return out;
}

}  // namespace scribesph::driver
