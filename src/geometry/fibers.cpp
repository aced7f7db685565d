#include "geometry/fibers.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace scribesph::geometry {

namespace {

using setup::FiberOrientation;
using setup::FiberPacking;

bool finite(const Vec3& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

// The cross-section basis of the header: u from x (or y), v = a x u pointing up (or along +y).
void cross_section_basis(const Vec3& a, Vec3& u, Vec3& v) {
  Vec3 x_across = Vec3{1, 0, 0} - dot(Vec3{1, 0, 0}, a) * a;
  if (norm(x_across) < 1e-6) x_across = Vec3{0, 1, 0} - dot(Vec3{0, 1, 0}, a) * a;
  u = normalized(x_across);
  v = cross(a, u);
  const bool flip = std::abs(v.z) > 1e-12 ? v.z < 0.0 : v.y < 0.0;
  if (flip) v = -v;
}

}  // namespace

double FiberLayout::distance_to_nearest_axis(const Vec3& p) const {
  const Vec3 d = p - reference;
  const double cu = dot(d, u) / pitch;  // cross-section coordinates in pitches
  const double cv = dot(d, v) / pitch;
  if (packing == FiberPacking::square) {
    const double du = cu - std::round(cu);
    const double dv = cv - std::round(cv);
    return pitch * std::sqrt(du * du + dv * dv);
  }
  // Hexagonal: rows n at v = n h (h = sqrt(3)/2), shifted by n/2 along u. The nearest axis is in one
  // of the two rows around the point: any other row is at least h away, the nearer of the two is
  // within sqrt(h^2/4 + 1/4) < h.
  constexpr double h = std::numbers::sqrt3 / 2.0;
  const double row = std::floor(cv / h);
  double best2 = 1e300;
  for (double n : {row, row + 1.0}) {
    const double shift = 0.5 * n;  // row n's axes at u = m + n/2
    const double du = (cu - shift) - std::round(cu - shift);
    const double dv = cv - n * h;
    best2 = std::min(best2, du * du + dv * dv);
  }
  return pitch * std::sqrt(best2);
}

void validate(const setup::FiberSettings& s) {
  if (!std::isfinite(s.diameter) || s.diameter <= 0.0) {
    throw InputError(fmt::format("workpiece.fibers.diameter: must be positive, got {} m", s.diameter));
  }
  if (!std::isfinite(s.pitch) || s.pitch <= 0.0) {
    throw InputError(fmt::format("workpiece.fibers.pitch: must be positive, got {} m", s.pitch));
  }
  if (s.diameter > s.pitch) {
    throw InputError(fmt::format(
        "workpiece.fibers.diameter: {} m is larger than the pitch {} m, so neighbouring fibres would overlap",
        s.diameter, s.pitch));
  }
  if (!std::isfinite(s.offset[0]) || !std::isfinite(s.offset[1])) {
    throw InputError("workpiece.fibers.offset: must be finite");
  }
  if (s.orientation == FiberOrientation::vector) {
    if (!finite(s.axis) || norm(s.axis) == 0.0) {
      throw InputError("workpiece.fibers.orientation: the fibre axis vector must be finite and non-zero");
    }
    if (std::abs(norm(s.axis) - 1.0) > 1e-6) {
      throw InputError(fmt::format(
          "workpiece.fibers.orientation: the fibre axis [{}, {}, {}] is not a unit vector (length {})",
          s.axis.x, s.axis.y, s.axis.z, norm(s.axis)));
    }
  }
}

Vec3 fiber_axis(const setup::FiberSettings& s) {
  switch (s.orientation) {
    case FiberOrientation::transversal:
      return {0, 1, 0};
    case FiberOrientation::normal:
      return {0, 0, 1};
    case FiberOrientation::longitudinal:
      return {1, 0, 0};
    case FiberOrientation::vector:
      return normalized(s.axis);
  }
  return {0, 1, 0};
}

FiberLayout make_fiber_layout(const setup::FiberSettings& s, const Lattice& lattice) {
  validate(s);
  FiberLayout layout;
  layout.axis = fiber_axis(s);
  cross_section_basis(layout.axis, layout.u, layout.v);
  layout.radius = 0.5 * s.diameter;
  layout.pitch = s.pitch;
  layout.packing = s.packing;
  // The particle nearest to (Lx/2, 0, -pitch/2), clamped into the lattice.
  const Vec3 nominal{0.5 * lattice.extent().x, 0.0, -0.5 * s.pitch};
  const Vec3 first = lattice.position(0, 0, 0);
  auto nearest = [&](double coordinate, double origin, std::size_t n) {
    const double cell = std::round((coordinate - origin) / lattice.spacing);
    return static_cast<std::size_t>(std::clamp(cell, 0.0, static_cast<double>(n - 1)));
  };
  layout.reference =
      lattice.position(nearest(nominal.x, first.x, lattice.nx), nearest(nominal.y, first.y, lattice.ny),
                       nearest(nominal.z, first.z, lattice.nz)) +
      s.offset[0] * layout.u + s.offset[1] * layout.v;
  return layout;
}

std::vector<std::uint8_t> fiber_mask(const FiberLayout& layout, const std::vector<Vec3>& points) {
  std::vector<std::uint8_t> mask(points.size());
  for (std::size_t n = 0; n < points.size(); ++n) mask[n] = layout.contains(points[n]) ? 1 : 0;
  return mask;
}

double fiber_ratio(const FiberLayout& layout, const Lattice& lattice) {
  std::size_t inside = 0;
  for (std::size_t k = 0; k < lattice.nz; ++k)
    for (std::size_t j = 0; j < lattice.ny; ++j)
      for (std::size_t i = 0; i < lattice.nx; ++i) inside += layout.contains(lattice.position(i, j, k));
  return static_cast<double>(inside) / static_cast<double>(lattice.size());
}

double nominal_fiber_ratio(const setup::FiberSettings& s) {
  const double circle = std::numbers::pi * s.diameter * s.diameter / 4.0;
  const double cell =
      s.packing == FiberPacking::square ? s.pitch * s.pitch : std::numbers::sqrt3 / 2.0 * s.pitch * s.pitch;
  return circle / cell;
}

}  // namespace scribesph::geometry
