#include <cstdio>
#include <cstdlib>
#include "sph/solver_fixture.hpp"
#include "sph/velocity_gradient.hpp"
using namespace scribesph;
int main(int argc, char** argv) {
  int nh = atoi(argv[1]); double sf = atof(argv[2]);
  setup::Case c = testing::block_case(20, 6, nh);
  c.solver.smoothing_factor = sf;
  auto run = testing::make_run(c);
  auto& p = run.workpiece.particles;
  double zc = -0.5 * nh * 1e-6;
  // bending velocity field: v_x = -(x-xc)(z-zc), v_z = (x-xc)^2/2 (scaled to um units)
  for (std::size_t i = 0; i < p.size(); ++i) { double x = p.position[i].x*1e6 - 10, z = (p.position[i].z - zc)*1e6; p.velocity[i] = {-x*z, 0, 0.5*x*x}; }
  run.solver->initialise();
  std::vector<double> vol(p.size()); for (std::size_t i=0;i<p.size();++i) vol[i]=p.mass[i]/p.density[i];
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::abs(p.position[i].x*1e6 - 10.5) > 1e-6 || std::abs(p.position[i].y*1e6 - 0.5) > 1e-6) continue;
    Mat3 l = sph::velocity_gradient(p, run.solver->neighbours().of(i), vol, run.solver->kernel(), i);
    double z = (p.position[i].z - zc)*1e6;
    printf("z-zc=%5.2f  L_xx=%8.4f exact=%8.4f  ratio=%.3f\n", z, l(0,0)*1e-6, -z, l(0,0)*1e-6/(-z));
  }
}
