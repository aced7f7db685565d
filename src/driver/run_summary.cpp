#include "driver/run_summary.hpp"

#include <omp.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <variant>
#include <vector>

#include "analysis/indentation.hpp"
#include "build_info.hpp"
#include "driver/plot.hpp"
#include "io/output_columns.hpp"
#include "io/case_hash.hpp"
#include "io/csv_writer.hpp"
#include "io/case_reader.hpp"
#include "io/atomic_file.hpp"
#include "io/json_writer.hpp"

namespace scribesph::driver {
namespace {

nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// The hash identifies what was computed, not where: the case file's name and the output folder are
// left out, so the same case run anywhere (or restarted) has the same hash.
std::string identity_hash(const setup::Case& c) {
  setup::Case identity = c;
  identity.source = "";
  identity.output.directory = "";
  return io::case_hash(io::write_resolved_case(identity));
}

bool is_indentation(const RunModel& model) {
  return model.grain() && std::holds_alternative<contact::IndentationPath>(model.grain()->path().kind());
}

// Calls f(cells) for every row of the run's table at `csv` after its header, also those before a
// restart; a row of another width than `width` (a torn last line) is left out.
template <class F>
void for_each_row(const std::filesystem::path& csv, std::size_t width, F&& f) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const std::vector<double> cells = io::read_numbers(line);
    if (cells.size() == width) f(cells);
  }
}

// The Oliver-Pharr figures of an indentation from its forces.csv: the load is ft_path_N, the force
// against the loading direction, the depth penetration_m.
analysis::IndentationResult indentation_figures(const std::filesystem::path& csv) {
  constexpr std::size_t depth_column = 9, load_column = 11;
  static_assert(io::forces_columns[depth_column] == "penetration_m" && io::forces_columns[load_column] == "ft_path_N");
  std::vector<double> depth, load;
  for_each_row(csv, io::forces_columns.size(), [&](const std::vector<double>& cells) {
    depth.push_back(cells[depth_column]);
    load.push_back(cells[load_column]);
  });
  return analysis::analyse_indentation(depth, load);
}

void add_indentation(nlohmann::json& j, const analysis::IndentationResult& r) {
  j["max_load_N"] = r.max_load_N;
  j["max_depth_m"] = r.max_depth_m;
  // Without an unloading branch (no tool.unload, or a run cut short) there is no stiffness to give.
  const bool fitted = r.unloaded && r.fit_exponent > 0.0;
  j["unloading_stiffness_N_per_m"] = fitted ? nlohmann::json(r.unloading_stiffness_N_per_m) : nlohmann::json(nullptr);
  j["residual_depth_m"] = r.unloaded ? nlohmann::json(r.residual_depth_m) : nlohmann::json(nullptr);
  j["residual_depth_measured"] = r.residual_measured;
  j["unloading_fit"] = {{"coefficient", r.fit_coefficient}, {"exponent", r.fit_exponent},
                        {"final_depth_m", r.fit_final_depth_m}, {"upper_fraction", r.fit_upper_fraction},
                        {"points", r.fit_points}, {"rms_N", r.fit_rms_N}};
}

// Why the energy account is no check of the run's accuracy for this case (empty when it is one):
// without artificial viscosity nothing damps the penalty contact, which then gains energy at every
// CFL number (docs/stability.md); the interface's gain is still reported.
std::string energy_account_caveat(const setup::Case& c) {
  const bool viscosity = c.solver.viscosity_alpha > 0.0 || c.solver.viscosity_beta > 0.0;
  if (viscosity || c.grains.empty()) return "";
  return "a penalty contact without artificial viscosity gains energy";
}

// Over the run's scale of energy, max |W| + K(0) + I(0) (energy.csv): the largest
// |total_J(t) - total_J(0)|, and the largest energy the grain's interface gave back, -friction_heat_J
// where it is negative (a passive interface only dissipates: what it gives back is a gain of the
// penalty contact, which total_J does not see since it counts the particles' share of the work
// exactly). Both 0 when the scale is 0.
struct EnergyDrift {
  double total = 0.0, interface_gain = 0.0;
};
EnergyDrift energy_relative_drift(const std::filesystem::path& csv) {
  static_assert(io::energy_columns[1] == "kinetic_J" && io::energy_columns[2] == "internal_J" &&
                io::energy_columns[3] == "contact_work_J" && io::energy_columns[4] == "total_J" &&
                io::energy_columns[9] == "friction_heat_J");
  double total0 = 0.0, scale = 0.0, work = 0.0, drift = 0.0, gain = 0.0;
  bool first = true;
  for_each_row(csv, io::energy_columns.size(), [&](const std::vector<double>& cells) {
    if (first) {
      total0 = cells[4];
      scale = cells[1] + cells[2];
      first = false;
    }
    work = std::max(work, std::abs(cells[3]));
    drift = std::max(drift, std::abs(cells[4] - total0));
    gain = std::max(gain, -cells[9]);
  });
  if (!(scale + work > 0.0)) return {};
  return {drift / (scale + work), gain / (scale + work)};
}

