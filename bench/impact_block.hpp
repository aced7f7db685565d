#pragma once
// The benchmarks' case (bench_solver, bench_gpu): a JH-2 (sic_matrix) block of edge³ particles at
// 1 µm spacing, fixed at the bottom, set in motion by a slab 4 µm thick at 200 m/s at x = 0 so that
// the material update runs its elastic and plastic branches.
#include "setup/case.hpp"

namespace scribesph::bench {

inline setup::Case impact_block(int edge) {
  setup::Case c;
  c.source = "<bench>";
  const double dp = 1e-6;
  c.workpiece.size = {edge * dp, edge * dp, edge * dp};
  c.workpiece.spacing = dp;
  c.workpiece.material = "matrix";
  c.workpiece.fixed = {"bottom"};
  setup::MaterialSettings m;
  m.name = "matrix";
  m.model = "jh2";
  m.preset = "sic_matrix";
  c.materials = {m};
  const double half = 0.5 * edge * dp;
  c.workpiece.velocity_regions = {{{0, -half, -edge * dp}, {4 * dp, half, 0}, {200.0, 0, 0}}};
  return c;
}

}  // namespace scribesph::bench
