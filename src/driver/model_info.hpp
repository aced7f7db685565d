#pragma once
// `scribesph info`: the model a case resolves to, without running it — particle counts per
// material and face group, fibre ratio, the grain's placement, the time step and number of steps,
// and memory and run-time estimates.
//
// The counts come from setup::census_workpiece, without building the particles: seconds and a few
// megabytes for any size up to 10^10 particles. The grain is set up against a stand-in workpiece
// (the block's corners: setup::stand_in_workpiece). The memory estimate is the one `scribesph run`
// checks before it builds anything (driver/model_memory.hpp).
//
// The run-time estimate comes from a timed sample: a copy of the case with the same spacing, materials,
// fibres and solver settings but a block shrunk (about its front-top-centre, keeping the aspect
// ratio) to at most `sample_particles`, run for `sample_steps` steps without the grain. The
// particle-steps per second of the sample, times the full model's particles and steps, give the
// estimate; the grain's contact adds a few per cent (docs/performance.md).
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/vec3.hpp"
#include "driver/model_memory.hpp"
#include "parallel/scaling_model.hpp"
#include "setup/case.hpp"

namespace scribesph::driver {

struct InfoOptions {
  bool sample = true;
  std::size_t sample_particles = 30000;
  int sample_steps = 20;
  int threads = 0;  // 0: OpenMP's default
  // Rank counts to estimate a distributed run for (parallel/scaling_model.hpp), each rank with the
  // sample's threads; needs the sample.
  std::vector<int> ranks;
};

struct ModelInfo {
  std::string source;
  std::size_t nx = 0, ny = 0, nz = 0;
  double spacing = 0.0, smoothing_length = 0.0;
  std::size_t particles = 0;  // the model's: the graded block's when workpiece.grading.levels > 1
  // The graded block (docs/grading.md): particles per level, finest first ({particles} for the
  // uniform block), the fine box, and the uniform block at the fine spacing for comparison. The
  // material, face and fixed counts below are the graded block's (its memory: estimate_memory).
  int levels = 1;
  std::vector<std::size_t> particles_by_level;
  std::size_t uniform_particles = 0;
  Vec3 fine_min, fine_max;
  bool fine_box_from_grain = false;
  // The levels that place the fibres and pores themselves (setup::level_phases); the coarser ones
  // carry the homogenised material. levels when the block has neither.
  int resolved_levels = 1;
  std::vector<std::pair<std::string, std::size_t>> particles_per_material;
  std::optional<double> fiber_ratio;
  std::size_t pores_removed = 0;
  std::vector<std::pair<std::string, std::size_t>> face_groups;  // name, particles on that face
  std::vector<std::string> fixed_faces;
  std::size_t fixed_particles = 0;
  // Grain (when [tool] is present).
  bool has_grain = false;
  std::size_t grains = 0;  // the case's grains (the figures below are the first's)
  Vec3 grain_start;              // reference point at t = 0, m
  Vec3 grain_velocity;           // m/s
  double travel_to_block = 0.0;  // m
  double travel_through_block = 0.0;
  // m of travel after which the grain can meet no particle of the block at rest (its bounding box
  // beyond the block by one spacing, moving away): the run stops there (driver/time_loop).
  double travel_to_leave = 0.0;
  double penalty_stiffness = 0.0;  // N/m per particle
  std::size_t grain_triangles = 0;
  // Time.
  double end_time = 0.0;  // s
  double dt = 0.0;        // s, the first step's CFL time step
  double steps = 0.0;     // end_time / dt
  std::vector<std::string> warnings;  // e.g. run.travel far past the end of the cut
  bool counts_exact = true;  // false: the pores' share is extrapolated (setup/census.hpp)
  // Memory: the run's estimate from the counts (driver/model_memory.hpp) and what the machine has.
  MemoryEstimate memory;
  AvailableMemory available;
  bool fits_in_memory() const { return !available.bytes || memory.total_bytes() <= *available.bytes; }
  // Run-time estimate (when sampled).
  std::size_t sample_particles = 0;
  int sample_steps = 0;
  int threads = 0;
  double sample_bytes_per_particle = 0.0;  // measured on the sample (surface-heavy: fewer neighbours)
  double particle_steps_per_second = 0.0;
  double estimated_wall_seconds = 0.0;
  // Distributed runs (InfoOptions::ranks), with the network the model assumes.
  std::vector<parallel::ScalingEstimate> scaling;
  parallel::ScalingInputs scaling_inputs;
};

ModelInfo describe_case(const setup::Case& c, const InfoOptions& options);
std::string format_info(const ModelInfo& info);
std::string info_json(const ModelInfo& info);

}  // namespace scribesph::driver
