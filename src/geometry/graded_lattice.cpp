#include "geometry/graded_lattice.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <fmt/format.h>

#include "core/error.hpp"

namespace scribesph::geometry {
namespace {

using Index = std::array<std::int64_t, 3>;  // i (from the front), j (from the left), d (down from the top)

// A half-open box of fine indices.
struct Box {
  Index lo{}, hi{};
};

std::int64_t floor_to(std::int64_t v, std::int64_t m) {
  const std::int64_t q = v >= 0 ? v / m : -((-v + m - 1) / m);
  return q * m;
}
std::int64_t ceil_to(std::int64_t v, std::int64_t m) { return -floor_to(-v, m); }

Box snap_out(Box b, std::int64_t m) {
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = floor_to(b.lo[a], m);
    b.hi[a] = ceil_to(b.hi[a], m);
  }
  return b;
}

Box grow(Box b, std::int64_t by) {
  for (int a = 0; a < 3; ++a) {
    b.lo[a] -= by;
    b.hi[a] += by;
  }
  return b;
}

bool intersects(const Box& b, const Index& o, std::int64_t side) {
  for (int a = 0; a < 3; ++a)
    if (o[a] + side <= b.lo[a] || o[a] >= b.hi[a]) return false;
  return true;
}

class Layout {
 public:
  Layout(const Index& n, std::vector<Box> regions) : n_(n), regions_(std::move(regions)) {}

  // The cubes of `level` at `o` and below it: the cube itself where it lies in the block and
  // outside the next finer region, else its eight children.
  void emit(int level, const Index& o, std::vector<GradedCell>& out) const {
    const std::int64_t side = std::int64_t{1} << level;
    for (int a = 0; a < 3; ++a)
      if (o[a] >= n_[a]) return;
    bool inside = true;
    for (int a = 0; a < 3; ++a) inside = inside && o[a] + side <= n_[a];
    if (level == 0 || (inside && !intersects(regions_[static_cast<std::size_t>(level - 1)], o, side))) {
      out.push_back({static_cast<std::uint32_t>(o[0]), static_cast<std::uint32_t>(o[1]),
                     static_cast<std::uint32_t>(o[2]), static_cast<std::uint8_t>(level)});
      return;
    }
    const std::int64_t half = side / 2;
    for (int c = 0; c < 8; ++c) emit(level - 1, {o[0] + (c & 1) * half, o[1] + ((c >> 1) & 1) * half,
                                                 o[2] + ((c >> 2) & 1) * half}, out);
  }

 private:
  Index n_;
  std::vector<Box> regions_;  // R_0 .. R_{L-1}
};

// The level of the cube covering each fine cell, to find neighbours more than one level finer.
class LevelGrid {
 public:
  explicit LevelGrid(const Index& n)
      : n_(n), level_(static_cast<std::size_t>(n[0] * n[1] * n[2]), std::uint8_t{0}) {}

  void fill(const GradedCell& c) {
    const std::int64_t side = std::int64_t{1} << c.level;
    for (std::int64_t d = c.d; d < c.d + side; ++d)
      for (std::int64_t j = c.j; j < c.j + side; ++j)
        for (std::int64_t i = c.i; i < c.i + side; ++i) level_[at(i, j, d)] = c.level;
  }

  // Whether a fine cell just outside the cube (across a face, an edge or a corner), inside the
  // block, belongs to a cube finer than `level` - 1.
  bool has_much_finer_neighbour(const GradedCell& c) const {
    const std::int64_t side = std::int64_t{1} << c.level;
    const Index lo{std::int64_t{c.i} - 1, std::int64_t{c.j} - 1, std::int64_t{c.d} - 1};
    const Index hi{std::int64_t{c.i} + side, std::int64_t{c.j} + side, std::int64_t{c.d} + side};
    const int finest_allowed = c.level - 1;
    for (std::int64_t d = std::max<std::int64_t>(lo[2], 0); d <= std::min(hi[2], n_[2] - 1); ++d) {
      for (std::int64_t j = std::max<std::int64_t>(lo[1], 0); j <= std::min(hi[1], n_[1] - 1); ++j) {
        const bool inner = d > lo[2] && d < hi[2] && j > lo[1] && j < hi[1];
        for (std::int64_t i = std::max<std::int64_t>(lo[0], 0); i <= std::min(hi[0], n_[0] - 1); ++i) {
          if (inner && i > lo[0] && i < hi[0]) {
            i = hi[0] - 1;  // the cube's own cells: jump to the far side
            continue;
          }
          if (level_[at(i, j, d)] < finest_allowed) return true;
        }
      }
    }
    return false;
  }

 private:
  std::size_t at(std::int64_t i, std::int64_t j, std::int64_t d) const {
    return static_cast<std::size_t>(i + n_[0] * (j + n_[1] * d));
  }
  Index n_;
  std::vector<std::uint8_t> level_;
};

// The fine cells the box [lo, hi] (m) overlaps, clamped to the block; empty if none.
Box fine_box(const Lattice& l, const Vec3& lo, const Vec3& hi) {
  const double s = l.spacing;
  const double y0 = 0.5 * static_cast<double>(l.ny) * s;  // the left face is at y = -y0
  const double eps = 1e-9;
  auto first = [&](double v) { return static_cast<std::int64_t>(std::floor(v / s + eps)); };
  auto past = [&](double v) { return static_cast<std::int64_t>(std::ceil(v / s - eps)); };
  Box b{{first(lo.x), first(lo.y + y0), first(-hi.z)}, {past(hi.x), past(hi.y + y0), past(-lo.z)}};
  const Index n{static_cast<std::int64_t>(l.nx), static_cast<std::int64_t>(l.ny), static_cast<std::int64_t>(l.nz)};
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::clamp<std::int64_t>(b.lo[a], 0, n[a]);
    b.hi[a] = std::clamp<std::int64_t>(b.hi[a], 0, n[a]);
  }
  return b;
}

