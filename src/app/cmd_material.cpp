// `scribesph material`: drives one material point of any registered model along a strain path and
// writes its response as CSV — the single-element test of explicit codes.
//
// Kinematics (SPEC.md, material-point driver): a constant rate of deformation d with zero spin,
// applied in `--steps` equal steps of dt = t_end / steps; the density follows the exact
// rho(t) = rho0 exp(-tr(d) t). Paths, with the `strain` column they report (logarithmic,
// negative in compression) and the meaning of `--rate`:
//   uniaxial_strain  d = diag(d_xx, 0, 0)            strain = d_xx t        rate = |d_xx|
//   hydrostatic      d = (tr d / 3) I                strain = tr(d) t       rate = |tr d|
//   pure_shear       d_xy = d_yx, all else 0          strain = 2 d_xy t      rate = 2 |d_xy|
//   --tensor d --time T (any constant d)             strain = sqrt(2/3 d:d) t (equivalent strain)
// Row 0 is the initial state; `strength_Pa` is sigma_y of the update that produced the row (row 0:
// the strength at the initial state under d).
#include <fmt/format.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/command.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "driver/plot.hpp"
#include "material/registry.hpp"

namespace scribesph::app {
namespace {

using material::PointState;
using units::Dimension;

struct MaterialOptions {
  std::string model;
  std::string preset;
  std::vector<std::string> sets;
  std::string path;
  std::string strain;
  std::string rate;
  std::string tensor;
  std::string time;
  int steps = 100;
  std::string out;
  std::string plot;
};

enum class PathKind { uniaxial_strain, hydrostatic, pure_shear, tensor };

// The resolved loading: the constant d, the end time, and how the `strain` column is measured.
struct Loading {
  PathKind kind = PathKind::tensor;
  SymTensor3 d;
  double end_time = 0.0;

  double strain_at(double t) const {
    switch (kind) {
      case PathKind::uniaxial_strain:
        return d.xx * t;
      case PathKind::hydrostatic:
        return trace(d) * t;
      case PathKind::pure_shear:
        return 2.0 * d.xy * t;
      case PathKind::tensor:
        return std::sqrt(2.0 / 3.0 * ddot(d, d)) * t;
    }
    return 0.0;
  }
};

std::vector<material::Override> parse_sets(const std::vector<std::string>& sets) {
  std::vector<material::Override> overrides;
  for (const std::string& s : sets) {
    const std::size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == s.size()) {
      throw InputError(fmt::format("--set: '{}': expected NAME=VALUE, e.g. FS=0.3 or \"G=170 GPa\"", s));
    }
    overrides.emplace_back(s.substr(0, eq), s.substr(eq + 1));
  }
  return overrides;
}

Loading resolve_loading(const MaterialOptions& o) {
  const bool by_path = !o.path.empty();
  const bool by_tensor = !o.tensor.empty();
  if (by_path == by_tensor) {
    throw InputError("--path: give either --path with --strain and --rate, or --tensor with --time");
  }
  Loading l;
  if (by_tensor) {
    if (!o.strain.empty() || !o.rate.empty()) {
      throw InputError("--tensor: --strain and --rate belong to --path; with --tensor give --time");
    }
    if (o.time.empty()) throw InputError("--time: required with --tensor (the duration of the path)");
    std::vector<double> c;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = o.tensor.find(',', start);
      const std::string part =
          o.tensor.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      c.push_back(units::parse(part, Dimension::rate, "--tensor"));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (c.size() != 6) {
      throw InputError(fmt::format("--tensor: '{}': expected 6 components dxx,dyy,dzz,dxy,dyz,dxz, got {}",
                                   o.tensor, c.size()));
    }
    l.kind = PathKind::tensor;
    l.d = SymTensor3{c[0], c[1], c[2], c[3], c[4], c[5]};
    l.end_time = units::parse(o.time, Dimension::time, "--time");
    if (!(l.end_time > 0.0)) throw InputError(fmt::format("--time: must be > 0, got '{}'", o.time));
    return l;
  }

  if (!o.time.empty()) throw InputError("--time: belongs to --tensor; with --path give --strain and --rate");
  if (o.strain.empty()) throw InputError("--strain: required with --path (negative in compression)");
  if (o.rate.empty()) throw InputError("--rate: required with --path (a positive strain rate, 1/s)");
  const double strain = units::parse(o.strain, Dimension::dimensionless, "--strain");
  const double rate = units::parse(o.rate, Dimension::rate, "--rate");
  if (strain == 0.0) throw InputError("--strain: must be non-zero");
  if (!(rate > 0.0)) throw InputError(fmt::format("--rate: must be > 0 (a magnitude), got '{}'", o.rate));
  const double sign = strain < 0.0 ? -1.0 : 1.0;
  l.end_time = std::abs(strain) / rate;
  if (o.path == "uniaxial_strain") {
    l.kind = PathKind::uniaxial_strain;
    l.d.xx = sign * rate;
  } else if (o.path == "hydrostatic") {
    l.kind = PathKind::hydrostatic;
    l.d.xx = l.d.yy = l.d.zz = sign * rate / 3.0;
  } else if (o.path == "pure_shear") {
    l.kind = PathKind::pure_shear;
    l.d.xy = sign * rate / 2.0;
  } else {
    throw InputError(
        fmt::format("--path: '{}': unknown path (valid: uniaxial_strain, hydrostatic, pure_shear)", o.path));
  }
  return l;
}

constexpr const char* csv_header =
    "step,time_s,strain,density_kg_m3,mu,pressure_Pa,mises_Pa,stress_xx_Pa,stress_yy_Pa,stress_zz_Pa,"
    "stress_xy_Pa,stress_yz_Pa,stress_xz_Pa,eff_plastic_strain,damage,bulking_pressure_Pa,strength_Pa,"
    "failed\n";

bool write_row(std::FILE* f, int step, double time, double strain, double density, double mu,
               const PointState& s, double strength) {
  const SymTensor3 sigma = s.stress();
  return std::fprintf(
             f,
             "%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
             "%.17g,%.17g,%d\n",
             step, time, strain, density, mu, s.pressure, von_mises(sigma), sigma.xx, sigma.yy, sigma.zz,
             sigma.xy, sigma.yz, sigma.xz, s.effective_plastic_strain, s.damage, s.bulking_pressure, strength,
             s.failed ? 1 : 0) > 0;
}

void run_material(const MaterialOptions& o) {
  // Everything is checked before anything is written.
  const std::unique_ptr<material::Model> model =
      material::make_model(o.model, o.preset, parse_sets(o.sets), "material");
  const Loading loading = resolve_loading(o);
  if (o.steps < 1) throw InputError(fmt::format("--steps: must be >= 1, got {}", o.steps));
  if (o.out.empty()) throw InputError("--out: an output file is required");

  // Write beside the target and rename at the end, so that no half-written file is ever left.
  const std::string tmp = fmt::format("{}.tmp{}", o.out, static_cast<long>(::getpid()));
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr)
    throw InputError(fmt::format("--out: cannot write '{}': {}", o.out, std::strerror(errno)));
  const auto fail = [&](const std::string& why) {
    std::fclose(f);
    std::remove(tmp.c_str());
    throw RunError(fmt::format("--out: writing '{}' failed: {}", o.out, why));
  };

