#include "driver/model_info.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "geometry/lattice.hpp"
#include "setup/census.hpp"
#include "setup/fixed_faces.hpp"
#include "setup/build.hpp"
#include "setup/grading.hpp"
#include "setup/grain.hpp"
#include "sph/solver.hpp"

namespace scribesph::driver {
namespace {

// cfl * h / max_i (c_i + |v_i|) at the initial state: the solver's first time step, unless the
// grain's contact limit is smaller (describe_case takes the smaller). Not sph::stable_time_step:
// that rounds cfl * (h / s) and gives +inf without a signal speed, this (cfl * h) / s and 0, which
// `info` has always printed; the two may differ in the last bit.
double initial_time_step(const sph::SolverParameters& p, const setup::WorkpieceCensus& census) {
  const double h = p.smoothing_factor * p.spacing;
  return census.max_signal_speed > 0.0 ? p.cfl * h / census.max_signal_speed : 0.0;
}

// The case with its block shrunk to at most `max_particles`, keeping x = 0, y = 0 and z = 0 where
// they are, so that the fibre layout (placed against those) is the full model's near the surface.
setup::Case sample_case(const setup::Case& c, std::size_t particles, std::size_t max_particles) {
  setup::Case s = c;
  s.grains.clear();
  s.output.probes.clear();
  if (particles > max_particles) {
    const double f = std::cbrt(static_cast<double>(max_particles) / static_cast<double>(particles));
    const double min_size = 4.0 * c.workpiece.spacing;
    s.workpiece.size = {std::max(min_size, c.workpiece.size.x * f), std::max(min_size, c.workpiece.size.y * f),
                        std::max(min_size, c.workpiece.size.z * f)};
  }
  s.workpiece.velocity_regions.clear();  // they may lie outside the shrunk block
  s.workpiece.porosity.reset();          // pores are few per cent of the particles: no effect on cost
  s.workpiece.grading.reset();           // the fine level's rate
  return s;
}

// The block as counted: lattice, particles per material and face, fixed particles.
void describe_workpiece(const setup::Case& c, const setup::WorkpieceCensus& census, const setup::Workpiece& w,
                        ModelInfo& info) {
  info.nx = w.lattice.nx;
  info.ny = w.lattice.ny;
  info.nz = w.lattice.nz;
  info.spacing = w.solver.spacing;
  info.smoothing_length = w.solver.smoothing_factor * w.solver.spacing;
  info.particles = census.particles;
  info.counts_exact = census.exact;
  for (std::size_t m = 0; m < w.material_names.size(); ++m)
    info.particles_per_material.emplace_back(w.material_names[m], w.particles_per_material[m]);
  info.fiber_ratio = w.fiber_ratio;
  info.pores_removed = w.pores_removed;
  info.fixed_particles = w.fixed_particles;
  for (const geometry::FaceBit bit : {geometry::face_top, geometry::face_bottom, geometry::face_front,
                                      geometry::face_back, geometry::face_left, geometry::face_right,
                                      geometry::face_front_lower_half})
    info.face_groups.emplace_back(std::string(geometry::face_name(bit)), census.on_face(bit));
  info.fixed_faces = c.workpiece.fixed;
}

// What the grain sets for the run's length and step.
struct GrainLimits {
  double time_to_leave = std::numeric_limits<double>::infinity();  // when the grain leaves the block
  double contact_dt = INFINITY;  // the penalty springs' limit on the step (docs/stability.md)
};

// The grain's limits; `first` also puts its start, speed and stiffness into `info` (the first
// grain's are reported).
GrainLimits describe_grain(const setup::Grain& grain, const setup::Workpiece& w, ModelInfo& info, bool first) {
  GrainLimits limits;
  // A curved path is searched up to a travel of twice the block's and the grain's extent.
  const geometry::Box& grain_box = grain.contact->surface().bounds();
  const double reach = 2.0 * (norm(w.lattice.upper_corner() - w.lattice.lower_corner()) +
                              norm(grain_box.max - grain_box.min));
  limits.time_to_leave =
      grain.contact->leaving_time(w.particles, w.lattice.spacing, grain.contact->path().time_at_length(reach));
  limits.contact_dt = grain.contact->stable_dt(w.particles);
  if (!first) return limits;
  info.has_grain = true;
  info.grain_start = grain.contact->position(0.0);
  info.grain_velocity = grain.contact->velocity(0.0);
  info.travel_to_block = grain.travel_to_block;
  info.travel_through_block = grain.travel_through_block;
  info.penalty_stiffness = grain.contact->penalty().normal_stiffness;
  info.grain_triangles = grain.geometry.mesh.triangles.size();
  return limits;
}

// The graded block (docs/grading.md): the fine box, and the block built (it is small by design) for
// its particles per level, per material and face, the pores it cut and its fixed particles.
void describe_grading(const setup::Case& c, ModelInfo& info) {
  info.uniform_particles = info.particles;
  info.levels = c.workpiece.levels();
  if (info.levels == 1) {
    info.particles_by_level = {info.particles};
    return;
  }
  const setup::GradedLayout layout = setup::graded_layout(c);
  info.fine_min = layout.box.min;
  info.fine_max = layout.box.max;
  info.fine_box_from_grain = layout.box.from_grain;
  const setup::Workpiece w = setup::build_workpiece(c);
  const sph::Particles& p = w.particles;
  info.particles = p.size();
  info.particles_by_level.assign(static_cast<std::size_t>(info.levels), 0);
  const double h0 = c.solver.smoothing_factor * c.workpiece.spacing;
  for (const double h : p.smoothing_length) ++info.particles_by_level[static_cast<std::size_t>(setup::level_of(h, h0))];
  info.particles_per_material.clear();
  for (std::size_t m = 0; m < w.material_names.size(); ++m)
    info.particles_per_material.emplace_back(w.material_names[m], w.particles_per_material[m]);
  info.pores_removed = w.pores_removed;
  info.fixed_particles = w.fixed_particles;
  info.resolved_levels = w.resolved_levels;
  for (auto& [name, count] : info.face_groups) {
    const std::uint8_t bit = geometry::face_mask_from_names({name}, "workpiece.fixed");
    count = static_cast<std::size_t>(std::count_if(p.faces.begin(), p.faces.end(), [&](std::uint8_t f) { return (f & bit) != 0; }));
  }
  info.counts_exact = true;
  for (std::size_t l = 1; l < info.particles_by_level.size(); ++l) {
    if (info.particles_by_level[l] != 0) continue;
    info.warnings.push_back(fmt::format(
        "level {} of workpiece.grading.levels holds no particle: the finer levels' layers fill the block, and {} "
        "levels give the same block",
        l, l));
    break;
  }
}

// A few steps of a shrunk copy of the model, timed: the rate, the memory per particle and the
// scaling estimates that follow from them.
void measure_sample(const setup::Case& c, const setup::WorkpieceCensus& census, const setup::Workpiece& w,
                    const InfoOptions& options, ModelInfo& info) {
  setup::Workpiece sw = setup::build_workpiece(sample_case(c, info.uniform_particles, options.sample_particles));
  info.sample_particles = sw.particles.size();
  info.sample_steps = options.sample_steps;
  info.threads = omp_get_max_threads();
  sph::Particles& particles = sw.particles;
  sph::Solver solver(particles, std::move(sw.materials), sw.solver);
  solver.initialise();
  info.sample_bytes_per_particle = static_cast<double>(solver.memory_bytes()) / static_cast<double>(info.sample_particles);
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < options.sample_steps; ++s) solver.step();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  info.particle_steps_per_second =
      seconds > 0 ? static_cast<double>(info.sample_particles) * options.sample_steps / seconds : 0.0;
  if (info.particle_steps_per_second > 0)
    info.estimated_wall_seconds = static_cast<double>(info.particles) * info.steps / info.particle_steps_per_second;
  parallel::ScalingInputs& in = info.scaling_inputs;
  in.block_lo = census.lattice.lower_corner();
  in.block_hi = census.lattice.upper_corner();
  in.particles = static_cast<double>(info.particles);
  in.steps = info.steps;
  in.list_radius = sph::list_radius(w.solver);
  in.rate_per_thread = info.particle_steps_per_second / info.threads;
  in.halo_bytes_per_particle = static_cast<double>(sph::Solver::halo_bytes_per_particle_step());
  in.model_bytes = static_cast<double>(info.memory.total_bytes());
  in.bytes_per_particle = info.memory.bytes_per_particle();
  for (const int ranks : options.ranks) info.scaling.push_back(parallel::estimate_scaling(in, ranks, info.threads));
}

}  // namespace

