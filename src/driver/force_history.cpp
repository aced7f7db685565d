#include "driver/force_history.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace scribesph::driver {

double percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double rank = q * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(rank));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (rank - static_cast<double>(below)) * (values[above] - values[below]);
}

void ForceHistory::truncate_after(double time) {
  samples_.erase(std::remove_if(samples_.begin(), samples_.end(), [time](const ForceSample& s) { return s.time > time; }),
                 samples_.end());
}

double peak_of_moving_average(const std::vector<ForceSample>& samples, double window) {
  // Two pointers: [lo, hi) holds the samples with |t - t_i| <= window / 2.
  std::size_t lo = 0, hi = 0;
  double sum = 0.0, peak = -std::numeric_limits<double>::infinity();
  for (const ForceSample& centre : samples) {
    while (hi < samples.size() && samples[hi].time <= centre.time + 0.5 * window) sum += samples[hi++].fn;
    while (samples[lo].time < centre.time - 0.5 * window) sum -= samples[lo++].fn;
    peak = std::max(peak, sum / static_cast<double>(hi - lo));
  }
  return peak;
}

ForceFigures ForceHistory::figures(double travel_end) const {
  ForceFigures f;
  if (samples_.empty()) return f;
  double peak_fn = samples_.front().fn, peak_ft = samples_.front().ft;
  for (const ForceSample& s : samples_) {
    peak_fn = std::max(peak_fn, s.fn);
    peak_ft = std::max(peak_ft, s.ft);
  }
  f.peak_fn = peak_fn;
  f.peak_ft = peak_ft;
  f.peak_fn_1mhz = peak_of_moving_average(samples_, dynamometer_window);

  const double s0 = travel_to_block_;
  const double s1 = std::min(travel_end, travel_to_block_ + travel_through_block_);
  if (s1 <= s0) return f;  // the grain never reached the block: no plateau to average
  f.mean_from = 0.5 * (s0 + s1);
  f.mean_to = s1;
  double sum_fn = 0.0, sum_ft = 0.0;
  std::vector<double> fn;
  for (const ForceSample& s : samples_) {
    if (s.travel < f.mean_from || s.travel > f.mean_to) continue;
    sum_fn += s.fn;
    sum_ft += s.ft;
    fn.push_back(s.fn);
    ++f.mean_samples;
  }
  if (f.mean_samples > 0) {
    f.mean_fn = sum_fn / static_cast<double>(f.mean_samples);
    f.mean_ft = sum_ft / static_cast<double>(f.mean_samples);
    f.p95_fn = percentile(fn, 0.95);
  }
  return f;
}

}  // namespace scribesph::driver