  const double rho0 = model->reference_density();
  const double dt = loading.end_time / o.steps;
  const double volumetric_rate = trace(loading.d);
  PointState state = model->initial_state();
  if (std::fputs(csv_header, f) < 0 ||
      !write_row(f, 0, 0.0, 0.0, rho0, 0.0, state, model->strength(state, loading.d))) {
    fail(std::strerror(errno));
  }
  material::PointIncrement inc;
  inc.rate_of_deformation = loading.d;
  inc.dt = dt;
  for (int n = 1; n <= o.steps; ++n) {
    const double t = n * dt;  // not accumulated: no drift over many steps
    inc.density = rho0 * std::exp(-volumetric_rate * t);
    const material::PointUpdate u = model->update(state, inc);
    if (!write_row(f, n, t, loading.strain_at(t), inc.density, inc.density / rho0 - 1.0, state, u.strength)) {
      fail(std::strerror(errno));
    }
  }
  if (std::fclose(f) != 0) {
    std::remove(tmp.c_str());
    throw RunError(fmt::format("--out: writing '{}' failed: {}", o.out, std::strerror(errno)));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, o.out, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw RunError(fmt::format("--out: cannot move the result to '{}': {}", o.out, ec.message()));
  }
  std::printf("scribesph material: %s%s%s, %d steps -> %s\n", o.model.c_str(), o.preset.empty() ? "" : "/",
              o.preset.c_str(), o.steps, o.out.c_str());

  if (!o.plot.empty()) {
    std::vector<std::string> args{o.out, o.plot};
    // The script knows the Table 1 presets; with overrides the surfaces would no longer be the preset's.
    if (o.model == "jh2" && (o.preset == "sic_matrix" || o.preset == "sic_fiber") && o.sets.empty()) {
      args.insert(args.end(), {"--preset", o.preset});
    }
    std::fflush(stdout);
    const std::string failure = driver::run_python_script("plot_material.py", args, {});
    if (!failure.empty()) {
      throw RunError(fmt::format("--plot: {}; the CSV '{}' was written", failure, o.out));
    }
    std::printf("scribesph material: plot -> %s\n", o.plot.c_str());
  }
}

void add_material(CLI::App& parent) {
  auto options = std::make_shared<MaterialOptions>();
  CLI::App* sub = parent.add_subcommand(
      "material", "Drive one material point along a strain path and write its response as CSV");
  std::string models;
  for (const std::string& m : material::model_names()) models += (models.empty() ? "" : ", ") + m;
  sub->add_option("--model", options->model, "Material model (" + models + ")")->required();
  sub->add_option("--preset", options->preset, "Parameter preset of the model (e.g. sic_matrix, sic_fiber)");
  sub->add_option("--set", options->sets, "Override a parameter: NAME=VALUE, e.g. FS=0.3 or \"G=170 GPa\"")
      ->expected(1)
      ->take_all();
  sub->add_option("--path", options->path, "Strain path: uniaxial_strain, hydrostatic or pure_shear")
      ->check(CLI::IsMember({"uniaxial_strain", "hydrostatic", "pure_shear"}));
  sub->add_option("--strain", options->strain,
                  "Final logarithmic strain of the path, negative in compression (pure_shear: shear gamma)");
  sub->add_option("--rate", options->rate, "Strain rate magnitude, 1/s: |d_xx|, |tr d| or 2|d_xy|");
  sub->add_option("--tensor", options->tensor, "Constant rate of deformation dxx,dyy,dzz,dxy,dyz,dxz in 1/s")
      ->excludes("--path");
  sub->add_option("--time", options->time, "Duration of the --tensor path, e.g. \"1 us\"");
  sub->add_option("--steps", options->steps, "Number of equal steps (default 100)");
  sub->add_option("--out", options->out, "Output CSV file")->required();
  sub->add_option("--plot", options->plot, "Also plot the CSV to this PNG (python3 + matplotlib)");
  sub->callback([options] { run_material(*options); });
}

const bool registered = register_command({"material", 20, &add_material});

}  // namespace
}  // namespace scribesph::app