// Each grain's figures of a run of several grains (summary.json `grains`, docs/outputs.md).
nlohmann::json grains_json(const std::vector<RunSummary::GrainFigures>& grains) {
  nlohmann::json all = nlohmann::json::array();
  for (const RunSummary::GrainFigures& g : grains) {
    const ForceFigures& f = g.forces;
    all.push_back({{"peak_fn_N", optional_number(f.peak_fn)},
                   {"mean_fn_N", optional_number(f.mean_fn)},
                   {"p95_fn_N", optional_number(f.p95_fn)},
                   {"peak_fn_1mhz_N", optional_number(f.peak_fn_1mhz)},
                   {"peak_ft_N", optional_number(f.peak_ft)},
                   {"mean_ft_N", optional_number(f.mean_ft)},
                   {"mean_window_travel_m", {f.mean_from, f.mean_to}},
                   {"travel_m", g.travel},
                   {"contact_work_J", g.contact_work},
                   {"peak_penetration_m", g.peak_penetration}});
  }
  return all;
}

nlohmann::json summary_json(const setup::Case& c, const RunSummary& summary, const RunModel& model,
                            const ForceFigures& figures, std::size_t frames, bool restarted,
                            const std::optional<analysis::IndentationResult>& indentation, const nlohmann::json* mpi) {
  const sph::Solver& solver = model.solver();
  const setup::Workpiece& workpiece = model.workpiece();
  nlohmann::json j;
  j["peak_fn_N"] = optional_number(summary.peak_fn);
  j["mean_fn_N"] = optional_number(summary.mean_fn);
  j["p95_fn_N"] = optional_number(summary.p95_fn);
  j["peak_fn_1mhz_N"] = optional_number(summary.peak_fn_1mhz);
  j["peak_ft_N"] = optional_number(summary.peak_ft);
  j["mean_ft_N"] = optional_number(summary.mean_ft);
  if (model.grain()) {
    j["mean_window_travel_m"] = {figures.mean_from, figures.mean_to};
    j["travel_m"] = model.travel();
    // With several grains: the work of all, the largest penetration of any (and each in "grains").
    const double penetration = model.peak_penetration();
    j["contact_work_J"] = model.contact_work();
    // How far the penalty springs gave way (docs/contact.md, "When the penalty gives way").
    j["peak_penetration_m"] = penetration;
    j["peak_penetration_spacings"] = penetration / workpiece.lattice.spacing;
    if (indentation) add_indentation(j, *indentation);
  }
  if (!summary.grains.empty()) j["grains"] = grains_json(summary.grains);
  j["particles"] = summary.particles;
  j["particles_per_material"] = nlohmann::json::object();
  for (std::size_t m = 0; m < workpiece.material_names.size(); ++m)
    j["particles_per_material"][workpiece.material_names[m]] = workpiece.particles_per_material[m];
  if (workpiece.fiber_ratio) j["fiber_ratio"] = *workpiece.fiber_ratio;
  j["steps"] = summary.steps;
  j["neighbour_builds"] = solver.neighbours().builds();  // restored on a restart: the run's total
  j["simulated_time_s"] = summary.simulated_time;
  j["wall_s"] = summary.wall_seconds;
  j["particle_steps_per_s"] = summary.particle_steps_per_second;
  j["threads"] = omp_get_max_threads();
  if (mpi) j["mpi"] = *mpi;  // a distributed run's ranks and what its exchanges cost (docs/mpi.md)
  j["simd"] = sph::simd_isa_name(solver.simd_isa());  // the pair loops' instruction set (same bits on all)
  j["frames"] = frames;
  j["memory_bytes_per_particle"] =
      summary.particles ? static_cast<double>(solver.memory_bytes()) / summary.particles : 0.0;
  j["version"] = build::version;
  j["build_type"] = build::build_type;
  j["compiler"] = build::compiler;
  j["case_hash"] = identity_hash(c);
  j["restarted"] = restarted;
  j["continued_from"] = summary.continued_from.empty() ? nlohmann::json(nullptr)
                                                       : nlohmann::json(summary.continued_from.string());
  j["continuation"] = summary.continuation;
  j["grain_left_workpiece"] = summary.grain_left;
  j["energy_balance"] = {{"valid", summary.energy_valid},
                         {"not_valid_because", summary.energy_valid ? nlohmann::json(nullptr)
                                                                    : nlohmann::json(summary.energy_invalid_reason)},
                         {"max_relative_drift", summary.energy_relative_drift},
                         {"max_relative_interface_gain", summary.energy_relative_interface_gain}};
  j["debris"] = {{"speed_bound_m_s", summary.debris.speed_bound},
                 {"fast_particles", summary.debris.fast},
                 {"fastest_m_s", summary.debris.fastest}};
  if (summary.groove) {
    j["groove"] = {{"width_m", summary.groove->width},
                   {"depth_m", summary.groove->depth},
                   {"area_m2", summary.groove->area},
                   {"damaged_depth_m", summary.groove->damaged_depth},
                   {"damage_threshold", groove_damage_threshold}};
  } else {
    j["groove"] = nullptr;
  }
  j["damage_outside_fine"] = {{"damaged_by_level", summary.coarse_damage.damaged},
                              {"eroded_by_level", summary.coarse_damage.eroded},
                              {"max_damage_by_level", summary.coarse_damage.max_damage},
                              {"damaged_at_fine_edge", summary.coarse_damage.damaged_at_fine_edge}};
  return j;
}

}  // namespace

