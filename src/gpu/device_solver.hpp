#pragma once
// The GPU backend as the driver sees it: a solver whose state lives on a device (a CUDA GPU, or
// the host executor that runs the same code on the CPU for the tests), set up from the CPU solver
// after its initialise() or restore(), stepped there, and copied back only when an output needs
// the particles (docs/gpu.md). The algorithms are gpu/backend.hpp's; what the device cannot do is
// refused before anything is written (gpu/device_setup.hpp).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "contact/penalty.hpp"
#include "contact/surface_functions.hpp"
#include "core/vec3.hpp"
#include "material/model.hpp"
#include "material/model_list.hpp"
#include "material/point_dispatch.hpp"
#include "material/point_state.hpp"
#include "sph/kernel_functions.hpp"
#include "sph/settings.hpp"

namespace scribesph::gpu {

// A material for the device: which entry of the list of models (material/model_list.hpp) and its
// point model's constants (material/point_dispatch.hpp), and the blow-up check's speed limit. The
// dispatch is generated from the list; List is material::Models except in tests, which append a
// model of their own.
template <class List>
struct MaterialConstantsOf {
  material::PointConstants<List> point;
  double speed_limit = 0.0;   // m/s, the blow-up check's max_speed_factor times c0
  double stress_limit = 0.0;  // Pa, the material's range (material::Model::stress_limit)
};
using MaterialConstants = MaterialConstantsOf<material::Models>;
static_assert(std::is_trivially_copyable_v<MaterialConstants>, "copied to the device byte for byte");

template <class List>
SCRIBESPH_HD inline material::PointUpdate material_point_update(const MaterialConstantsOf<List>& m,
                                                                material::PointState& s,
                                                                const material::PointIncrement& inc) {
  return material::point_update(m.point, s, inc);
}

// The device's constants of `model`, or none when the GPU backend cannot run it (its
// Model::device_point is none, or List has no entry with that point model).
template <class List>
std::optional<MaterialConstantsOf<List>> material_constants(const material::Model& model, double speed_limit) {
  std::optional<material::PointConstants<List>> point = material::point_constants<List>(model);
  if (!point) return std::nullopt;
  return MaterialConstantsOf<List>{*point, speed_limit, model.stress_limit()};
}

enum class SurfaceKind : int { convex = 0, sphere = 1, cone = 2 };
inline constexpr int max_surface_planes = 16;

// The grain's surface in its own frame, for the inside test of contact/surface_functions.hpp.
struct SurfaceConstants {
  SurfaceKind kind = SurfaceKind::convex;
  contact::SurfacePlane planes[max_surface_planes] = {};
  int plane_count = 0;
  Vec3 centre;
  double radius = 0.0;
  double cone_cos = 0.0, cone_sin = 0.0, cone_height = 0.0;
  Vec3 box_min, box_max;  // RigidSurface::bounds
  double margin = 0.0;    // GrainContact's may_contact margin
};

// What the host knows of the grain and keeps: its path (closed-form functions of time) and the
// bookkeeping of each evaluation (contact/grain_contact.hpp: GrainContact::record_evaluation).
class GrainHooks {
 public:
  virtual ~GrainHooks() = default;
  virtual Vec3 translation(double time) const = 0;
  virtual Vec3 velocity(double time) const = 0;
  // An unloading grain that has lost contact touches nothing (contact::GrainContactState::released).
  virtual bool released() const = 0;
  // The sums of one evaluation, reduced on the device in a fixed order.
  virtual void record(double time, const Vec3& force_on_particles, double spring_energy, std::size_t contacts,
                      double max_penetration) = 0;
  virtual double stable_dt(double min_mass) const = 0;
};

// Everything the device needs, from the CPU solver's state (gpu/device_setup.cpp fills it).
struct BackendInput {
  // Particles (sph/particles.hpp fields).
  std::vector<Vec3> position, velocity, acceleration, dissipative_acceleration, external_acceleration;
  std::vector<double> mass, density, sound_speed, specific_internal_energy, external_work;
  std::vector<std::uint16_t> material;
  std::vector<material::PointState> state;
  std::vector<std::uint8_t> flags;
  std::vector<std::uint32_t> fixed;  // fixed particles, index order
  std::vector<MaterialConstants> materials;
  // The CPU solver's parameters (the one set every stepper reads), what its kernel and lists derive
  // from them, and the clock.
  sph::SolverParameters parameters;
  sph::KernelShape kernel;
  double list_skin = 0.0;
  // A graded block (docs/grading.md): each particle's smoothing length (empty for one h) and the
  // fine h the grain's penalty stiffness is scaled from (GrainContact::graded_h; 0 for none).
  std::vector<double> smoothing_length;
  double graded_contact_h = 0.0;
  double time = 0.0, dt = 0.0, first_dt = 0.0;
  std::uint64_t steps = 0, neighbour_builds = 0;
  Vec3 reaction_impulse;
  std::vector<Vec3> neighbour_build_positions;
  std::vector<std::uint8_t> neighbour_build_active;
  // The grain, if any.
  bool grain = false;
  SurfaceConstants surface;
  contact::PenaltyParameters penalty;
  std::vector<Vec3> tangential_history, particle_force;
};

// What comes back: the same fields, and the clock.
struct BackendOutput {
  std::vector<Vec3> position, velocity, acceleration, dissipative_acceleration, external_acceleration;
  std::vector<double> density, sound_speed, specific_internal_energy, external_work;
  std::vector<material::PointState> state;
  std::vector<std::uint8_t> flags;
  std::vector<Vec3> tangential_history, particle_force;  // with a grain
  std::vector<Vec3> neighbour_build_positions;
  std::vector<std::uint8_t> neighbour_build_active;
};

// The device memory of the backend's buffers (gpu/backend.hpp) for `particles` particles, `pairs`
// list entries and `cells` cells of the cell grid: what `info --device gpu` estimates and what a
// running backend reports.
inline std::size_t planned_device_bytes(std::size_t particles, std::size_t pairs, std::size_t cells, bool grain,
                                        bool graded = false) {
  const std::size_t per_particle = (graded ? 2 * sizeof(double) + 1 : 0) +  // smoothing lengths, list radii, classes
      
      6 * sizeof(Vec3) + 5 * sizeof(double) + sizeof(std::uint16_t) + sizeof(material::PointState) + 3 +  // fields
      64 + 64 + 32 + 7 * sizeof(double) +                // PairRecord, PairStress, PairScalars, R, σ:d/ρ
      sizeof(std::uint64_t) * 2 + 3 * sizeof(std::uint32_t) +  // offsets, cells, counts, slots, fixed
      (grain ? 3 * sizeof(Vec3) + sizeof(double) + 1 : 0);  // tractions, forces, external, energies, flags
  return particles * per_particle + pairs * (sizeof(std::uint32_t) + sizeof(float)) + 2 * (cells + 1) * sizeof(std::uint32_t);
}

// The rate `info --device gpu` assumes for its run-time estimate: the goal for an H100-class
// GPU (issue 16), not a measurement (docs/gpu.md says what has been measured).
inline constexpr double assumed_gpu_particle_steps_per_second = 2e8;

class DeviceSolver {
 public:
  virtual ~DeviceSolver() = default;
  virtual void step() = 0;
  virtual double time() const = 0;
  virtual double dt() const = 0;
  virtual std::uint64_t steps() const = 0;
  virtual std::uint64_t neighbour_builds() const = 0;
  virtual Vec3 reaction_impulse() const = 0;
  // The lowest index of a particle that is not finite or runs away (sph::Solver::check_health's
  // particle tests), or the particle count when there is none; evaluated on the device.
  virtual std::size_t first_problem() const = 0;
  virtual void download(BackendOutput& out) const = 0;
  virtual std::string device_name() const = 0;
  virtual std::size_t device_bytes() const = 0;
};

// The backend on the host executor (always available: the tests' reference twin).
std::unique_ptr<DeviceSolver> make_host_backend(BackendInput input, GrainHooks* grain);

// The backend on the first CUDA device; throws DeviceUnavailable (with the CUDA error's text) when
// the build has no CUDA backend or no GPU can be used.
std::unique_ptr<DeviceSolver> make_cuda_backend(BackendInput input, GrainHooks* grain);

// Whether this build has the CUDA backend (configured with nvcc).
bool cuda_backend_built();
// Empty when a CUDA device can be used; else why not (one line).
std::string cuda_device_problem();
// The name and memory of the CUDA device (empty name without one).
struct CudaDeviceInfo {
  std::string name;
  std::size_t memory_bytes = 0;
};
CudaDeviceInfo cuda_device_info();

}  // namespace scribesph::gpu
