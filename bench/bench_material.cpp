// JH-2 material-point updates per second on one core, in the branch that costs most: every update
// yields (radial return), damages (failure strain, D grows), bulks (mu > 0, dP grows) and has a rate
// factor above 1 (a log). States are reset from a prepared set before each update, so they stay in
// that branch however long the benchmark runs; the reset (a copy of ~100 bytes) is included.
//
//   build/bench/bench_material --benchmark_filter=Jh2 --benchmark_repetitions=5
//
// The counter `plastic` is the fraction of updates that really yielded and damaged (must be 1).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "material/jh2.hpp"
#include "material/registry.hpp"

namespace {
using namespace scribesph;
using namespace scribesph::material;

struct Workload {
  std::unique_ptr<Model> model;
  std::vector<PointState> states;
  std::vector<PointIncrement> increments;
};

// `count` points at mu in [0.005, 0.035], D in [0.05, 0.6], on their current strength surface with s
// along dev(d), so that the trial stress of the next update lies outside it. `on_surface` = false
// puts them at half the strength instead (the elastic branch, for comparison).
Workload make_workload(std::size_t count, bool on_surface) {
  Workload w;
  w.model = make_model("jh2", "sic_matrix", {}, "bench");
  const double rho0 = w.model->reference_density();
  for (std::size_t i = 0; i < count; ++i) {
    const double f = static_cast<double>(i) / static_cast<double>(count);
    const double mu = 0.005 + 0.03 * f;
    PointIncrement inc;
    // Compression plus shear at ~1e4/s; dt = 1 ns (an SPH step at 1 um spacing is ~0.1 ns).
    inc.rate_of_deformation = SymTensor3{-1e4 * (1.0 + f), 2e3, 3e3, 4e3 * (1.0 - f), 1e3, -2e3};
    inc.dt = 1e-9;
    inc.density = rho0 * (1.0 + mu);
    PointState s;
    s.damage = 0.05 + 0.55 * std::fmod(7.0 * f, 1.0);
    s.bulking_pressure = 1e7 * f;
    s.pressure = jh2::eos_pressure(mu, s.bulking_pressure, 220e9, 361e9, 0.0);
    const SymTensor3 dir = deviator(inc.rate_of_deformation);
    const double sigma_y = w.model->strength(s, inc.rate_of_deformation) * (on_surface ? 1.0 : 0.5);
    s.deviatoric_stress = dir * (sigma_y / std::sqrt(1.5 * ddot(dir, dir)));
    w.states.push_back(s);
    w.increments.push_back(inc);
  }
  return w;
}

void run(benchmark::State& bench, bool on_surface) {
  const Workload w = make_workload(1024, on_surface);
  const Model& model = *w.model;  // through the interface, as the solver calls it
  const std::size_t n = w.states.size();
  std::size_t plastic = 0, updates = 0;
  for (auto _ : bench) {
    for (std::size_t i = 0; i < n; ++i) {
      PointState s = w.states[i];
      const PointUpdate u = model.update(s, w.increments[i]);
      plastic += (u.plastic_strain_increment > 0.0 && s.damage > w.states[i].damage) ? 1 : 0;
      benchmark::DoNotOptimize(s);
      benchmark::DoNotOptimize(u);
    }
    updates += n;
  }
  bench.SetItemsProcessed(static_cast<int64_t>(updates));
  bench.counters["plastic"] = static_cast<double>(plastic) / static_cast<double>(updates);
  bench.counters["updates_per_s"] =
      benchmark::Counter(static_cast<double>(updates), benchmark::Counter::kIsRate);
}

void Jh2PlasticDamagingUpdate(benchmark::State& bench) { run(bench, true); }
void Jh2ElasticUpdate(benchmark::State& bench) { run(bench, false); }

BENCHMARK(Jh2PlasticDamagingUpdate);
BENCHMARK(Jh2ElasticUpdate);

}  // namespace

BENCHMARK_MAIN();