RunSummary summarise_run(const setup::Case& c, const RunOptions& options, const RunModel& model,
                         const Sampler& sampler, const FrameSchedule& frames, const WallClock& clock,
                         const std::filesystem::path& dir, bool restarted, const EndChecks& checks,
                         const nlohmann::json* mpi) {
  const sph::Solver& solver = model.solver();
  RunSummary summary;
  summary.particles = model.particle_count();
  summary.steps = solver.steps();
  summary.simulated_time = solver.time();
  summary.wall_seconds = clock.run_seconds();
  summary.particle_steps_per_second =
      summary.wall_seconds > 0 ? static_cast<double>(summary.particles) * summary.steps / summary.wall_seconds : 0.0;
  summary.output_directory = dir;
  summary.continued_from = options.continued_from;
  summary.continuation = options.continuation;
  summary.grain_left = model.grain_left();
  summary.travel = model.travel();
  ForceFigures figures;
  if (model.grain()) {
    figures = sampler.history().figures(model.travel());
    summary.peak_fn = figures.peak_fn;
    summary.mean_fn = figures.mean_fn;
    summary.peak_ft = figures.peak_ft;
    summary.mean_ft = figures.mean_ft;
    summary.p95_fn = figures.p95_fn;
    summary.peak_fn_1mhz = figures.peak_fn_1mhz;
    const std::vector<ForceHistory>& histories = sampler.grain_histories();
    for (std::size_t k = 0; k < histories.size(); ++k) {
      const contact::GrainContact& g = model.grain(k);
      const double travel = setup::travel(&g, solver.time());
      summary.grains.push_back({histories[k].figures(travel), travel, g.contact_work(), g.peak_penetration()});
    }
  }
  summary.debris = checks.debris;
  summary.coarse_damage = checks.coarse_damage;
  if (!checks.groove.empty()) {
    GrooveFigures mean;
    for (const GrooveBins& b : checks.groove) {
      const GrooveFigures f = groove_figures(b);
      mean.width += f.width / static_cast<double>(checks.groove.size());
      mean.depth += f.depth / static_cast<double>(checks.groove.size());
      mean.area += f.area / static_cast<double>(checks.groove.size());
      mean.damaged_depth += f.damaged_depth / static_cast<double>(checks.groove.size());
    }
    summary.groove = mean;
    io::write_file_atomically(dir / "groove.csv", groove_csv(checks.groove));
  }
  // The tables are complete and closed (TimeLoop::finish) when the run is summarised.
  summary.energy_invalid_reason = energy_account_caveat(c);
  summary.energy_valid = summary.energy_invalid_reason.empty();
  const EnergyDrift drift = energy_relative_drift(dir / "energy.csv");
  summary.energy_relative_drift = drift.total;
  summary.energy_relative_interface_gain = drift.interface_gain;
  std::optional<analysis::IndentationResult> indentation;
  if (is_indentation(model)) {
    indentation = indentation_figures(dir / "forces.csv");
    summary.indentation = true;
    summary.max_load = indentation->max_load_N;
    summary.max_depth = indentation->max_depth_m;
    if (indentation->unloaded) summary.unloading_stiffness = indentation->unloading_stiffness_N_per_m;
  }
  io::write_json(dir / "summary.json",
                 summary_json(c, summary, model, figures, frames.count(), restarted, indentation, mpi));
  if (model.grain() && options.plot) {
    summary.plot_message = plot_forces(dir / "forces.csv", dir / "forces.png", c.source);
    if (indentation) {
      const std::string why = plot_indentation(dir / "forces.csv", dir / "indentation.png", c.source, indentation);
      if (!why.empty()) summary.plot_message += (summary.plot_message.empty() ? "" : "; ") + why;
    }
  }
  return summary;
}

}  // namespace scribesph::driver
