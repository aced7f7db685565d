#include "study/ensemble.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/error.hpp"
#include "geometry/jitter.hpp"

namespace scribesph::study {
namespace {

// Independent streams of the master seed: a counter-based hash per (stream, index).
enum Stream : std::uint64_t { offset_shift = 1, pore = 3, jitter = 4 };

std::uint64_t draw(unsigned long long seed, Stream s, std::uint64_t index) {
  return geometry::mix64(geometry::mix64(seed + 0x9e3779b97f4a7c15ULL * s) ^ index);
}
double unit(unsigned long long seed, Stream s, std::uint64_t index) {
  return static_cast<double>(draw(seed, s, index) >> 11) * 0x1.0p-53;  // [0, 1)
}

// The radical inverse of i in base b: its digits mirrored about the point (0.1011 for 1101 in base 2).
double radical_inverse(std::uint64_t i, std::uint64_t b) {
  double inverse = 0.0, digit = 1.0 / static_cast<double>(b);
  for (; i > 0; i /= b, digit /= static_cast<double>(b)) inverse += static_cast<double>(i % b) * digit;
  return inverse;
}

double fraction(double x) { return x - std::floor(x); }

// The closest two of the realisations' offsets on the torus of one pitch (in fractions of it).
std::tuple<double, int, int> closest_offsets(const std::vector<Realisation>& r) {
  std::tuple<double, int, int> closest{2.0, 0, 0};
  for (std::size_t i = 0; i < r.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      double d2 = 0.0;
      for (std::size_t c = 0; c < 2; ++c) {
        const double d = std::abs(r[i].offset_fraction[c] - r[j].offset_fraction[c]);
        d2 += std::min(d, 1.0 - d) * std::min(d, 1.0 - d);
      }
      if (std::sqrt(d2) < std::get<0>(closest)) closest = {std::sqrt(d2), r[j].k, r[i].k};
    }
  }
  return closest;
}

bool varies(const Ensemble& e, EnsembleVary what) {
  return std::find(e.vary.begin(), e.vary.end(), what) != e.vary.end();
}

// A length as case text in micrometres, shortest round trip.
std::string micrometres(double metres) { return fmt::format("\"{} um\"", metres * 1e6); }

}  // namespace

std::vector<Realisation> make_realisations(const Ensemble& e) {
  const double cu = unit(e.seed, offset_shift, 0), cv = unit(e.seed, offset_shift, 1);
  std::vector<Realisation> out;
  for (int k = 1; k <= e.realisations; ++k) {
    Realisation r;
    r.k = k;
    const auto i = static_cast<std::uint64_t>(k - 1);
    r.offset_fraction = {fraction(cu + radical_inverse(i, 2)), fraction(cv + radical_inverse(i, 3))};
    r.pore_seed = draw(e.seed, pore, static_cast<std::uint64_t>(k)) >> 33;
    r.jitter_seed = draw(e.seed, jitter, static_cast<std::uint64_t>(k)) >> 33;
    out.push_back(r);
  }
  return out;
}

void check_realisations(const Ensemble& e, const setup::Case& c) {
  const setup::WorkpieceSettings& wp = c.workpiece;
  if (varies(e, EnsembleVary::fiber_offset)) {
    if (!wp.fibers) throw InputError("ensemble.vary: 'fiber_offset' needs fibres, and the case has no [workpiece.fibers]");
    const auto [closest, a, b] = closest_offsets(make_realisations(e));
    if (closest * wp.fibers->pitch < wp.spacing * (1.0 - 1e-9)) {
      throw InputError(fmt::format("ensemble.realisations: the fibre offsets of realisations {} and {} lie {:.4g} um "
                                   "apart, less than the spacing {:.4g} um ({} realisations over the {:.4g} um "
                                   "pitch), so they could put the fibres on the same lattice sites; use fewer "
                                   "realisations or drop 'fiber_offset'",
                                   a, b, closest * wp.fibers->pitch * 1e6, wp.spacing * 1e6, e.realisations,
                                   wp.fibers->pitch * 1e6));
    }
  }
  if (varies(e, EnsembleVary::pore_seed) && (!wp.porosity || !(wp.porosity->volume_fraction > 0.0))) {
    throw InputError("ensemble.vary: 'pore_seed' needs pores, and the case has no [workpiece.porosity] with a "
                     "volume_fraction above 0");
  }
}

std::vector<std::string> realisation_set(const Ensemble& e, const Realisation& r, const setup::Case& c) {
  std::vector<std::string> set;
  const setup::WorkpieceSettings& wp = c.workpiece;
  if (varies(e, EnsembleVary::fiber_offset)) {
    const double x = wp.fibers->offset[0] + r.offset_fraction[0] * wp.fibers->pitch;
    const double y = wp.fibers->offset[1] + r.offset_fraction[1] * wp.fibers->pitch;
    set.push_back(fmt::format("workpiece.fibers.offset=[{}, {}]", micrometres(x), micrometres(y)));
  }
  if (varies(e, EnsembleVary::pore_seed)) {
    set.push_back(fmt::format("workpiece.porosity.seed={}", r.pore_seed));
  }
  if (varies(e, EnsembleVary::jitter)) {
    std::string amplitude = fmt::format("{}", e.jitter);
    if (amplitude.find_first_of(".eE") == std::string::npos) amplitude += ".0";  // a TOML float
    set.push_back("workpiece.jitter.amplitude=" + amplitude);
    set.push_back(fmt::format("workpiece.jitter.seed={}", r.jitter_seed));
  }
  return set;
}

}  // namespace scribesph::study
