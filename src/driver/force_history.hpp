#pragma once
// The force on the grain over a run, and the figures summary.json reports from it.
//
// Every force sample gives F_n = F_z (the workpiece pushing the grain up) and F_t = -F . d (d the
// unit direction of travel; positive when the workpiece resists the motion), together with the
// grain's travel s (horizontal distance along d since t = 0).
// Peaks are over all samples. The means are over the second half of the grain's travel through the
// block: from first contact (s_0 = travel to the block) to where the run ended or the grain left the
// block, whichever is first (s_1), the samples with s in [(s_0 + s_1)/2, s_1]. Over that half the
// force has risen to its plateau (the first half holds the entry transient), which is what a
// dynamometer's steady groove force corresponds to.
#include <optional>
#include <vector>

#include "core/vec3.hpp"

namespace scribesph::driver {

struct ForceSample {
  double time = 0.0;    // s
  double travel = 0.0;  // m
  double fn = 0.0;      // N
  double ft = 0.0;      // N
};

struct ForceFigures {
  std::optional<double> peak_fn, peak_ft, mean_fn, mean_ft;  // N; empty without samples
  // N: the 95th percentile of F_n over the means' window (linear between order statistics, as
  // numpy's default): the level the force's high events reach, steadier than the single peak.
  std::optional<double> p95_fn;
  // N: the peak of F_n seen through the paper's dynamometer, sampled at 1 MHz (paper, §2): the
  // largest centred moving average of F_n over dynamometer_window (the boxcar low-pass whose first
  // zero is 1 MHz; a window at either end of the history averages the samples it holds).
  std::optional<double> peak_fn_1mhz;
  double mean_from = 0.0, mean_to = 0.0;                      // travel window of the means, m
  std::size_t mean_samples = 0;
};

// F_n and F_t of a force on the grain for a unit travel direction. (+ 0.0 turns the -0 of a
// negated zero sum into 0, so that outputs out of contact read 0, not -0.)
inline double normal_force(const Vec3& force_on_grain) { return force_on_grain.z + 0.0; }
inline double tangential_force(const Vec3& force_on_grain, const Vec3& direction) {
  return -dot(force_on_grain, direction) + 0.0;
}

inline constexpr double dynamometer_window = 1e-6;  // s, one sample of the paper's 1 MHz dynamometer

// The q-quantile (0 <= q <= 1) of a non-empty sample, linear between the order statistics at rank
// q (n - 1).
double percentile(std::vector<double> values, double q);

// The largest centred moving average of F_n over `window` seconds of a history in time order.
double peak_of_moving_average(const std::vector<ForceSample>& samples, double window);

class ForceHistory {
 public:
  // travel_to_block: travel at first contact; travel_through_block: from there until the grain leaves.
  ForceHistory(double travel_to_block, double travel_through_block)
      : travel_to_block_(travel_to_block), travel_through_block_(travel_through_block) {}

  void add(const ForceSample& s) { samples_.push_back(s); }
  const std::vector<ForceSample>& samples() const { return samples_; }
  // Drops the samples after `time` (a restart continues from a checkpoint taken then).
  void truncate_after(double time);

  // The figures for a run that ended at travel `travel_end`.
  ForceFigures figures(double travel_end) const;

 private:
  double travel_to_block_;
  double travel_through_block_;
  std::vector<ForceSample> samples_;
};

}  // namespace scribesph::driver
