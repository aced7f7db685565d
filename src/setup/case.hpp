#pragma once
// A case as plain data, in SI: what the case reader (io/case_reader) produces from a TOML file and
// the model set-up (setup/build) turns into particles, materials and a grain. No TOML here.
// The meaning of every field is the case-file contract in docs/case-file.md.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/vec3.hpp"
#include "geometry/settings.hpp"
#include "sph/settings.hpp"

namespace scribesph::setup {

struct RunSettings {
  std::optional<double> end_time;  // s
  std::optional<double> travel;    // m of grain travel; ends the run when reached

  friend bool operator==(const RunSettings&, const RunSettings&) = default;
};

// The [solver] section and the fibre, pore and grain-shape settings are the solver's and the
// geometry's own types (sph/settings.hpp, geometry/settings.hpp): named here as well, so that a Case
// reads as one set of setup:: types.
using sph::FailureMode;
using sph::KernelKind;
using sph::SolverSettings;

struct VelocityRegion {
  Vec3 min, max;  // m
  Vec3 velocity;  // m/s

  friend bool operator==(const VelocityRegion&, const VelocityRegion&) = default;
};

using geometry::FiberOrientation;
using geometry::FiberPacking;
using geometry::FiberSettings;
using geometry::PoreLocation;
using geometry::GradingSettings;
using geometry::JitterSettings;
using geometry::PorositySettings;

struct WorkpieceSettings {
  Vec3 size{119e-6, 120e-6, 68e-6};  // along x, y, z
  double spacing = 1e-6;
  std::string material;
  std::vector<std::string> fixed{"bottom", "back", "left", "right", "front_lower_half"};
  Vec3 initial_velocity{};
  std::vector<VelocityRegion> velocity_regions;
  std::optional<FiberSettings> fibers;
  std::optional<PorositySettings> porosity;
  std::optional<GradingSettings> grading;  // absent: the uniform block (levels = 1)
  std::optional<JitterSettings> jitter;    // absent: particles on the lattice
  int levels() const { return grading ? grading->levels : 1; }

  friend bool operator==(const WorkpieceSettings&, const WorkpieceSettings&) = default;
};

struct MaterialSettings {
  std::string name;    // the key under [materials]
  std::string model;   // "jh2", "elastic", ...
  std::string preset;  // may be empty
  std::vector<std::pair<std::string, std::string>> overrides;  // parameter name, text as written

  friend bool operator==(const MaterialSettings&, const MaterialSettings&) = default;
};

using geometry::GrainShapeParameters;
using geometry::GrainShapeSettings;

// The contact surface: the exact shape (tetra, berkovich, vickers: convex signed distance; sphere,
// cone: analytic) or its
// triangle mesh (every shape; an STL grain has only this).
enum class GrainSurface { analytic, mesh };
// The grain's path: a straight line (a scribe; an indentation when `direction` points into the
// surface, z < 0) or the arc of a point on the wheel. The order is that of io::schema::tool::paths.
enum class GrainPathKind { straight, arc };

// The grain, the [tool] table (geometry::GrainShapeSettings: the shape with its own keys,
// depth_of_cut, start), then its path, motion and contact.
struct GrainSettings : GrainShapeSettings {
  double start_gap = 2e-6;
  double speed = 20.0;
  Vec3 direction{1.0, 0.0, 0.0};
  double friction = 0.35;
  double inclination = 0.0;            // rad; depth of cut grows by tan(inclination) per travel
  double stiffness_scale = 1.0;        // multiplies the default penalty stiffness
  GrainPathKind path = GrainPathKind::straight;
  double hold = 0.0;                   // s at the depth (indentation)
  bool unload = false;                 // withdraw after the hold until contact is lost (indentation)
  std::optional<double> wheel_radius;  // m, the radius of the grain's circle (arc)
  double feed = 0.0;                   // m/s, the table's (workpiece's) speed along x (arc)
  GrainSurface surface = GrainSurface::analytic;  // stl: always mesh

  friend bool operator==(const GrainSettings&, const GrainSettings&) = default;
};

// An indentation: a straight path whose direction points into the surface (z < 0). The grain then
// goes down to depth_of_cut, holds there for `hold` and withdraws if `unload` (docs/case-file.md).
inline bool is_indentation(const GrainSettings& t) { return t.path == GrainPathKind::straight && t.direction.z < 0.0; }

struct OutputSettings {
  std::string directory = "results/case";
  double force_sample_rate = 100e6;  // Hz
  double frame_interval = 0.5e-6;    // s
  std::vector<Vec3> probes;
  std::optional<double> checkpoint_interval;  // s of simulated time
  bool final_state = false;                   // final_state.bin at the end (docs/grinding.md)

  friend bool operator==(const OutputSettings&, const OutputSettings&) = default;
};

// [continue]: how a pass continued on another run's end state (`run --continue-from`,
// docs/grinding.md) starts. Only such a pass may set these; the defaults change nothing.
struct ContinueSettings {
  // The new pass's grains moved along +y by groove_offset x groove_width: the offset of the second
  // groove from the first in widths of the first (0: along the same line).
  double groove_offset = 0.0;
  // m; absent: measured, the continued run's summary.json groove.width_m (set by the driver, and
  // then written in the resolved case so that a restart places the grain alike).
  std::optional<double> groove_width;
  // The eroded particles the first pass left are stopped where they are (their kinetic energy taken
  // out, counted in summary.json's continuation.debris).
  bool drop_debris = false;
  // s; 0: none. The inherited block stepped with no grain for this long before the pass's clock
  // starts, its velocities damped with the time constant relax_time / relax_damping_divisor.
  double relax_time = 0.0;
  static constexpr double relax_damping_divisor = 5.0;

  // The shift along y of every grain of the pass (m).
  double lateral_shift() const { return groove_offset == 0.0 ? 0.0 : groove_offset * groove_width.value_or(0.0); }
  bool is_default() const { return *this == ContinueSettings{}; }

  friend bool operator==(const ContinueSettings&, const ContinueSettings&) = default;
};

// Where a grain's settings came from, for messages: the case file and the grain's table ("tool",
// "tools[1]"): "<file>: <table>.<key>: <reason>".
struct GrainKeys {
  std::string file;
  std::string table = "tool";
};

struct Case {
  std::string source;  // the file it came from ("<built-in demo>" for the demo), for messages
  RunSettings run;
  SolverSettings solver;
  WorkpieceSettings workpiece;
  std::vector<MaterialSettings> materials;
  // The grains: none, the one of [tool], or those of [[tools]] in the file's order
  // (docs/grinding.md, "Several grains"). `grain_list`: written as [[tools]], whose keys are
  // tools[k].KEY (k from 0, as --set's paths); a [tool] grain's keys are tool.KEY.
  std::vector<GrainSettings> grains;
  bool grain_list = false;
  OutputSettings output;
  ContinueSettings continuation;

  // The first grain (the only one of a [tool] case), or nullptr.
  const GrainSettings* first_grain() const { return grains.empty() ? nullptr : &grains.front(); }
  // "tool" or "tools[k]": the table of grain k, to name its keys in messages.
  std::string grain_table(std::size_t k) const {
    return grain_list ? "tools[" + std::to_string(k) + "]" : std::string("tool");
  }
  GrainKeys grain_keys(std::size_t k) const { return {source, grain_table(k)}; }

  friend bool operator==(const Case&, const Case&) = default;
};

}  // namespace scribesph::setup
