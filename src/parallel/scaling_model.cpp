#include "parallel/scaling_model.hpp"

#include <algorithm>
#include <cmath>

namespace scribesph::parallel {
namespace {

void cut(const CellBox& box, int first, int ranks, std::vector<CellBox>& cells) {
  if (ranks == 1) {
    cells[static_cast<std::size_t>(first)] = box;
    return;
  }
  const Vec3 extent = box.hi - box.lo;
  int axis = 0;  // the longest, the lowest of equals (as Partition::bisect)
  for (int k = 1; k < 3; ++k)
    if (extent[k] > extent[axis]) axis = k;
  const int low_ranks = ranks / 2;
  const double at = box.lo[axis] + extent[axis] * low_ranks / ranks;
  CellBox low = box, high = box;
  low.hi[axis] = at;
  high.lo[axis] = at;
  cut(low, first, low_ranks, cells);
  cut(high, first + low_ranks, ranks - low_ranks, cells);
}

// The area of {x, y >= 0, x^2 + y^2 < R^2, x < a, y < b}.
double clipped_quarter_disc(double R, double a, double b) {
  if (R <= 0.0 || a <= 0.0 || b <= 0.0) return 0.0;
  const auto F = [R](double x) { return 0.5 * (x * std::sqrt(std::max(R * R - x * x, 0.0)) + R * R * std::asin(x / R)); };
  const double top = std::min(a, R);
  const double x0 = std::min(std::sqrt(std::max(R * R - b * b, 0.0)), top);  // below x0 the disc is above b
  return b * x0 + F(top) - F(x0);
}

// The volume of {x, y, z >= 0, |(x, y, z)| < R, x < a, y < b, z < c}: the clipped discs over z
// (Simpson's rule; the corners are a small part of a halo).
double clipped_eighth_ball(double R, double a, double b, double c) {
  const double top = std::min(c, R);
  if (top <= 0.0) return 0.0;
  constexpr int n = 64;
  const double h = top / n;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double z = k * h;
    const double w = k == 0 || k == n ? 1.0 : k % 2 ? 4.0 : 2.0;
    sum += w * clipped_quarter_disc(std::sqrt(std::max(R * R - z * z, 0.0)), a, b);
  }
  return sum * h / 3.0;
}

}  // namespace

std::vector<CellBox> continuum_cut(const Vec3& lo, const Vec3& hi, int ranks) {
  std::vector<CellBox> cells(static_cast<std::size_t>(std::max(ranks, 1)));
  cut({lo, hi}, 0, std::max(ranks, 1), cells);
  return cells;
}

double halo_volume(const CellBox& cell, const CellBox& block, double r) {
  // Room beyond each face, up to r: [axis][0] below, [axis][1] above.
  double room[3][2];
  Vec3 size = cell.hi - cell.lo;
  for (int k = 0; k < 3; ++k) {
    room[k][0] = std::clamp(cell.lo[k] - block.lo[k], 0.0, r);
    room[k][1] = std::clamp(block.hi[k] - cell.hi[k], 0.0, r);
  }
  double v = 0.0;
  // Slabs over the faces.
  for (int k = 0; k < 3; ++k) {
    const double area = size[(k + 1) % 3] * size[(k + 2) % 3];
    v += area * (room[k][0] + room[k][1]);
  }
  // Quarter cylinders along the edges.
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    for (int sa = 0; sa < 2; ++sa)
      for (int sb = 0; sb < 2; ++sb) v += size[k] * clipped_quarter_disc(r, room[a][sa], room[b][sb]);
  }
  // Eighth balls at the corners.
  for (int sx = 0; sx < 2; ++sx)
    for (int sy = 0; sy < 2; ++sy)
      for (int sz = 0; sz < 2; ++sz) v += clipped_eighth_ball(r, room[0][sx], room[1][sy], room[2][sz]);
  return v;
}

ScalingEstimate estimate_scaling(const ScalingInputs& in, int ranks, int threads) {
  ScalingEstimate e;
  e.ranks = std::max(ranks, 1);
  e.threads = std::max(threads, 1);
  const CellBox block{in.block_lo, in.block_hi};
  const Vec3 size = in.block_hi - in.block_lo;
  const double volume = size.x * size.y * size.z;
  const double density = in.particles / volume;
  const std::vector<CellBox> cells = continuum_cut(in.block_lo, in.block_hi, e.ranks);
  double halo_sum = 0.0, busiest = 0.0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const double halo = e.ranks > 1 ? density * halo_volume(cells[i], block, in.list_radius) : 0.0;
    int neighbours = 0;
    for (std::size_t j = 0; j < cells.size(); ++j) {
      if (j == i) continue;
      // Box-to-box distance: the same test as Partition::parts_near, for the nearest points.
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double gap = std::max({cells[j].lo[k] - cells[i].hi[k], cells[i].lo[k] - cells[j].hi[k], 0.0});
        d2 += gap * gap;
      }
      if (d2 < in.list_radius * in.list_radius) ++neighbours;
    }
    halo_sum += halo;
    e.max_halo = std::max(e.max_halo, halo);
    e.max_neighbours = std::max(e.max_neighbours, neighbours);
    const Vec3 c = cells[i].hi - cells[i].lo;
    busiest = std::max(busiest, density * c.x * c.y * c.z);
  }
  e.mean_halo = halo_sum / e.ranks;
  e.owned_per_rank = in.particles / e.ranks;
  const double rate = in.rate_per_thread * e.threads;
  e.compute_s_per_step = rate > 0.0 ? busiest / rate : 0.0;
  if (e.ranks > 1) {
    e.halo_s_per_step = 2.0 * e.max_neighbours * in.latency_s +
                        e.max_halo * in.halo_bytes_per_particle / in.bandwidth_bytes_per_s;
    e.collectives_s_per_step = in.reductions_per_step * in.latency_s * std::ceil(std::log2(e.ranks));
  }
  e.wall_s = in.steps * (e.compute_s_per_step + e.halo_s_per_step + e.collectives_s_per_step);
  const double serial = in.rate_per_thread > 0.0 ? in.particles * in.steps / in.rate_per_thread : 0.0;
  e.efficiency = e.wall_s > 0.0 ? serial / (e.wall_s * e.ranks * e.threads) : 1.0;
  e.setup_bytes_per_rank = in.model_bytes;
  e.running_bytes_per_rank = (e.owned_per_rank + e.max_halo) * in.bytes_per_particle;
  return e;
}

}  // namespace scribesph::parallel
