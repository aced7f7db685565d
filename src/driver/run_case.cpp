#include "driver/run_case.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <span>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <system_error>
#include <vector>

#include "build_info.hpp"
#include "core/error.hpp"
#include "driver/force_history.hpp"
#include "driver/frame_writer.hpp"
#include "driver/plot.hpp"
#include "driver/progress.hpp"
#include "driver/stop_request.hpp"
#include "io/atomic_file.hpp"
#include "io/case_hash.hpp"
#include "io/checkpoint.hpp"
#include "io/free_space.hpp"
#include "io/case_reader.hpp"
#include "io/csv_writer.hpp"
#include "io/json_writer.hpp"
#include "io/output_columns.hpp"
#include "setup/build.hpp"
#include "setup/tool.hpp"
#include "sph/solver.hpp"

namespace scribesph::driver {
namespace fs = std::filesystem;
namespace {

// The folder must be creatable and writable, and not hold an earlier result unless forced. `key`
// names where the folder came from, "<case file>: output.directory" or "... --out", for the messages.
void prepare_output_directory(const fs::path& dir, bool force, const std::string& key) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw InputError(fmt::format("{}: '{}' exists and is not a folder", key, dir.string()));
    }
    if (!fs::is_empty(dir, ec) && !force) {
      throw InputError(fmt::format(
          "{}: '{}' already holds files; choose another folder or pass --force to "
          "overwrite", key, dir.string()));
    }
  } else {
    fs::create_directories(dir, ec);
    if (ec) {
      throw InputError(fmt::format("{}: cannot create '{}': {}", key, dir.string(), ec.message()));
    }
  }
  const fs::path probe = dir / ".scribesph-write-test";
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (!f) throw InputError(fmt::format("{}: '{}' is not writable", key, dir.string()));
  std::fclose(f);
  fs::remove(probe, ec);
}

// Probe points follow the particle nearest to them at t = 0.
std::vector<std::size_t> probe_particles(const sph::Particles& p, const std::vector<Vec3>& probes) {
  std::vector<std::size_t> out;
  for (const Vec3& x : probes) out.push_back(sph::nearest_particle(p, x));
  return out;
}

nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// The force history of the rows of forces.csv before a checkpoint (`rows` of them), read back from
// the file: the shortest decimal form written there reads back to the same doubles, so the peaks
// and means of a restarted run are those of the uninterrupted one.
void reload_force_history(const fs::path& csv, std::size_t rows, double horizontal_speed, ForceHistory& history) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header, checked by CsvWriter::append
  for (std::size_t k = 0; k < rows && std::getline(in, line); ++k) {
    std::vector<double> cells;
    const char* p = line.c_str();
    for (char* next = nullptr;; p = next + 1) {
      cells.push_back(std::strtod(p, &next));
      if (*next != ',') break;
    }
    if (cells.size() != io::forces_columns.size()) {
      throw RunError(fmt::format("cannot continue '{}': row {} has {} cells", csv.string(), k + 1, cells.size()));
    }
    history.add({cells[0], horizontal_speed * cells[0], cells[7], cells[8]});
  }
}

}  // namespace

