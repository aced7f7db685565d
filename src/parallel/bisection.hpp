#pragma once
// Recursive coordinate bisection (docs/mpi.md): the cells of a domain decomposition, one per
// process. A node holding the particles of P processes is cut across the longest extent of its
// particles' bounding box, at the plane that leaves floor(P/2)/P of them (or of their weight) on the low side (as near as
// the planes of equal coordinates allow: particles sharing the coordinate stay on one side), and the
// two halves are cut again until every node holds one process. Counting particles rather than
// volume keeps fibres, pores and empty space from unbalancing the cut. The root is all of space, so
// the cells cover every position, also of particles that fly off the block.
#include <cstddef>
#include <span>
#include <vector>

#include "core/vec3.hpp"

namespace scribesph::parallel {

// An axis-aligned box [lo, hi) per axis; its faces may be at infinity.
struct Box {
  Vec3 lo, hi;
  bool contains(const Vec3& x) const {
    return x.x >= lo.x && x.x < hi.x && x.y >= lo.y && x.y < hi.y && x.z >= lo.z && x.z < hi.z;
  }
};

// Squared distance from x to the box (0 inside). Rounding is monotonic, so for x_i in the box it is
// never above the rounded |x_j - x_i|^2 of the neighbour search: a halo chosen with it holds every
// neighbour the lists find.
double distance2(const Box& box, const Vec3& x);

class Partition {
 public:
  // The cells of `parts` processes over the particles at `positions` (parts >= 1). With `weights`
  // (one per particle, positive) the cuts share out the weight instead of the count: a
  // re-balancing by measured cost.
  static Partition bisect(std::span<const Vec3> positions, int parts, std::span<const double> weights = {});

  int parts() const { return static_cast<int>(cells_.size()); }
  const Box& cell(int part) const { return cells_[static_cast<std::size_t>(part)]; }
  // The part whose cell holds x.
  int owner(const Vec3& x) const;
  // The parts other than `except` whose cells lie at a distance below `radius` from x, in
  // ascending order, into `out` (cleared first).
  void parts_near(const Vec3& x, double radius, int except, std::vector<int>& out) const;

 private:
  struct Node {
    Box box;
    int axis = -1;       // -1: a leaf
    double cut = 0.0;    // x[axis] < cut: the low child
    int low = -1, high = -1;
    int part = -1;       // a leaf's part
  };
  int build(std::vector<std::size_t>& particles, std::span<const Vec3> positions, std::span<const double> weights,
            const Box& box, int first_part, int parts);
  void near(int node, const Vec3& x, double radius2, int except, std::vector<int>& out) const;

  std::vector<Node> nodes_;  // nodes_[0] is the root
  std::vector<Box> cells_;
};

}  // namespace scribesph::parallel