ModelInfo describe_case(const setup::Case& c, const InfoOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  ModelInfo info;
  info.source = c.source;
  // Counted, not built: any size answers in seconds (setup/census.hpp).
  const setup::WorkpieceCensus census = setup::census_workpiece(c);
  const setup::Workpiece w = setup::stand_in_workpiece(c, census);
  describe_workpiece(c, census, w, info);
  info.memory = estimate_memory(c, census);
  info.available = available_memory();

  // The first grain described; with several ([[tools]]) the cut lasts until the last has left, and
  // the stiffest contact sets the step.
  const std::vector<setup::Grain> grains_built = setup::build_grains(c, w);
  std::vector<const contact::GrainContact*> grains;
  GrainLimits limits;
  for (const setup::Grain& g : grains_built) {
    const GrainLimits own = describe_grain(g, w, info, grains.empty());
    limits.time_to_leave = grains.empty() ? own.time_to_leave : std::max(limits.time_to_leave, own.time_to_leave);
    limits.contact_dt = std::min(limits.contact_dt, own.contact_dt);
    grains.push_back(g.contact.get());
  }
  info.grains = grains.size();
  const contact::GrainContact* grain = grains.empty() ? nullptr : grains.front();
  info.end_time = setup::run_end_time(c, grains);
  for (const contact::GrainContact* g : grains) setup::check_fixed_faces(c, w.lattice, *g, info.end_time);
  describe_grading(c, info);
  if (std::isfinite(limits.time_to_leave)) {
    info.travel_to_leave = setup::travel(grain, limits.time_to_leave);
    if (info.end_time > 1.1 * limits.time_to_leave) {
      info.warnings.push_back(fmt::format(
          "the run goes {:.3g} times as far as the cut: the grain leaves the block after {:.4g} um of travel "
          "(t = {:.4g} us), where the run will stop; check run.travel and run.end_time",
          info.end_time / limits.time_to_leave, info.travel_to_leave * 1e6, limits.time_to_leave * 1e6));
    }
  }
  info.dt = std::min(initial_time_step(w.solver, census), limits.contact_dt);
  info.steps = info.dt > 0 ? std::ceil(info.end_time / info.dt) : 0.0;
  if (options.sample) measure_sample(c, census, w, options, info);
  return info;
}

