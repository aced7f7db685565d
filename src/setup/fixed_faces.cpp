#include "setup/fixed_faces.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "contact/rigid_surface.hpp"
#include "core/error.hpp"
#include "setup/grain.hpp"

namespace scribesph::setup {
namespace {

struct FixedPoint {
  Vec3 x;
  std::uint8_t faces;
};

bool in_box(const Vec3& x, const Vec3& lo, const Vec3& hi) {
  return x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y && x.z >= lo.z && x.z <= hi.z;
}

// The outward normal of a face of the block.
Vec3 outward_normal(geometry::FaceBit face) {
  switch (face) {
    case geometry::face_top: return {0.0, 0.0, 1.0};
    case geometry::face_bottom: return {0.0, 0.0, -1.0};
    case geometry::face_front:
    case geometry::face_front_lower_half: return {-1.0, 0.0, 0.0};
    case geometry::face_back: return {1.0, 0.0, 0.0};
    case geometry::face_left: return {0.0, -1.0, 0.0};
    case geometry::face_right: return {0.0, 1.0, 0.0};
  }
  return {};
}

constexpr geometry::FaceBit faces[] = {geometry::face_back,   geometry::face_front, geometry::face_front_lower_half,
                                       geometry::face_bottom, geometry::face_left,  geometry::face_right,
                                       geometry::face_top};

// The face of `bits` whose clearance applies to a grain moving at v, and that clearance (m).
std::pair<geometry::FaceBit, double> governing_face(std::uint8_t bits, const Vec3& v, double spacing) {
  std::pair<geometry::FaceBit, double> best{geometry::face_top, -1.0};
  for (const geometry::FaceBit face : faces) {
    if (!(bits & face)) continue;
    const double c = (dot(v, outward_normal(face)) > 0.0 ? fixed_face_approach : fixed_face_touch) * spacing;
    if (c > best.second) best = {face, c};
  }
  return best;
}

// The lattice indices along one axis whose positions ((i + 0.5) spacing + origin) lie in [lo, hi],
// every `stride`-th of them from the first (and always the last), as [first, last] and stride.
struct IndexRange {
  std::size_t first = 1, last = 0, stride = 1;
  bool empty() const { return first > last; }
};

IndexRange index_range(double lo, double hi, double origin, double spacing, std::size_t n, std::size_t max_points) {
  IndexRange r;
  const double a = std::ceil((lo - origin) / spacing - 0.5), b = std::floor((hi - origin) / spacing - 0.5);
  if (!(a <= b) || b < 0.0 || a > static_cast<double>(n - 1)) return r;
  r.first = static_cast<std::size_t>(std::max(a, 0.0));
  r.last = static_cast<std::size_t>(std::min(b, static_cast<double>(n - 1)));
  r.stride = std::max<std::size_t>(1, (r.last - r.first) / max_points + 1);
  return r;
}

// The lattice points of the fixed faces of `mask` inside the box [lo, hi]: only the face layers are
// walked (a huge lattice has few of them in the box), at most max_points per axis of a face (a
// finer face is sampled at that stride, with its last row and column).
std::vector<FixedPoint> fixed_points_in_box(const geometry::Lattice& l, std::uint8_t mask, const Vec3& lo,
                                            const Vec3& hi) {
  constexpr std::size_t max_points = 200;
  const Vec3 origin = l.position(0, 0, 0) - Vec3{0.5, 0.5, 0.5} * l.spacing;
  const std::size_t n[3] = {l.nx, l.ny, l.nz};
  IndexRange range[3];
  for (int k = 0; k < 3; ++k) range[k] = index_range(lo[k], hi[k], origin[k], l.spacing, n[k], max_points);
  if (range[0].empty() || range[1].empty() || range[2].empty()) return {};
  std::vector<FixedPoint> out;
  // Each face is the layer at one end of one axis (a point on an edge is collected with each of its
  // faces: tested twice, found alike).
  auto walk = [&](int axis, std::size_t layer) {
    if (layer < range[axis].first || layer > range[axis].last) return;
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    auto steps = [](const IndexRange& r) {
      std::vector<std::size_t> idx;
      for (std::size_t i = r.first; i <= r.last; i += r.stride) idx.push_back(i);
      if (idx.back() != r.last) idx.push_back(r.last);
      return idx;
    };
    for (const std::size_t a : steps(range[u])) {
      for (const std::size_t b : steps(range[v])) {
        std::size_t ijk[3];
        ijk[axis] = layer;
        ijk[u] = a;
        ijk[v] = b;
        const std::uint8_t bits = geometry::face_bits(l, ijk[0], ijk[1], ijk[2]) & mask;
        if (bits == 0) continue;
        out.push_back({l.position(ijk[0], ijk[1], ijk[2]), bits});
      }
    }
  };
  for (int axis = 0; axis < 3; ++axis) {
    walk(axis, 0);
    if (n[axis] > 1) walk(axis, n[axis] - 1);
  }
  return out;
}

}  // namespace

std::optional<FixedFaceReach> fixed_face_reach(const contact::GrainContact& grain, const geometry::Lattice& lattice,
                                               std::uint8_t fixed_mask, double end_time) {
  if (fixed_mask == 0 || !(end_time > 0.0)) return std::nullopt;
  const contact::GrainPath& path = grain.path();
  // A quarter spacing, or 2000 samples of a long path.
  const std::vector<double> times = path_sample_times(path, end_time, 0.25 * lattice.spacing, 2000);
  // The swept box, widened by the clearance: only fixed points inside it are tested.
  const geometry::Box& box = grain.surface().bounds();
  const double reach = fixed_face_approach * lattice.spacing;
  const Vec3 margin{reach, reach, reach};
  Vec3 lo = box.min + grain.translation(0.0), hi = box.max + grain.translation(0.0);
  for (const double t : times) {
    const Vec3 tr = grain.translation(t);
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], box.min[k] + tr[k]);
      hi[k] = std::max(hi[k], box.max[k] + tr[k]);
    }
  }
  lo = lo - margin;
  hi = hi + margin;
  const std::vector<FixedPoint> near = fixed_points_in_box(lattice, fixed_mask, lo, hi);
  if (near.empty()) return std::nullopt;
  const contact::RigidSurface& surface = grain.surface();
  for (const double t : times) {
    const Vec3 tr = grain.translation(t);
    const Vec3 v = path.velocity(t);
    const Vec3 glo = box.min + tr - margin, ghi = box.max + tr + margin;
    for (const FixedPoint& f : near) {
      if (!in_box(f.x, glo, ghi)) continue;
      const auto [face, clearance] = governing_face(f.faces, v, lattice.spacing);
      if (surface.query_world(f.x, tr).signed_distance < clearance) {
        return FixedFaceReach{face, f.x, t, path.length(t), clearance};
      }
    }
  }
  return std::nullopt;
}

void check_fixed_faces(const Case& c, const geometry::Lattice& lattice, const contact::GrainContact& grain,
                       double end_time) {
  const std::uint8_t mask = geometry::face_mask_from_names(c.workpiece.fixed, "workpiece.fixed");
  const std::optional<FixedFaceReach> reach = fixed_face_reach(grain, lattice, mask, end_time);
  if (!reach) return;
  const Vec3& x = reach->particle;
  const bool touch = reach->clearance < fixed_face_approach * lattice.spacing;
  throw InputError(fmt::format(
      "{}: workpiece.fixed: the grain {} the fixed {} face (its particle at ({:.4g}, {:.4g}, {:.4g}) um) after "
      "{:.4g} um of travel (t = {:.4g} us){}: free the face in workpiece.fixed, or end the run before that "
      "(run.travel or run.end_time)",
      c.source, touch ? "touches" : fmt::format("moves out through and within {:.3g} um of", reach->clearance * 1e6),
      geometry::face_name(reach->face), x.x * 1e6, x.y * 1e6, x.z * 1e6, reach->travel * 1e6, reach->time * 1e6,
      touch ? ", a particle that cannot move" : " and would crush the last particle layer against the support"));
}

}  // namespace scribesph::setup
