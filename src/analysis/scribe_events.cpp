#include "analysis/scribe_events.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/csv_table.hpp"
#include "core/error.hpp"

namespace scribesph::analysis {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

// Centred moving average; the window shrinks at the ends so the output has the input's length.
std::vector<double> smooth(const std::vector<double>& v, int window) {
  if (window <= 1) return v;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(v.size()), half = window / 2;
  std::vector<double> prefix(v.size() + 1, 0.0);
  for (std::size_t i = 0; i < v.size(); ++i) prefix[i + 1] = prefix[i] + v[i];
  std::vector<double> out(v.size());
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, i - half);
    const std::ptrdiff_t hi = std::min<std::ptrdiff_t>(n, i - half + window);
    out[static_cast<std::size_t>(i)] = (prefix[static_cast<std::size_t>(hi)] - prefix[static_cast<std::size_t>(lo)]) /
                                       static_cast<double>(hi - lo);
  }
  return out;
}

}  // namespace

Signal read_signal(const std::filesystem::path& file) {
  const CsvTable t = CsvTable::read(file);
  Signal s;
  s.source = t.source();
  const std::size_t time = t.required_column({"time_s"});
  const std::size_t fz = t.required_column({"fz_N"});
  const std::optional<std::size_t> fx = t.column("fx_N"), fy = t.column("fy_N");
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double tr = t.number(r, time);
    if (!s.time.empty() && !(tr > s.time.back())) t.fail(r, time, "times must increase from row to row");
    s.time.push_back(tr);
    s.fz.push_back(t.number(r, fz));
    if (fx) s.fx.push_back(t.number(r, *fx));
    if (fy) s.fy.push_back(t.number(r, *fy));
  }
  if (s.time.size() < 3) throw InputError(fmt::format("{}: a signal needs at least 3 samples", s.source));
  return s;
}

namespace {

struct Span {
  std::size_t begin, end;  // sample indices; end is one past the last
};

// Hysteresis: a pulse starts above the threshold and ends below the (lower) release level, so noise
// around the threshold does not split one pulse into many.
std::vector<Span> pulses(const std::vector<double>& fz, double threshold, double release) {
  std::vector<Span> spans;
  bool inside = false;
  std::size_t begin = 0;
  for (std::size_t i = 0; i < fz.size(); ++i) {
    if (!inside && fz[i] > threshold) {
      inside = true;
      begin = i;
      while (begin > 0 && fz[begin - 1] > release) --begin;  // the pulse's rising flank belongs to it
    } else if (inside && fz[i] < release) {
      inside = false;
      spans.push_back({begin, i});
    }
  }
  if (inside) spans.push_back({begin, fz.size()});
  return spans;
}

// Pulses closer than `gap` in time are one (a grain that bounces).
std::vector<Span> merge_close(const std::vector<Span>& spans, const std::vector<double>& time, double gap) {
  std::vector<Span> merged;
  for (const Span& s : spans) {
    if (!merged.empty() && time[s.begin] - time[merged.back().end - 1] < gap) {
      merged.back().end = s.end;
    } else {
      merged.push_back(s);
    }
  }
  return merged;
}

// The peak of the in-plane force over a span, above its baselines bx, by (fx, fy smoothed; either
// may be empty).
double in_plane_peak(const Span& s, const std::vector<double>& fx, const std::vector<double>& fy, double bx,
                     double by) {
  double peak = 0.0;
  for (std::size_t i = s.begin; i < s.end; ++i) {
    const double x = fx.empty() ? 0.0 : fx[i] - bx;
    const double y = fy.empty() ? 0.0 : fy[i] - by;
    peak = std::max(peak, std::hypot(x, y));
  }
  return peak;
}

}  // namespace

EventAnalysis find_scribe_events(const Signal& signal, const EventSettings& settings) {
  std::vector<double> fz = signal.fz;
  if (settings.invert) {
    for (double& v : fz) v = -v;
  }
  fz = smooth(fz, settings.smoothing);
  EventAnalysis a;
  a.baseline = median(fz);
  for (double& v : fz) v -= a.baseline;
  const double largest = *std::max_element(fz.begin(), fz.end());
  // Default level: well above the noise (10 robust standard deviations, from the median absolute
  // deviation, which the pulses barely move) and at least 5 % of the largest pulse, so that the
  // shallow first grooves of an inclined workpiece are found and noise spikes are not.
  std::vector<double> deviation(fz.size());
  for (std::size_t i = 0; i < fz.size(); ++i) deviation[i] = std::abs(fz[i]);
  const double noise = 1.4826 * median(deviation);
  a.threshold = settings.threshold.value_or(std::max(10.0 * noise, 0.05 * largest));
  if (!(a.threshold > 0.0)) {
    throw InputError(fmt::format("{}: the signal never rises above its baseline of {:.4g} N: no scribe "
                                 "events (is F_z of the other sign? try --invert)",
                                 signal.source, a.baseline));
  }
  const std::vector<Span> merged = merge_close(pulses(fz, a.threshold, settings.release_fraction * a.threshold),
                                               signal.time, settings.merge_gap);

  const bool has_in_plane = !signal.fx.empty() || !signal.fy.empty();
  // The in-plane force is smoothed like F_z: its peak would otherwise be mostly noise.
  const std::vector<double> fx = smooth(signal.fx, settings.smoothing), fy = smooth(signal.fy, settings.smoothing);
  const double bx = fx.empty() ? 0.0 : median(fx);
  const double by = fy.empty() ? 0.0 : median(fy);
  for (const Span& s : merged) {
    if (signal.time[s.end - 1] - signal.time[s.begin] < settings.min_duration) continue;
    ScribeEvent e;
    e.begin = s.begin, e.end = s.end;
    e.peak = static_cast<std::size_t>(std::max_element(fz.begin() + static_cast<std::ptrdiff_t>(s.begin),
                                                       fz.begin() + static_cast<std::ptrdiff_t>(s.end)) -
                                      fz.begin());
    e.fn = fz[e.peak];
    e.time_begin = signal.time[s.begin];
    e.time_end = signal.time[s.end - 1];
    e.time_peak = signal.time[e.peak];
    if (has_in_plane) e.ft = in_plane_peak(s, fx, fy, bx, by);
    a.events.push_back(e);
  }
  if (settings.expected_count && static_cast<int>(a.events.size()) != *settings.expected_count) {
    throw InputError(fmt::format(
        "{}: found {} scribe events above {:.4g} N (baseline {:.4g} N), but the layout has {} grooves; "
        "adjust --threshold, --merge-gap or --min-duration",
        signal.source, a.events.size(), a.threshold, a.baseline, *settings.expected_count));
  }
  return a;
}

std::vector<double> groove_depths(std::size_t count, const GrooveLayout& layout) {
  std::vector<double> depths;
  const double slope = std::tan(layout.inclination);
  for (std::size_t k = 0; k < count; ++k) {
    const double x = layout.length - static_cast<double>(count - 1 - k) * layout.spacing;
    if (x < 0.0) {
      throw InputError(fmt::format(
          "groove layout: {} grooves {:.6g} m apart do not fit on {:.6g} m of workpiece (groove {} "
          "would lie before the surface)", count, layout.spacing, layout.length, k + 1));
    }
    depths.push_back(x * slope);
  }
  return depths;
}

}  // namespace scribesph::analysis
