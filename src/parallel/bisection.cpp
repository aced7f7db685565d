#include "parallel/bisection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scribesph::parallel {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// A cut between the sorted coordinates a < b: x < cut holds for a, not for b.
double cut_between(double a, double b) {
  const double mid = 0.5 * (a + b);
  return mid > a ? mid : b;
}

// A cut for a node without particles: anywhere inside its box.
double cut_inside(double lo, double hi) {
  if (std::isfinite(lo) && std::isfinite(hi)) return cut_between(lo, hi);
  if (std::isfinite(lo)) return lo + 1.0;
  if (std::isfinite(hi)) return hi - 1.0;
  return 0.0;
}

// The axis of the particles' longest extent (the lowest of equals; 0 without particles).
int longest_axis(const std::vector<std::size_t>& particles, std::span<const Vec3> positions) {
  Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
  for (const std::size_t i : particles) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], positions[i][k]);
      hi[k] = std::max(hi[k], positions[i][k]);
    }
  }
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
  return axis;
}

}  // namespace

double distance2(const Box& box, const Vec3& x) {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max({box.lo[k] - x[k], 0.0, x[k] - box.hi[k]});
    d2 += d * d;
  }
  return d2;
}

Partition Partition::bisect(std::span<const Vec3> positions, int parts, std::span<const double> weights) {
  Partition p;
  p.cells_.resize(static_cast<std::size_t>(std::max(parts, 1)));
  std::vector<std::size_t> all(positions.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  p.build(all, positions, weights, Box{{-inf, -inf, -inf}, {inf, inf, inf}}, 0, std::max(parts, 1));
  return p;
}

int Partition::build(std::vector<std::size_t>& particles, std::span<const Vec3> positions,
                     std::span<const double> weights, const Box& box, int first_part, int parts) {
  const int node = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{box});
  if (parts == 1) {
    nodes_[node].part = first_part;
    cells_[static_cast<std::size_t>(first_part)] = box;
    return node;
  }
  const int low_parts = parts / 2;
  const int axis = longest_axis(particles, positions);
  // Sorted by the coordinate, ties by index: the same cut on every process.
  std::sort(particles.begin(), particles.end(), [&](std::size_t a, std::size_t b) {
    const double xa = positions[a][axis], xb = positions[b][axis];
    return xa < xb || (xa == xb && a < b);
  });
  const std::size_t n = particles.size();
  const auto coordinate = [&](std::size_t k) { return positions[particles[k]][axis]; };
  const auto between_planes = [&](std::size_t k) { return k == 0 || k == n || coordinate(k - 1) < coordinate(k); };
  // The boundary between planes nearest to the share of the low side (rounded to nearest).
  std::size_t target = (2 * n * static_cast<std::size_t>(low_parts) + static_cast<std::size_t>(parts)) /
                       (2 * static_cast<std::size_t>(parts));
  if (!weights.empty() && n > 0) {
    // By weight: the first k whose prefix reaches the low side's share, or k - 1 if nearer.
    double total = 0.0;
    for (const std::size_t i : particles) total += weights[i];
    const double share = total * low_parts / parts;
    double prefix = 0.0;
    std::size_t k = 0;
    while (k < n && prefix + weights[particles[k]] <= share) prefix += weights[particles[k++]];
    target = k < n && share - prefix > prefix + weights[particles[k]] - share ? k + 1 : k;
  }
  std::size_t split = target;
  for (std::size_t d = 0; d <= n; ++d) {
    if (d <= target && between_planes(target - d)) { split = target - d; break; }
    if (target + d <= n && between_planes(target + d)) { split = target + d; break; }
  }
  double cut = 0.0;
  if (n == 0) cut = cut_inside(box.lo[axis], box.hi[axis]);
  else if (split == 0) cut = coordinate(0);  // every particle on the high side
  else if (split == n) cut = std::nextafter(coordinate(n - 1), inf);
  else cut = cut_between(coordinate(split - 1), coordinate(split));

  Box low_box = box, high_box = box;
  low_box.hi[axis] = cut;
  high_box.lo[axis] = cut;
  std::vector<std::size_t> low(particles.begin(), particles.begin() + static_cast<std::ptrdiff_t>(split));
  std::vector<std::size_t> high(particles.begin() + static_cast<std::ptrdiff_t>(split), particles.end());
  particles.clear();
  particles.shrink_to_fit();
  const int low_node = build(low, positions, weights, low_box, first_part, low_parts);
  const int high_node = build(high, positions, weights, high_box, first_part + low_parts, parts - low_parts);
  Node& me = nodes_[static_cast<std::size_t>(node)];
  me.axis = axis;
  me.cut = cut;
  me.low = low_node;
  me.high = high_node;
  return node;
}

int Partition::owner(const Vec3& x) const {
  int node = 0;
  while (nodes_[static_cast<std::size_t>(node)].axis >= 0) {
    const Node& n = nodes_[static_cast<std::size_t>(node)];
    node = x[n.axis] < n.cut ? n.low : n.high;
  }
  return nodes_[static_cast<std::size_t>(node)].part;
}

void Partition::parts_near(const Vec3& x, double radius, int except, std::vector<int>& out) const {
  out.clear();
  near(0, x, radius * radius, except, out);
}

// In-order descent: the leaves come in ascending part order. A node's box holds its leaves' boxes,
// so its distance is never above theirs (also when rounded): pruning by it loses no leaf.
void Partition::near(int node, const Vec3& x, double radius2, int except, std::vector<int>& out) const {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  if (!(distance2(n.box, x) < radius2)) return;
  if (n.axis < 0) {
    if (n.part != except) out.push_back(n.part);
    return;
  }
  near(n.low, x, radius2, except, out);
  near(n.high, x, radius2, except, out);
}

}  // namespace scribesph::parallel
