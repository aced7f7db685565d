// GPU backend throughput (docs/gpu.md, docs/performance.md): the JH-2 (sic_matrix) impact block of
// bench_solver (edge³ particles at 1 µm, an impacting slab at 200 m/s), stepped by the CUDA backend;
// prints particle-steps per second, simulated ns per wall hour, the device and its memory use. With
// `--device host` the same backend runs on the host executor (serial: a check that the harness
// works, not a speed). Runs only where the build has CUDA and the machine a GPU; exits 77 otherwise.
//   build/bench/bench_gpu [--particles-per-edge N (default 100)] [--steps S (default 200)]
//                         [--device gpu|host]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "gpu/device_setup.hpp"
#include "gpu/device_solver.hpp"
#include "impact_block.hpp"
#include "setup/build.hpp"
#include "sph/solver.hpp"

using namespace scribesph;


int main(int argc, char** argv) {
  int edge = 100, steps = 200;
  std::string device = "gpu";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--particles-per-edge")) edge = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--steps")) steps = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--device")) device = argv[i + 1];
  }
  if (device == "gpu") {
    const std::string problem = gpu::cuda_device_problem();
    if (!problem.empty()) {
      std::printf("skipped: no GPU (%s)\n", problem.c_str());
      return 77;
    }
  }
  setup::Workpiece w = setup::build_workpiece(bench::impact_block(edge));
  sph::Solver solver(w.particles, std::move(w.materials), w.solver);
  solver.initialise();
  const std::size_t n = w.particles.size();
  const auto make = [&] {
    gpu::BackendInput input = gpu::backend_input(solver, w.particles, nullptr);
    return device == "gpu" ? gpu::make_cuda_backend(std::move(input), nullptr)
                           : gpu::make_host_backend(std::move(input), nullptr);
  };
  const auto backend = make();
  for (int s = 0; s < 5; ++s) backend->step();  // warm-up: first launches, first list build
  (void)backend->first_problem();               // waits for the device
  const double t0 = backend->time();
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) backend->step();
  const std::size_t bad = backend->first_problem();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double simulated = backend->time() - t0;
  std::printf("device            %s\n", backend->device_name().c_str());
  std::printf("particles         %zu (%d^3, JH-2 sic_matrix impact block, 1 um)\n", n, edge);
  std::printf("steps             %d timed after 5 warm-up, %llu neighbour builds in all\n", steps,
              static_cast<unsigned long long>(backend->neighbour_builds()));
  std::printf("wall              %.4f s\n", wall);
  std::printf("rate              %.4g particle-steps/s\n", static_cast<double>(n) * steps / wall);
  std::printf("simulated         %.4g ns per wall hour\n", simulated * 1e9 * 3600.0 / wall);
  std::printf("device memory     %.1f MB (%.0f B/particle)\n", backend->device_bytes() / 1e6,
              static_cast<double>(backend->device_bytes()) / static_cast<double>(n));
  std::printf("healthy           %s\n", bad == n ? "yes" : "NO (a particle ran away)");
  return bad == n ? 0 : 1;
}
