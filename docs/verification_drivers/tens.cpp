#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <chrono>
#include "sph/solver_fixture.hpp"
using namespace scribesph;
namespace t = scribesph::testing;
int main(int argc, char** argv) {
  int n = atoi(argv[1]); double eps = atof(argv[2]); double strain = atof(argv[3]); int steps = atoi(argv[4]);
  double noise = argc > 5 ? atof(argv[5]) : 1e-3; int shell = argc > 6 ? atoi(argv[6]) : 3; double alpha = argc > 7 ? atof(argv[7]) : 0.0;
  const double dp = 1e-6;
  setup::Case c = t::block_case(n, n, n, dp);
  c.solver.artificial_stress = eps; c.solver.viscosity_alpha = alpha;
  auto run = t::make_run(c);
  auto& p = run.workpiece.particles;
  Vec3 xc; for (auto& x : p.position) xc += x; xc = xc * (1.0 / p.size());
  // Prescribed uniform expansion to `strain` (log) in 100 steps, exact kinematics v = A x_new.
  const int ns = 100; const double dt0 = 4e-11, rate = strain / (ns * dt0);
  run.solver->initialise();
  for (int s = 0; s < ns; ++s) {
    for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = (p.position[i] - xc) * (rate / (1.0 - dt0 * rate));
    run.solver->advance_prescribed(dt0);
  }
  std::mt19937_64 rng(3); std::normal_distribution<double> g(0.0, 1.0);
  const double lo = shell - 0.5, hi = n - shell - 0.5;
  std::size_t nin = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    Vec3 q = (p.position[i] - xc) * (1.0 / (dp * std::exp(strain))) + Vec3{0.5*(n-1), 0.5*(n-1), 0.5*(n-1)};
    bool inner = q.x > lo && q.x < hi && q.y > lo && q.y < hi && q.z > lo && q.z < hi;
    if (!inner) { p.flags[i] |= sph::flag_fixed; p.velocity[i] = {}; }
    else { p.velocity[i] = Vec3{g(rng), g(rng), g(rng)} * noise; ++nin; }
  }
  run.solver->initialise();
  auto t0 = std::chrono::steady_clock::now();
  const double a = dp * std::exp(strain);
  auto mind = [&]() { double m = 1e30; for (std::size_t i = 0; i < p.size(); ++i) { if (p.is_fixed(i)) continue; for (auto j : run.solver->neighbours().of(i)) { double d = norm(p.position[i] - p.position[j]); if (d < m) m = d; } } return m / a; };
  double sxx = 0; for (std::size_t i = 0; i < p.size(); ++i) if (!p.is_fixed(i)) sxx += p.state[i].stress().xx; 
  printf("n=%d eps=%.2f strain=%.4f inner=%zu mean sxx=%.3g Pa dt=%.3g\n", n, eps, strain, nin, sxx / nin, run.solver->dt());
  for (int s = 1; s <= steps; ++s) { run.solver->step(); if (s % (steps/10) == 0) printf("  step %d t=%.3g min d/a=%.4f\n", s, run.solver->time(), mind()); }
  printf("wall %.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}
