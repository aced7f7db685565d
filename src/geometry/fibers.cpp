#include "geometry/fibers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"

namespace scribesph::geometry {

namespace {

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

void validate(const FiberSettings& s) {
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

Vec3 fiber_axis(const FiberSettings& s) {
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

FiberLayout make_fiber_layout(const FiberSettings& s, const Lattice& lattice) {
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

namespace {

// One row of the lattice along `axis` (0 x, 1 y, 2 z): the particles with the other two indices
// fixed, numbered t = 0 .. length - 1 along the axis.
struct LatticeRow {
  const Lattice& lattice;
  int axis = 0;
  std::size_t first = 0, second = 0;  // the other two indices, in the order x, y, z

  Vec3 point(std::int64_t t) const {
    const auto n = static_cast<std::size_t>(t);
    if (axis == 0) return lattice.position(n, first, second);
    if (axis == 1) return lattice.position(first, n, second);
    return lattice.position(first, second, n);
  }
};

std::size_t cells_along_axis(const Lattice& l, int axis) { return axis == 0 ? l.nx : (axis == 1 ? l.ny : l.nz); }

// Counts the in-fibre particles of rows along one axis. Cross-section coordinates are in pitches:
// the row's particle t is at q(t) = q0 + t q1, the fibre axes at c(m, n) = (m + shift(n), n row_gap)
// (square: shift 0, row_gap 1; hexagonal: shift n/2, row_gap sqrt(3)/2), and the particle is in
// the fibre of c when |q(t) - c| < rho = radius / pitch: t strictly between the roots of a quadratic.
class RowCounter {
 public:
  RowCounter(const FiberLayout& layout, const Lattice& lattice, int axis)
      : layout_(layout), lattice_(lattice), axis_(axis), length_(static_cast<std::int64_t>(cells_along_axis(lattice, axis))) {
    Vec3 step{};
    step[axis] = lattice.spacing / layout.pitch;
    q1u_ = dot(step, layout.u);
    q1v_ = dot(step, layout.v);
    rho_ = layout.radius / layout.pitch;
    hexagonal_ = layout.packing == FiberPacking::hexagonal;
    row_gap_ = hexagonal_ ? std::numbers::sqrt3 / 2.0 : 1.0;
  }

  std::size_t count(std::size_t first, std::size_t second) {
    const LatticeRow row{lattice_, axis_, first, second};
    if (q1u_ == 0.0 && q1v_ == 0.0) return layout_.contains(row.point(0)) ? static_cast<std::size_t>(length_) : 0;
    const Vec3 d = row.point(0) - layout_.reference;
    q0u_ = dot(d, layout_.u) / layout_.pitch;
    q0v_ = dot(d, layout_.v) / layout_.pitch;
    ranges_.clear();
    for_each_candidate([&](double cu, double cv) { add_chord(row, cu, cv); });
    return merged_length();
  }

 private:
  // Calls visit(cu, cv) for every fibre axis that may come within rho of the row (t in [-1, length]).
  template <class Visit>
  void for_each_candidate(Visit&& visit) const {
    const double t_lo = -1.0, t_hi = static_cast<double>(length_);
    const double v_a = q0v_ + t_lo * q1v_, v_b = q0v_ + t_hi * q1v_;
    const auto n_min = static_cast<std::int64_t>(std::floor((std::min(v_a, v_b) - rho_) / row_gap_));
    const auto n_max = static_cast<std::int64_t>(std::ceil((std::max(v_a, v_b) + rho_) / row_gap_));
    for (std::int64_t n = n_min; n <= n_max; ++n) {
      const double cv = static_cast<double>(n) * row_gap_;
      double a = t_lo, b = t_hi;  // the part of the row within rho of this row of axes, across v
      if (q1v_ != 0.0) {
        a = std::max(t_lo, std::min((cv - rho_ - q0v_) / q1v_, (cv + rho_ - q0v_) / q1v_));
        b = std::min(t_hi, std::max((cv - rho_ - q0v_) / q1v_, (cv + rho_ - q0v_) / q1v_));
        if (a > b) continue;
      } else if (std::abs(q0v_ - cv) > rho_) {
        continue;
      }
      const double shift = hexagonal_ ? 0.5 * static_cast<double>(n) : 0.0;
      const double u_a = q0u_ + a * q1u_, u_b = q0u_ + b * q1u_;
      const auto m_min = static_cast<std::int64_t>(std::floor(std::min(u_a, u_b) - rho_ - shift));
      const auto m_max = static_cast<std::int64_t>(std::ceil(std::max(u_a, u_b) + rho_ - shift));
      for (std::int64_t m = m_min; m <= m_max; ++m) visit(static_cast<double>(m) + shift, cv);
    }
  }

  // The chord of the row through the fibre at (cu, cv), its ends settled with contains().
  void add_chord(const LatticeRow& row, double cu, double cv) {
    const double du = q0u_ - cu, dv = q0v_ - cv;
    const double qa = q1u_ * q1u_ + q1v_ * q1v_, qb = du * q1u_ + dv * q1v_, qc = du * du + dv * dv - rho_ * rho_;
    const double disc = qb * qb - qa * qc;
    auto inside = [&](std::int64_t t) { return t >= 0 && t < length_ && layout_.contains(row.point(t)); };
    if (disc <= 0.0) {
      // The row misses the fibre, or touches its surface: -disc / qa is the closest squared distance
      // less rho^2, and where it is within round-off of 0 the particle nearest the touching point
      // is left to contains().
      const double t_touch = std::round(-qb / qa);
      if (-disc <= 1e-9 * qa * rho_ * rho_ && std::abs(t_touch) < 1e18)
        for (const double t : {t_touch - 1.0, t_touch, t_touch + 1.0})
          if (inside(static_cast<std::int64_t>(t))) ranges_.emplace_back(static_cast<std::int64_t>(t), static_cast<std::int64_t>(t));
      return;
    }
    const double root = std::sqrt(disc);
    const double t_minus = (-qb - root) / qa, t_plus = (-qb + root) / qa;
    const double last = static_cast<double>(length_ - 1);
    if (t_plus < -1.0 || t_minus > last + 1.0) return;
    std::int64_t a = static_cast<std::int64_t>(std::clamp(std::ceil(t_minus), 0.0, last));
    std::int64_t b = static_cast<std::int64_t>(std::clamp(std::floor(t_plus), 0.0, last));
    while (a <= b && !inside(a)) ++a;
    if (a > b) {  // no particle strictly within the computed chord: only round-off can put one in
      for (std::int64_t t : {b - 1, b, b + 1})
        if (inside(t)) ranges_.emplace_back(t, t);
      return;
    }
    while (inside(a - 1)) --a;
    while (b > a && !inside(b)) --b;
    while (inside(b + 1)) ++b;
    ranges_.emplace_back(a, b);
  }

  // Particles in the union of the ranges (touching fibres, pitch = diameter, may share an end).
  std::size_t merged_length() {
    std::sort(ranges_.begin(), ranges_.end());
    std::size_t total = 0;
    std::int64_t covered = -1;  // last index counted
    for (const auto& [a, b] : ranges_) {
      const std::int64_t from = std::max(a, covered + 1);
      if (b >= from) total += static_cast<std::size_t>(b - from + 1);
      covered = std::max(covered, b);
    }
    return total;
  }

  const FiberLayout& layout_;
  const Lattice& lattice_;
  int axis_;
  std::int64_t length_;
  double q0u_ = 0.0, q0v_ = 0.0, q1u_ = 0.0, q1v_ = 0.0, rho_ = 0.0, row_gap_ = 1.0;
  bool hexagonal_ = false;
  std::vector<std::pair<std::int64_t, std::int64_t>> ranges_;
};

}  // namespace

std::size_t count_in_fibers(const FiberLayout& layout, const Lattice& lattice) {
  int axis = 0;  // rows along the lattice axis most nearly parallel to the fibres: fewest crossings
  for (int k = 1; k < 3; ++k)
    if (std::abs(layout.axis[k]) > std::abs(layout.axis[axis])) axis = k;
  const int first_axis = axis == 0 ? 1 : 0, second_axis = axis == 2 ? 1 : 2;
  const auto n_first = static_cast<std::int64_t>(cells_along_axis(lattice, first_axis));
  const std::size_t n_second = cells_along_axis(lattice, second_axis);
  std::size_t inside = 0;
#pragma omp parallel reduction(+ : inside)
  {
    RowCounter rows(layout, lattice, axis);
#pragma omp for schedule(dynamic, 16)
    for (std::int64_t a = 0; a < n_first; ++a)
      for (std::size_t b = 0; b < n_second; ++b) inside += rows.count(static_cast<std::size_t>(a), b);
  }
  return inside;
}

double fiber_ratio(const FiberLayout& layout, const Lattice& lattice) {
  return static_cast<double>(count_in_fibers(layout, lattice)) / static_cast<double>(lattice.size());
}

double nominal_fiber_ratio(const FiberSettings& s) {
  const double circle = std::numbers::pi * s.diameter * s.diameter / 4.0;
  const double cell =
      s.packing == FiberPacking::square ? s.pitch * s.pitch : std::numbers::sqrt3 / 2.0 * s.pitch * s.pitch;
  return circle / cell;
}

}  // namespace scribesph::geometry