// The balance pass: splits any cube with a neighbour two or more levels finer, until none has. The
// splits are monotone (a cube is split only when the current cubes require it), so the result is the
// least balanced refinement, whatever the order.
void balance(const Index& n, std::vector<GradedCell>& cells) {
  LevelGrid grid(n);
  for (const GradedCell& c : cells) grid.fill(c);
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<GradedCell> next;
    next.reserve(cells.size());
    for (const GradedCell& c : cells) {
      if (c.level < 2 || !grid.has_much_finer_neighbour(c)) {
        next.push_back(c);
        continue;
      }
      const std::uint32_t half = std::uint32_t{1} << (c.level - 1);
      for (std::uint32_t k = 0; k < 8; ++k) {
        const GradedCell child{c.i + (k & 1u) * half, c.j + ((k >> 1) & 1u) * half, c.d + ((k >> 2) & 1u) * half,
                               static_cast<std::uint8_t>(c.level - 1)};
        grid.fill(child);
        next.push_back(child);
      }
      changed = true;
    }
    cells.swap(next);
  }
}

// The settings' errors, naming their keys.
void check_settings(const Lattice& fine, int levels, const Vec3& fine_min, const Vec3& fine_max, int layers) {
  if (levels < 1) throw InputError(fmt::format("workpiece.grading.levels: {} is below 1", levels));
  if (layers < 2) {
    throw InputError(fmt::format(
        "workpiece.grading.layers: {} is below 2 (a particle's support must not reach two levels away)", layers));
  }
  const std::size_t thinnest = std::min({fine.nx, fine.ny, fine.nz});
  if (levels > 31 || (std::size_t{1} << (levels - 1)) > thinnest) {
    throw InputError(fmt::format(
        "workpiece.grading.levels: {} levels make the coarsest cubes {:g} um across, more than the block's "
        "thinnest side ({:g} um)",
        levels, std::ldexp(fine.spacing, std::min(levels - 1, 60)) * 1e6,
        static_cast<double>(thinnest) * fine.spacing * 1e6));
  }
  if (!(fine_min.x <= fine_max.x && fine_min.y <= fine_max.y && fine_min.z <= fine_max.z)) {
    throw InputError("workpiece.grading.fine_min: not below workpiece.grading.fine_max in every component");
  }
  const Box r = fine_box(fine, fine_min, fine_max);
  for (int a = 0; a < 3; ++a) {
    if (r.lo[a] >= r.hi[a]) {
      throw InputError(fmt::format(
          "workpiece.grading.fine_min: the fine box [{:g}, {:g}, {:g}] .. [{:g}, {:g}, {:g}] um holds no cell of "
          "the block",
          fine_min.x * 1e6, fine_min.y * 1e6, fine_min.z * 1e6, fine_max.x * 1e6, fine_max.y * 1e6,
          fine_max.z * 1e6));
    }
  }
}

}  // namespace

double GradedLattice::spacing(int level) const { return std::ldexp(fine.spacing, level); }

Vec3 GradedLattice::centre(const GradedCell& c) const {
  const double side = std::ldexp(1.0, c.level);
  const double s = fine.spacing;
  // The cube's lowest fine layer counted from the bottom, as geometry::Lattice counts k.
  const double k = static_cast<double>(fine.nz) - static_cast<double>(c.d) - side;
  // At level 0 the same operations as Lattice::position (0.5 * 1 is exactly 0.5).
  return {(static_cast<double>(c.i) + 0.5 * side) * s,
          (static_cast<double>(c.j) + 0.5 * side - 0.5 * static_cast<double>(fine.ny)) * s,
          (k + 0.5 * side - static_cast<double>(fine.nz)) * s};
}

GradedLattice make_graded_lattice(const Lattice& fine, int levels, const Vec3& fine_min, const Vec3& fine_max,
                                  int layers) {
  check_settings(fine, levels, fine_min, fine_max, layers);
  const Index n{static_cast<std::int64_t>(fine.nx), static_cast<std::int64_t>(fine.ny),
                static_cast<std::int64_t>(fine.nz)};
  Box r = fine_box(fine, fine_min, fine_max);
  GradedLattice g;
  g.fine = fine;
  g.levels = levels;
  const int coarsest = levels - 1;
  std::vector<Box> regions;
  r = snap_out(r, 2);
  for (int l = 0; l < coarsest; ++l) {
    if (l > 0) r = snap_out(grow(r, std::int64_t{layers} << l), std::int64_t{2} << l);
    regions.push_back(r);
  }
  const Layout layout(n, regions);
  const std::int64_t side = std::int64_t{1} << coarsest;
  for (std::int64_t d = 0; d < n[2]; d += side)
    for (std::int64_t j = 0; j < n[1]; j += side)
      for (std::int64_t i = 0; i < n[0]; i += side) layout.emit(coarsest, {i, j, d}, g.cells);

  if (coarsest >= 2) balance(n, g.cells);

  // The uniform lattice's order: the lowest fine layer from the bottom, then j, then i.
  auto key = [&](const GradedCell& c) {
    const std::int64_t bottom = n[2] - std::int64_t{c.d} - (std::int64_t{1} << c.level);
    return std::make_tuple(bottom, c.j, c.i);
  };
  std::sort(g.cells.begin(), g.cells.end(), [&](const GradedCell& a, const GradedCell& b) { return key(a) < key(b); });
  g.cells_per_level.assign(static_cast<std::size_t>(levels), 0);
  for (const GradedCell& c : g.cells) ++g.cells_per_level[c.level];
  return g;
}

}  // namespace scribesph::geometry