RestartPoint load_restart(const fs::path& dir_or_file, const fs::path& case_file,
                          const std::vector<std::string>& set_args) {
  RestartPoint r;
  std::error_code ec;
  r.file = fs::is_directory(dir_or_file, ec) ? dir_or_file / io::checkpoint_file_name : dir_or_file;
  if (!fs::exists(r.file, ec)) {
    throw InputError(fmt::format("--restart {}: no checkpoint '{}' (a run writes {} into its output folder)",
                                 dir_or_file.string(), r.file.string(), io::checkpoint_file_name));
  }
  r.checkpoint = io::read_checkpoint(r.file);
  const fs::path folder = r.file.has_parent_path() ? r.file.parent_path() : fs::path(".");
  const std::string source = (folder / "case.toml").string();
  for (const std::string& set : set_args) {
    if (set.rfind("run.", 0) != 0) {
      throw InputError(fmt::format("{}: --set {}: a restart continues the same run; only run.end_time and "
                                   "run.travel may change",
                                   r.file.string(), set));
    }
  }
  toml::table table = io::parse_case_text(r.checkpoint.case_text, source);
  io::apply_overrides(table, set_args, source);
  r.c = io::read_case(table, source);
  io::check_materials(table, r.c);
  r.c.output.directory = folder.string();
  if (!case_file.empty()) {
    setup::Case given = io::load_case(case_file, {});
    given.source = r.c.source;
    given.run = r.c.run;
    given.output.directory = r.c.output.directory;
    if (!(given == r.c)) {
      throw InputError(fmt::format("{}: --restart {}: the case is not the one the checkpoint was written for "
                                   "(compare with {}); restart without a case file to continue as it was",
                                   case_file.string(), r.file.string(), source));
    }
  }
  return r;
}