namespace {
std::string duration_text(double s) {
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.1f} min", s / 60);
  if (s < 172800) return fmt::format("{:.1f} h", s / 3600);
  return fmt::format("{:.1f} days", s / 86400);
}
}  // namespace

std::string format_info(const ModelInfo& i) {
  std::string out = fmt::format("case            {}\n", i.source);
  out += fmt::format("lattice         {} x {} x {} at {:.4g} um (h = {:.4g} um)\n", i.nx, i.ny, i.nz, i.spacing * 1e6,
                     i.smoothing_length * 1e6);
  if (i.levels > 1) {
    std::string levels;
    for (std::size_t l = 0; l < i.particles_by_level.size(); ++l)
      levels += fmt::format("{}{} at {:.4g} um", l ? ", " : "", i.particles_by_level[l], i.spacing * 1e6 * (1 << l));
    out += fmt::format("particles       {} in {} levels ({}); the uniform block at {:.4g} um has {} ({:.3g} times as "
                       "many)\n",
                       i.particles, i.levels, levels, i.spacing * 1e6, i.uniform_particles,
                       i.particles ? static_cast<double>(i.uniform_particles) / static_cast<double>(i.particles) : 0.0);
    out += fmt::format("fine box        ({:.4g}, {:.4g}, {:.4g}) .. ({:.4g}, {:.4g}, {:.4g}) um{}\n", i.fine_min.x * 1e6,
                       i.fine_min.y * 1e6, i.fine_min.z * 1e6, i.fine_max.x * 1e6, i.fine_max.y * 1e6,
                       i.fine_max.z * 1e6, i.fine_box_from_grain ? " (the grain's swept volume and the margin)" : "");
    if (i.resolved_levels < i.levels && (i.fiber_ratio || i.pores_removed)) {
      const std::string which = i.resolved_levels + 1 == i.levels
                                    ? fmt::format("level {} is", i.resolved_levels)
                                    : fmt::format("levels {} .. {} are", i.resolved_levels, i.levels - 1);
      out += fmt::format("                {} too coarse for the fibres and pores: a homogenised material there\n", which);
    }
  } else {
    out += fmt::format("particles       {}{}\n", i.particles,
                       i.counts_exact ? "" : " (the pores' share extrapolated from the first million pores)");
  }
  const std::size_t counted = i.particles;  // what the materials add up to
  for (const auto& [name, n] : i.particles_per_material)
    out += fmt::format("  {:<14}{} ({:.2f} %)\n", name, n, counted ? 100.0 * n / counted : 0.0);
  if (i.fiber_ratio) out += fmt::format("fibre ratio     {:.2f} % (fibre particles / all particles)\n", 100.0 * *i.fiber_ratio);
  if (i.pores_removed) out += fmt::format("pores           {} particles removed\n", i.pores_removed);
  out += "face groups    ";
  for (const auto& [name, n] : i.face_groups) {
    const bool fixed = std::find(i.fixed_faces.begin(), i.fixed_faces.end(), name) != i.fixed_faces.end();
    out += fmt::format(" {} {}{}", name, n, fixed ? " (fixed)" : "");
  }
  out += fmt::format("\nfixed particles {}\n", i.fixed_particles);
  if (i.has_grain) {
    if (i.grains > 1) out += fmt::format("grains          {} ([[tools]]); the first:\n", i.grains);
    out += fmt::format("grain           {} triangles, reference point at ({:.4g}, {:.4g}, {:.4g}) um, velocity "
                       "({:.4g}, {:.4g}, {:.4g}) m/s\n",
                       i.grain_triangles, i.grain_start.x * 1e6, i.grain_start.y * 1e6, i.grain_start.z * 1e6,
                       i.grain_velocity.x, i.grain_velocity.y, i.grain_velocity.z);
    out += fmt::format("                first contact after {:.4g} um of travel; {:.4g} um through the block; "
                       "penalty stiffness {:.4g} N/m per particle\n",
                       i.travel_to_block * 1e6, i.travel_through_block * 1e6, i.penalty_stiffness);
    out += fmt::format("                leaves the block after {:.4g} um of travel (estimated with the block at rest; the run stops where the grain can meet no particle again)\n",
                       i.travel_to_leave * 1e6);
  }
  out += fmt::format("time            end {:.4g} us, dt {:.4g} ns, {:.0f} steps, {:.3g} particle-steps\n",
                     i.end_time * 1e6, i.dt * 1e9, i.steps, i.steps * static_cast<double>(i.particles));
  out += fmt::format("memory          about {} ({:.0f} B/particle, {} neighbours each); {}\n",
                     bytes_text(i.memory.total_bytes()), i.memory.bytes_per_particle(), i.memory.neighbours_per_particle,
                     i.available.bytes ? fmt::format("{} available ({}){}", bytes_text(*i.available.bytes), i.available.source,
                                                     i.fits_in_memory() ? "" : ": too large, `scribesph run` refuses it")
                                       : std::string("the available memory is unknown"));
  for (const std::string& w : i.warnings) out += fmt::format("warning         {}\n", w);
  if (i.sample_particles) {
    out += fmt::format("sample          {} particles, {} steps, {} threads: {:.3g} particle-steps/s, {:.0f} B/particle\n",
                       i.sample_particles, i.sample_steps, i.threads, i.particle_steps_per_second,
                       i.sample_bytes_per_particle);
    out += fmt::format("estimate        run time {} with {} thread(s)\n", duration_text(i.estimated_wall_seconds), i.threads);
  }
  for (const parallel::ScalingEstimate& e : i.scaling) {
    const double step = e.compute_s_per_step + e.halo_s_per_step + e.collectives_s_per_step;
    out += fmt::format(
        "mpi             {} ranks x {} thread(s): {:.3g} owned + {:.3g} halo particles per rank (largest halo), {} "
        "neighbour ranks; run time {} (compute {:.0f} %, halo {:.0f} %, collectives {:.0f} %; efficiency {:.2f}); "
        "memory per rank {} while building the model, {} running (model: docs/mpi.md)\n",
        e.ranks, e.threads, e.owned_per_rank, e.max_halo, e.max_neighbours, duration_text(e.wall_s),
        100 * e.compute_s_per_step / step, 100 * e.halo_s_per_step / step, 100 * e.collectives_s_per_step / step,
        e.efficiency, bytes_text(static_cast<std::size_t>(e.setup_bytes_per_rank)),
        bytes_text(static_cast<std::size_t>(e.running_bytes_per_rank)));
  }
  return out;
}

