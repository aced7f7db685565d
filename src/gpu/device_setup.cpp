#include "gpu/device_setup.hpp"

#include <fmt/format.h>

#include <optional>

#include "core/error.hpp"
#include "material/model_list.hpp"
#include "material/point_dispatch.hpp"

namespace scribesph::gpu {
namespace {

// "elastic and jh2": the list's models that the device runs.
std::string device_models() {
  const std::vector<std::string> names = material::device_model_names<material::Models>();
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k > 0) out += k + 1 == names.size() ? " and " : ", ";
    out += names[k];
  }
  return out;
}

}  // namespace

std::string unsupported_on_device(const std::vector<std::unique_ptr<material::Model>>& materials,
                                  const std::vector<std::string>& material_names, const contact::GrainContact* grain) {
  for (std::size_t k = 0; k < materials.size(); ++k) {
    const material::Model& m = *materials[k];
    if (!material::point_constants<material::Models>(m)) {
      const std::string name = k < material_names.size() ? material_names[k] : std::to_string(k);
      return fmt::format("materials.{}.model = \"{}\": the GPU backend has the {} models only", name, m.name(),
                         device_models());
    }
  }
  if (grain) {
    const contact::RigidSurface& s = grain->surface();
    if (s.kind() == contact::RigidSurface::Kind::mesh) {
      return "tool.shape: the GPU backend has no triangle-mesh contact (an STL grain); tetra, berkovich, vickers, "
             "cone and sphere grains run on it";
    }
    if (s.kind() == contact::RigidSurface::Kind::convex && s.planes().size() > max_surface_planes) {
      return fmt::format("tool.shape: the grain has {} faces, the GPU backend at most {}", s.planes().size(),
                         max_surface_planes);
    }
  }
  return {};
}

namespace {

MaterialConstants constants_of(const material::Model& m, double speed_limit) {
  const std::optional<MaterialConstants> c = material_constants<material::Models>(m, speed_limit);
  if (!c) throw InputError(fmt::format("material model '{}': not on the GPU backend", m.name()));
  return *c;
}

SurfaceConstants surface_of(const contact::RigidSurface& s) {
  SurfaceConstants c;
  switch (s.kind()) {
    case contact::RigidSurface::Kind::convex:
      c.kind = SurfaceKind::convex;
      c.plane_count = static_cast<int>(s.planes().size());
      for (int k = 0; k < c.plane_count; ++k) c.planes[k] = s.planes()[k];
      break;
    case contact::RigidSurface::Kind::sphere:
      c.kind = SurfaceKind::sphere;
      c.centre = s.centre();
      c.radius = s.radius();
      break;
    case contact::RigidSurface::Kind::cone:
      c.kind = SurfaceKind::cone;
      c.cone_cos = s.cone_cos();
      c.cone_sin = s.cone_sin();
      c.cone_height = s.cone_height();
      break;
    case contact::RigidSurface::Kind::mesh:
      throw InputError("tool.shape: the GPU backend has no triangle-mesh contact");
  }
  const geometry::Box& box = s.bounds();
  c.box_min = box.min;
  c.box_max = box.max;
  c.margin = 1e-9 * norm(box.max - box.min);  // as GrainContact's
  return c;
}

}  // namespace

BackendInput backend_input(const sph::Solver& solver, const sph::Particles& p, const contact::GrainContact* grain) {
  BackendInput in;
  in.position = p.position;
  in.velocity = p.velocity;
  in.acceleration = p.acceleration;
  in.dissipative_acceleration = p.dissipative_acceleration;
  in.external_acceleration = p.external_acceleration;
  in.external_work = p.external_work;
  in.mass = p.mass;
  in.density = p.density;
  in.sound_speed = p.sound_speed;
  in.specific_internal_energy = p.specific_internal_energy;
  in.material = p.material;
  in.state = p.state;
  in.flags = p.flags;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fixed(i)) in.fixed.push_back(static_cast<std::uint32_t>(i));
  const sph::SolverParameters& sp = solver.parameters();
  for (std::size_t k = 0; k < solver.material_count(); ++k) {
    in.materials.push_back(constants_of(solver.material(k), solver.speed_limit(k)));
  }
  in.parameters = sp;
  in.kernel = solver.kernel().shape();
  in.list_skin = sp.neighbour_skin * solver.kernel().support_radius();
  if (solver.graded()) in.smoothing_length = p.smoothing_length;
  const sph::SolverCheckpoint c = solver.checkpoint();
  in.time = c.time;
  in.dt = c.dt;
  in.first_dt = c.first_dt;
  in.steps = c.steps;
  in.reaction_impulse = c.reaction_impulse;
  in.neighbour_build_positions = c.neighbour_build_positions;
  in.neighbour_build_active = c.neighbour_build_active;
  in.neighbour_builds = c.neighbour_builds;
  if (grain) {
    in.grain = true;
    in.surface = surface_of(grain->surface());
    in.penalty = grain->penalty();
    in.graded_contact_h = grain->graded_h();
    in.tangential_history = grain->contact_state().tangential_history;
    in.particle_force = grain->contact_state().particle_force;
  }
  return in;
}

void copy_back(const DeviceSolver& device, sph::Particles& p, sph::Solver& solver, contact::GrainContact* grain,
               bool full) {
  BackendOutput out;
  device.download(out);
  p.position = std::move(out.position);
  p.velocity = std::move(out.velocity);
  p.acceleration = std::move(out.acceleration);
  p.dissipative_acceleration = std::move(out.dissipative_acceleration);
  p.external_acceleration = std::move(out.external_acceleration);
  p.external_work = std::move(out.external_work);
  p.density = std::move(out.density);
  p.sound_speed = std::move(out.sound_speed);
  p.specific_internal_energy = std::move(out.specific_internal_energy);
  p.state = std::move(out.state);
  p.flags = std::move(out.flags);
  if (full) {
    sph::SolverCheckpoint c;
    c.time = device.time();
    c.steps = device.steps();
    c.dt = device.dt();
    c.first_dt = solver.first_dt();
    c.reaction_impulse = device.reaction_impulse();
    c.neighbour_build_positions = std::move(out.neighbour_build_positions);
    c.neighbour_build_active = std::move(out.neighbour_build_active);
    c.neighbour_builds = device.neighbour_builds();
    solver.restore(c);
    if (grain) grain->load_particle_state(out.tangential_history, out.particle_force);
  } else {
    solver.set_clock(device.time(), device.steps(), device.dt(), solver.first_dt());
  }
}

}  // namespace scribesph::gpu