RunSummary run_case(const setup::Case& input, const RunOptions& options, RestartPoint* restart) {
  setup::Case c = restart ? restart->c : input;
  if (!options.output_directory.empty()) {
    if (restart && fs::weakly_canonical(options.output_directory) != fs::weakly_canonical(c.output.directory)) {
      throw InputError(fmt::format("--out {} --restart {}: a restarted run continues in the checkpoint's folder; "
                                   "leave out --out",
                                   options.output_directory.string(), restart->file.string()));
    }
    c.output.directory = options.output_directory.string();
  }
  if (options.threads > 0) omp_set_num_threads(options.threads);

  // Everything that can fail on input is done before the first file is written.
  setup::Workpiece workpiece = setup::build_workpiece(c);
  std::optional<setup::Tool> tool;
  if (c.tool) tool = setup::build_tool(c, workpiece);
  contact::GrainContact* grain = tool ? tool->contact.get() : nullptr;
  if (restart) {
    const io::Checkpoint& ck = restart->checkpoint;
    if (ck.particles.size() != workpiece.particles.size() || ck.grain.has_value() != (grain != nullptr)) {
      throw InputError(fmt::format("{}: the checkpoint holds {} particles{}, the case builds {}{}", restart->file.string(),
                                   ck.particles.size(), ck.grain ? " and a grain" : "", workpiece.particles.size(),
                                   grain ? " and a grain" : ""));
    }
  }

  // The run ends at end_time or when the grain has travelled run.travel, whichever comes first.
  // Travel is the horizontal distance along the direction of travel (inclination aside).
  const double horizontal_speed = setup::horizontal_speed(grain);
  const double end_time = setup::run_end_time(c, horizontal_speed);
  const Vec3 travel_direction =
      grain ? Vec3{grain->motion().velocity.x, grain->motion().velocity.y, 0.0} * (1.0 / horizontal_speed) : Vec3{};

  const fs::path dir = c.output.directory;
  const std::string dir_key =
      fmt::format("{}: {}", c.source, options.output_directory.empty() ? "output.directory" : "--out");
  // Room for the first frames and two checkpoints (the old one stays until the new one is complete).
  const std::size_t n = workpiece.particles.size();
  io::require_free_space(dir, 2 * io::frame_bytes_estimate(n) + 2 * io::checkpoint_bytes_estimate(n), dir_key,
                         "two frames and two checkpoints");
  if (restart) {
    prepare_output_directory(dir, true, dir_key);
  } else {
    prepare_output_directory(dir, options.force, dir_key);
  }

  const std::string resolved_case = io::write_resolved_case(c);
  if (!restart) io::write_file_atomically(dir / "case.toml", resolved_case);
  sph::Particles& particles = workpiece.particles;
  // Probes follow the particles nearest to them at t = 0, found in the set-up's particles (on a
  // restart, before they are replaced by the checkpoint's, which have moved).
  const std::vector<std::size_t> probes = probe_particles(particles, c.output.probes);
  io::OutputBookkeeping book;
  if (restart) {
    particles = std::move(restart->checkpoint.particles);
    book = restart->checkpoint.output;
    if (grain) grain->restore(std::move(*restart->checkpoint.grain));
  }
  const std::vector<std::string> material_names = workpiece.material_names;
  sph::Solver solver(particles, std::move(workpiece.materials), workpiece.solver, grain);

  auto open_table = [&](const char* name, std::span<const std::string_view> columns, std::uint64_t rows) {
    return restart ? io::CsvWriter::append(dir / name, columns, rows) : io::CsvWriter::create(dir / name, columns);
  };
  io::CsvWriter energy = open_table("energy.csv", io::energy_columns, book.energy_rows);
  std::optional<io::CsvWriter> probe_csv;
  if (!probes.empty()) probe_csv = open_table("probes.csv", io::probes_columns, book.probe_rows);
  std::optional<io::CsvWriter> force_csv;
  if (grain) force_csv = open_table("forces.csv", io::forces_columns, book.force_rows);
  ForceHistory history(tool ? tool->travel_to_block : 0.0, tool ? tool->travel_through_block : 0.0);
  if (restart && grain) reload_force_history(dir / "forces.csv", book.force_rows, horizontal_speed, history);
  std::optional<FrameWriter> frames_storage;
  if (restart) frames_storage.emplace(dir, book.frames_written, book.last_frame_time);
  else frames_storage.emplace(dir);
  FrameWriter& frames = *frames_storage;

  const double wall_before = restart ? book.wall_seconds : 0.0;
  const auto wall_start = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(); };
  if (restart) {
    solver.restore(restart->checkpoint.solver);
  } else {
    solver.initialise();
  }
  const double sample_interval = 1.0 / c.output.force_sample_rate;
  double next_sample = restart ? book.next_sample_time : 0.0;
  double next_frame = restart ? book.next_frame_time : 0.0;
  const std::optional<double> checkpoint_interval = c.output.checkpoint_interval;
  double next_checkpoint = restart ? book.next_checkpoint_time : checkpoint_interval.value_or(INFINITY);
  double last_checkpoint_wall = 0.0;
  const fs::path checkpoint_file = dir / io::checkpoint_file_name;
  std::optional<double> checkpoint_time;  // of the last checkpoint written or restarted from
  if (restart) checkpoint_time = restart->checkpoint.solver.time;
  Progress progress(options.quiet, end_time);

  auto sample = [&] {
    const double t = solver.time();
    const sph::EnergyMomentum e = solver.energy_momentum();
    // The penalty springs hold part of the grain's work (a fifth of it in a frictionless indentation):
    // the balance counts it, so total_J stays constant up to the time integration's error.
    // Friction turns the rest of the interface's share into heat; erosion carries energy out of the
    // model (docs/outputs.md, energy.csv).
    const double work = grain ? grain->contact_work() : 0.0;
    const double spring = grain ? grain->spring_energy() : 0.0;
    const double heat = grain ? grain->friction_heat() : 0.0;
    const double total = e.total_kinetic() + e.total_internal() + spring + heat - work;
    energy.row(t, e.kinetic, e.internal, work, total, e.momentum.x, e.momentum.y, e.momentum.z, spring, heat,
               e.eroded_kinetic, e.eroded_internal);
    for (std::size_t k = 0; k < probes.size(); ++k) {
      const std::size_t i = probes[k];
      const material::PointState& s = particles.state[i];
      const Vec3 x = particles.position[i], v = particles.velocity[i];
      probe_csv->row(t, static_cast<std::int64_t>(k), x.x, x.y, x.z, v.x, v.y, v.z, s.pressure,
                     std::sqrt(1.5 * ddot(s.deviatoric_stress, s.deviatoric_stress)),
                     s.effective_plastic_strain, s.damage);
    }
    if (grain) {
      const Vec3 r = grain->position(t), f = grain->force_on_grain();
      const double fn = normal_force(f), ft = tangential_force(f, travel_direction);
      force_csv->row(t, r.x, r.y, r.z, f.x, f.y, f.z, fn, ft);
      history.add({t, horizontal_speed * t, fn, ft});
    }
  };
  auto progress_state = [&] {
    ProgressState s{solver.steps(), solver.time(), solver.dt(), particles.size(), {}, {}};
    if (grain) {
      s.grain = grain->position(solver.time());
      s.fn = normal_force(grain->force_on_grain());
    }
    return s;
  };
  auto flush_tables = [&] {
    energy.flush();
    if (probe_csv) probe_csv->flush();
    if (force_csv) force_csv->flush();
  };
  // The tables' rows reach the disk first, then the checkpoint that counts them: a crash in between
  // leaves rows the restart cuts off, never a checkpoint that counts rows that are not there.
  auto write_checkpoint = [&] {
    energy.sync();
    if (probe_csv) probe_csv->sync();
    if (force_csv) force_csv->sync();
    book.frames_written = frames.count();
    book.last_frame_time = frames.last_time();
    book.next_frame_time = next_frame;
    book.next_sample_time = next_sample;
    book.energy_rows = energy.rows();
    book.probe_rows = probe_csv ? probe_csv->rows() : 0;
    book.force_rows = force_csv ? force_csv->rows() : 0;
    book.next_checkpoint_time = next_checkpoint;
    book.wall_seconds = wall_before + wall();
    io::write_checkpoint(checkpoint_file, resolved_case, particles, solver.checkpoint(),
                         grain ? &grain->contact_state() : nullptr, book);
    checkpoint_time = solver.time();
    last_checkpoint_wall = wall();
  };
  auto checkpoint_note = [&] {
    return checkpoint_time
               ? fmt::format("the last checkpoint, {} (t = {:.6g} s), is intact: continue with 'scribesph run "
                             "--restart {}'",
                             checkpoint_file.string(), *checkpoint_time, dir.string())
               : std::string("no checkpoint was written yet");
  };

  std::optional<std::string> blow_up;
  try {
    while (true) {
      if (solver.time() >= next_sample) {
        sample();
        while (next_sample <= solver.time()) next_sample += sample_interval;
      }
      if (solver.time() >= next_frame) {
        frames.write(particles, solver.time());
        while (next_frame <= solver.time()) next_frame += c.output.frame_interval;
      }
      if (solver.time() >= end_time) break;
      // Checkpoints between steps, where the loop would start again on a restart.
      const bool stop = stop_requested() || (options.stop_after_steps && solver.steps() >= *options.stop_after_steps);
      const bool due_by_time = solver.time() >= next_checkpoint;
      if (due_by_time) {
        while (next_checkpoint <= solver.time()) next_checkpoint += *checkpoint_interval;
      }
      const bool due_by_wall =
          options.checkpoint_wall_seconds > 0.0 && wall() - last_checkpoint_wall >= options.checkpoint_wall_seconds;
      if (stop || due_by_time || due_by_wall) write_checkpoint();
      if (stop) {
        progress.update(progress_state(), wall(), true);
        const int signal = stop_signal();
        throw RunInterrupted(fmt::format(
            "{} at step {}, t = {:.6g} s; checkpoint written to {}; continue with: scribesph run --restart {}",
            signal == SIGINT ? "interrupted (SIGINT)" : signal == SIGTERM ? "terminated (SIGTERM)" : "stopped",
            solver.steps(), solver.time(), checkpoint_file.string(), dir.string()));
      }
      solver.step();
      if (const std::optional<sph::BlowUp> bad = solver.check_health()) {
        flush_tables();
        const std::size_t i = bad->particle;
        const Vec3 x = particles.position[i];
        blow_up = fmt::format(
            "{} at step {}, t = {:.6g} s: particle {} (material '{}') at ({:.4g}, {:.4g}, {:.4g}) um; "
            "the last good frame is {}; {}",
            bad->quantity, solver.steps(), solver.time(), particles.id[i], material_names[particles.material[i]],
            x.x * 1e6, x.y * 1e6, x.z * 1e6, frames.last().string(), checkpoint_note());
        break;
      }
      progress.update(progress_state(), wall());
    }
    if (!blow_up) {
      // The final state is always in a frame.
      if (frames.count() == 0 || frames.last_time() < solver.time()) {
        frames.write(particles, solver.time());
      }
      progress.update(progress_state(), wall(), true);
      energy.close();
      if (probe_csv) probe_csv->close();
      if (force_csv) force_csv->close();
    }
  } catch (const RunError& e) {
    // An output that cannot be written (a full disk, a removed folder): say what survives.
    throw RunError(fmt::format("{}; {}", e.what(), checkpoint_note()));
  }
  if (blow_up) throw RunError(*blow_up);

  RunSummary summary;
  summary.particles = particles.size();
  summary.steps = solver.steps();
  summary.simulated_time = solver.time();
  summary.wall_seconds = wall_before + wall();
  summary.particle_steps_per_second =
      summary.wall_seconds > 0 ? static_cast<double>(summary.particles) * summary.steps / summary.wall_seconds : 0.0;
  summary.output_directory = dir;
  ForceFigures figures;
  if (grain) {
    figures = history.figures(horizontal_speed * solver.time());
    summary.peak_fn = figures.peak_fn;
    summary.mean_fn = figures.mean_fn;
    summary.peak_ft = figures.peak_ft;
    summary.mean_ft = figures.mean_ft;
  }

  nlohmann::json j;
  j["peak_fn_N"] = optional_number(summary.peak_fn);
  j["mean_fn_N"] = optional_number(summary.mean_fn);
  j["peak_ft_N"] = optional_number(summary.peak_ft);
  j["mean_ft_N"] = optional_number(summary.mean_ft);
  if (grain) {
    j["mean_window_travel_m"] = {figures.mean_from, figures.mean_to};
    j["travel_m"] = horizontal_speed * solver.time();
    j["contact_work_J"] = grain->contact_work();
  }
  j["particles"] = summary.particles;
  j["particles_per_material"] = nlohmann::json::object();
  for (std::size_t m = 0; m < material_names.size(); ++m)
    j["particles_per_material"][material_names[m]] = workpiece.particles_per_material[m];
  if (workpiece.fiber_ratio) j["fiber_ratio"] = *workpiece.fiber_ratio;
  j["steps"] = summary.steps;
  j["neighbour_builds"] = solver.neighbours().builds();  // restored on a restart: the run's total
  j["simulated_time_s"] = summary.simulated_time;
  j["wall_s"] = summary.wall_seconds;
  j["particle_steps_per_s"] = summary.particle_steps_per_second;
  j["threads"] = omp_get_max_threads();
  j["simd"] = sph::simd_isa_name(solver.simd_isa());  // the pair loops' instruction set (same bits on all)
  j["frames"] = frames.count();
  j["memory_bytes_per_particle"] =
      summary.particles ? static_cast<double>(solver.memory_bytes()) / summary.particles : 0.0;
  j["version"] = build::version;
  j["build_type"] = build::build_type;
  j["compiler"] = build::compiler;
  {
    // The hash identifies what was computed, not where: the case file's name and the output folder
    // are left out, so the same case run anywhere (or restarted) has the same hash.
    setup::Case identity = c;
    identity.source = "";
    identity.output.directory = "";
    j["case_hash"] = io::case_hash(io::write_resolved_case(identity));
  }
  j["restarted"] = restart != nullptr;
  io::write_json(dir / "summary.json", j);

  if (grain && options.plot) {
    summary.plot_message = plot_forces(dir / "forces.csv", dir / "forces.png", c.source);
  }
  return summary;
}

}  // namespace scribesph::driver
