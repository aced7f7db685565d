// SPH solver throughput: a JH-2 (sic_matrix) block of about 100 000 particles at 1 µm spacing, with
// the default kernel and smoothing, no grain, set in motion by an impacting slab so that the material
// update runs its elastic and plastic branches. Prints particle-steps per second for 1 and 2 threads
// and the memory per particle. The rate is given per wall-clock second and per CPU second of the
// process (all threads): on a shared machine the second is the steadier one for A/B comparisons.
//   build/bench/bench_solver [--particles-per-edge N] [--steps S] [--threads T (default: 1 then 2)]
//                            [--morton 1 (particles reordered along a Morton curve at set-up)]
#include <omp.h>
#include <time.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "impact_block.hpp"
#include "setup/build.hpp"
#include "sph/solver.hpp"
#include "sph/space_filling_order.hpp"

using namespace scribesph;


int main(int argc, char** argv) {
  int edge = 46, steps = 40;
  std::vector<int> thread_counts{1, 2};
  bool morton = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--particles-per-edge")) edge = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--steps")) steps = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--threads")) thread_counts = {std::atoi(argv[i + 1])};
    if (!std::strcmp(argv[i], "--morton")) morton = std::atoi(argv[i + 1]) != 0;
  }
  const auto cpu_seconds = [] {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  const setup::Case c = bench::impact_block(edge);
  for (int threads : thread_counts) {
    omp_set_num_threads(threads);
    setup::Workpiece w = setup::build_workpiece(c);
    // One lattice site per Morton cell: the full Z-order of the particles.
    if (morton) sph::reorder(w.particles, sph::morton_order(w.particles, c.workpiece.spacing));
    sph::Solver solver(w.particles, std::move(w.materials), w.solver);
    solver.initialise();
    for (int s = 0; s < 5; ++s) solver.step();  // warm-up
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = cpu_seconds();
    for (int s = 0; s < steps; ++s) solver.step();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = cpu_seconds() - cpu0;
    const double n = static_cast<double>(w.particles.size());
    std::printf("threads %d, %s pair loops: %zu particles, %d steps in %.3f s: %.3g particle-steps/s (%.3g per CPU "
                "second); solver memory %.0f bytes/particle (%zu neighbour pairs, %.1f per particle)\n",
                threads, sph::simd_isa_name(solver.simd_isa()), w.particles.size(), steps, wall, n * steps / wall,
                n * steps / cpu,
                solver.memory_bytes() / n, solver.neighbours().total_pairs(),
                solver.neighbours().total_pairs() / n);
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("peak resident memory %.1f MB\n", usage.ru_maxrss / 1024.0);
  return 0;
}
