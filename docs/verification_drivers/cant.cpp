#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <chrono>
#include "sph/solver_fixture.hpp"
using namespace scribesph;
namespace t = scribesph::testing;
int main(int argc, char** argv) {
  int nh = atoi(argv[1]), nl = atoi(argv[2]), nw = atoi(argv[3]), root = atoi(argv[4]);
  double eps = atof(argv[5]), alpha = argc > 6 ? atof(argv[6]) : 0.0;
  int kern = argc > 7 ? atoi(argv[7]) : 0;
  double sf = argc > 8 ? atof(argv[8]) : 1.3;
  double v0 = argc > 9 ? atof(argv[9]) : 0.5;
  const double dp = 1e-6, pi = M_PI;
  setup::Case c = t::block_case(root + nl, nw, nh, dp);
  c.solver.viscosity_alpha = alpha; c.solver.viscosity_beta = 0; c.solver.artificial_stress = eps;
  c.solver.smoothing_factor = sf;
  if (kern) c.solver.kernel = setup::KernelKind::cubic_spline;
  auto run = t::make_run(c);
  sph::Particles& p = run.workpiece.particles;
  const double length = nl * dp, x0 = root * dp, H = nh * dp;
  const double bl = 1.87510407, k = bl / length;
  const double sg = (std::cos(bl) + std::cosh(bl)) / (std::sin(bl) + std::sinh(bl));
  auto mode = [&](double x) { double s = k * (x - x0); return (std::cos(s) - std::cosh(s)) - sg * (std::sin(s) - std::sinh(s)); };
  const double tipm = mode(x0 + length);
  std::size_t tip = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.position[i].x < x0) { p.flags[i] |= sph::flag_fixed; continue; }
    p.velocity[i] = {0, 0, v0 * mode(p.position[i].x) / tipm};
    if (p.position[i].x > p.position[tip].x) tip = i;
  }
  auto Tof = [&](double E) { double w = bl*bl/(length*length)*std::sqrt(E*H*H/12.0/t::test_density); return 2*pi/w; };
  const double Tbeam = Tof(t::test_youngs), Tplate = Tof(t::test_youngs/(1-t::test_poisson*t::test_poisson));
  run.solver->initialise();
  auto t0 = std::chrono::steady_clock::now();
  std::vector<double> cr; double pv = 0, pt = 0;
  // mean tip velocity over tip cross-section
  std::vector<std::size_t> tips; for (std::size_t i=0;i<p.size();++i) if (p.position[i].x > p.position[tip].x - 0.5*dp) tips.push_back(i);
  std::vector<double> z0; for (auto i: tips) z0.push_back(p.position[i].z);
  const bool disp = getenv("DISP") != nullptr;
  auto tipv = [&]() { double s=0; for (std::size_t k=0;k<tips.size();++k) s += disp ? p.position[tips[k]].z - z0[k] : p.velocity[tips[k]].z; return s/tips.size(); };
  pv = disp ? 1e-30 : tipv();
  long steps = 0;
  int ncross = getenv("NCROSS") ? atoi(getenv("NCROSS")) : 2;
  while ((int)cr.size() < ncross && run.solver->time() < 2.5 * Tplate) {
    run.solver->step(); ++steps;
    double v = tipv(), now = run.solver->time();
    if ((v < 0) != (pv < 0)) cr.push_back(pt + (now - pt) * pv / (pv - v));
    pv = v; pt = now;
  }
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double T1 = cr.size() >= 2 ? (disp ? cr[1] : 2*(cr[1]-cr[0])) : -1, T2 = cr.size() >= 4 ? (cr[3]-cr[1]) : -1;
  printf("nh=%d nl=%d nw=%d root=%d eps=%.2f alpha=%.2f kern=%d sf=%.2f N=%zu steps=%ld wall=%.1fs  T(half)=%.4g T/Tbeam=%.4f T/Tplate=%.4f  Tfull/Tbeam=%.4f\n",
    nh, nl, nw, root, eps, alpha, kern, sf, p.size(), steps, wall, T1, T1/Tbeam, T1/Tplate, T2/Tbeam);
}