std::string info_json(const ModelInfo& i) {
  nlohmann::json j;
  j["case"] = i.source;
  j["lattice"] = {i.nx, i.ny, i.nz};
  j["spacing_m"] = i.spacing;
  j["smoothing_length_m"] = i.smoothing_length;
  j["particles"] = i.particles;
  j["levels"] = i.levels;
  j["particles_by_level"] = i.particles_by_level;
  if (i.levels > 1) {
    j["uniform_particles"] = i.uniform_particles;
    j["fine_box_m"] = {{i.fine_min.x, i.fine_min.y, i.fine_min.z}, {i.fine_max.x, i.fine_max.y, i.fine_max.z}};
    j["resolved_levels"] = i.resolved_levels;
  }
  j["particles_per_material"] = nlohmann::json::object();
  for (const auto& [name, n] : i.particles_per_material) j["particles_per_material"][name] = n;
  j["fiber_ratio"] = i.fiber_ratio ? nlohmann::json(*i.fiber_ratio) : nlohmann::json(nullptr);
  j["pores_removed"] = i.pores_removed;
  j["face_groups"] = nlohmann::json::object();
  for (const auto& [name, n] : i.face_groups) j["face_groups"][name] = n;
  j["fixed_faces"] = i.fixed_faces;
  j["fixed_particles"] = i.fixed_particles;
  if (i.has_grain) {
    j["tool"] = {{"start_m", {i.grain_start.x, i.grain_start.y, i.grain_start.z}},
                 {"velocity_m_s", {i.grain_velocity.x, i.grain_velocity.y, i.grain_velocity.z}},
                 {"travel_to_block_m", i.travel_to_block},
                 {"travel_through_block_m", i.travel_through_block},
                 {"travel_to_leave_m", i.travel_to_leave},
                 {"penalty_stiffness_N_m", i.penalty_stiffness},
                 {"triangles", i.grain_triangles}};
    j["grains"] = i.grains;
  }
  j["end_time_s"] = i.end_time;
  j["dt_s"] = i.dt;
  j["steps"] = i.steps;
  j["warnings"] = i.warnings;
  j["counts_exact"] = i.counts_exact;
  j["estimated_memory_bytes"] = i.memory.total_bytes();
  j["memory"] = {{"bytes_per_particle", i.memory.bytes_per_particle()},
                 {"neighbours_per_particle", i.memory.neighbours_per_particle},
                 {"solver_bytes", i.memory.solver_bytes},
                 {"contact_bytes", i.memory.contact_bytes},
                 {"output_bytes", i.memory.output_bytes},
                 {"process_bytes", i.memory.process_bytes},
                 {"available_bytes", i.available.bytes ? nlohmann::json(*i.available.bytes) : nlohmann::json(nullptr)},
                 {"available_source", i.available.source},
                 {"fits", i.fits_in_memory()}};
  if (i.sample_particles) {
    j["sample"] = {{"particles", i.sample_particles}, {"steps", i.sample_steps}, {"threads", i.threads},
                   {"particle_steps_per_s", i.particle_steps_per_second},
                   {"bytes_per_particle", i.sample_bytes_per_particle}};
    j["estimated_wall_s"] = i.estimated_wall_seconds;
  }
  if (!i.scaling.empty()) {
    j["mpi"] = {{"latency_s", i.scaling_inputs.latency_s},
                {"bandwidth_bytes_per_s", i.scaling_inputs.bandwidth_bytes_per_s},
                {"halo_bytes_per_particle_step", i.scaling_inputs.halo_bytes_per_particle},
                {"list_radius_m", i.scaling_inputs.list_radius},
                {"estimates", nlohmann::json::array()}};
    for (const parallel::ScalingEstimate& e : i.scaling) {
      j["mpi"]["estimates"].push_back({{"ranks", e.ranks},
                                       {"threads", e.threads},
                                       {"owned_per_rank", e.owned_per_rank},
                                       {"max_halo", e.max_halo},
                                       {"mean_halo", e.mean_halo},
                                       {"max_neighbours", e.max_neighbours},
                                       {"compute_s_per_step", e.compute_s_per_step},
                                       {"halo_s_per_step", e.halo_s_per_step},
                                       {"collectives_s_per_step", e.collectives_s_per_step},
                                       {"estimated_wall_s", e.wall_s},
                                       {"efficiency", e.efficiency},
                                       {"setup_bytes_per_rank", e.setup_bytes_per_rank},
                                       {"running_bytes_per_rank", e.running_bytes_per_rank}});
    }
  }
  return j.dump(2) + "\n";
}

}  // namespace scribesph::driver
