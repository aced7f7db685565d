#include "driver/model_memory.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "core/vec3.hpp"
#include "setup/grading.hpp"
#include "sph/kernel.hpp"
#include "sph/solver.hpp"

namespace scribesph::driver {
namespace {

// Lattice offsets (a, b, c) != 0 with |(a, b, c)| spacing < radius: an interior particle's list.
std::size_t interior_neighbours(double radius_in_spacings) {
  const auto reach = static_cast<std::int64_t>(std::ceil(radius_in_spacings));
  const double r2 = radius_in_spacings * radius_in_spacings;
  std::size_t count = 0;
  for (std::int64_t a = -reach; a <= reach; ++a)
    for (std::int64_t b = -reach; b <= reach; ++b)
      for (std::int64_t c = -reach; c <= reach; ++c)
        if ((a || b || c) && static_cast<double>(a * a + b * b + c * c) < r2) ++count;
  return count;
}

std::string read_text(const char* path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::optional<double> number_in(const std::string& text) {
  std::istringstream in(text);
  double value = 0.0;
  if (in >> value) return value;
  return std::nullopt;  // empty, or "max"
}

// Per particle: the frame writer's arrays: mises, pressure, plastic strain, damage (double),
// material (int32), failed, fixed (uint8); the checkpoint's neighbour build positions and mask.
constexpr double frame_bytes_per_particle = 4 * sizeof(double) + sizeof(std::int32_t) + 2;
constexpr double checkpoint_bytes_per_particle = sizeof(Vec3) + 1;
constexpr double contact_bytes_per_particle = 2 * sizeof(Vec3) + sizeof(double);
constexpr double process_bytes = 16e6;

}  // namespace

MemoryEstimate estimate_memory(const setup::Case& c, const setup::WorkpieceCensus& census) {
  MemoryEstimate e;
  // A graded block (docs/grading.md): its cubes, each taken with the fine particle's neighbours.
  e.particles = c.workpiece.levels() > 1 ? setup::graded_layout(c).lattice.size() : census.particles;
  const sph::SolverParameters p = sph::solver_parameters(c.solver, c.workpiece.spacing);
  const double support = sph::Kernel(p.kernel, p.smoothing_factor * p.spacing).support_radius();
  const double list_radius = support * (1.0 + p.neighbour_skin);
  e.neighbours_per_particle = interior_neighbours(list_radius / p.spacing);
  const bool grain = !c.grains.empty();
  const std::size_t pairs = e.particles * e.neighbours_per_particle;
  e.solver_bytes = static_cast<double>(sph::Solver::planned_memory_bytes(e.particles, pairs, grain));
  // Each grain keeps its own per-particle contact state.
  e.contact_bytes = contact_bytes_per_particle * static_cast<double>(e.particles * c.grains.size());
  e.output_bytes = (frame_bytes_per_particle + checkpoint_bytes_per_particle) * static_cast<double>(e.particles);
  e.process_bytes = process_bytes;
  return e;
}

AvailableMemory available_memory_from(const std::string& meminfo, const std::string& cgroup_limit,
                                      const std::string& cgroup_usage) {
  AvailableMemory a;
  const std::size_t at = meminfo.find("MemAvailable:");
  if (at != std::string::npos) {
    if (const std::optional<double> kb = number_in(meminfo.substr(at + 13))) {
      a.bytes = *kb * 1024.0;
      a.source = "MemAvailable";
    }
  }
  if (const std::optional<double> limit = number_in(cgroup_limit); limit && *limit < 1e18) {
    const double left = std::max(0.0, *limit - number_in(cgroup_usage).value_or(0.0));
    if (!a.bytes || left < *a.bytes) {
      a.bytes = left;
      a.source = fmt::format("the control group's limit {} less its use", bytes_text(*limit));
    }
  }
  return a;
}

AvailableMemory available_memory() {
  std::string limit = read_text("/sys/fs/cgroup/memory.max"), usage = read_text("/sys/fs/cgroup/memory.current");
  if (limit.empty()) {  // cgroup v1
    limit = read_text("/sys/fs/cgroup/memory/memory.limit_in_bytes");
    usage = read_text("/sys/fs/cgroup/memory/memory.usage_in_bytes");
  }
  return available_memory_from(read_text("/proc/meminfo"), limit, usage);
}

void check_memory(const setup::Case& c, const MemoryEstimate& e, const AvailableMemory& available, bool force) {
  constexpr auto index_limit = static_cast<double>(std::numeric_limits<std::uint32_t>::max());
  if (static_cast<double>(e.particles) > index_limit) {
    throw InputError(fmt::format(
        "{}: workpiece.spacing: the model has {:.3g} particles, more than the {:.4g} a run can number (32-bit "
        "particle indices); use a coarser spacing or a smaller block",
        c.source, static_cast<double>(e.particles), index_limit));
  }
  if (force || !available.bytes || e.total_bytes() <= *available.bytes) return;
  throw InputError(fmt::format(
      "{}: workpiece.spacing: the model needs about {} ({:.3g} particles at {:.0f} bytes each) but {} is available "
      "({}); use a coarser workpiece.spacing or a smaller workpiece.size (scribesph info estimates both), or run "
      "with --force to try anyway",
      c.source, bytes_text(e.total_bytes()), static_cast<double>(e.particles), e.bytes_per_particle(),
      bytes_text(*available.bytes), available.source));
}

std::string bytes_text(double bytes) {
  if (bytes >= 1e12) return fmt::format("{:.3g} TB", bytes / 1e12);
  if (bytes >= 1e9) return fmt::format("{:.3g} GB", bytes / 1e9);
  return fmt::format("{:.3g} MB", bytes / 1e6);
}

}  // namespace scribesph::driver
