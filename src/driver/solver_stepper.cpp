#include "driver/solver_stepper.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <span>
#include <vector>

#include "core/error.hpp"

namespace scribesph::driver {
namespace {

constexpr std::uint64_t no_particle = std::numeric_limits<std::uint64_t>::max();

// The local index of the owned particle with this id, if this process owns it (owned particles are
// sorted by id).
std::optional<std::size_t> owned_index(const sph::Particles& p, std::size_t owned, std::uint64_t id) {
  const auto first = p.id.begin(), last = p.id.begin() + static_cast<std::ptrdiff_t>(owned);
  const auto at = std::lower_bound(first, last, id, [](std::uint32_t a, std::uint64_t b) { return a < b; });
  if (at == last || *at != id) return std::nullopt;
  return static_cast<std::size_t>(at - first);
}

}  // namespace

std::string describe_blow_up(const RunModel& model, const std::string& quantity, std::uint64_t steps, double time,
                             std::size_t i, std::uint64_t id, const char* where) {
  const sph::Particles& p = model.particles();
  const Vec3 x = p.position[i];
  return fmt::format("{} at step {}, t = {:.6g} s{}: particle {} (material '{}') at ({:.4g}, {:.4g}, {:.4g}) um",
                     quantity, steps, time, where, id, model.workpiece().material_names[p.material[i]], x.x * 1e6,
                     x.y * 1e6, x.z * 1e6);
}

SolverStepper::SolverStepper(RunModel& model, const parallel::Comm& comm, const parallel::Decomposition* domain)
    : model_(model), comm_(comm), domain_(domain) {
  if (const char* v = std::getenv("SCRIBESPH_FAULT_INJECTION")) {
    unsigned long long step = 0;
    if (std::sscanf(v, "%d:%llu", &fault_rank_, &step) == 2) fault_step_ = step;
    else fault_rank_ = -1;
  }
}

std::size_t SolverStepper::owned() const { return domain_ ? domain_->owned() : model_.particles().size(); }

void SolverStepper::advance() {
  sph::Solver& solver = model_.solver();
  solver.step();
  if (fault_rank_ == comm_.rank() && solver.steps() == fault_step_) {
    throw RunError(fmt::format("injected fault at step {} (SCRIBESPH_FAULT_INJECTION)", fault_step_));
  }
}

std::optional<std::string> SolverStepper::blow_up() {
  if (domain_) return distributed_blow_up();
  const sph::Solver& solver = model_.solver();
  const std::optional<sph::BlowUp> bad = solver.check_health();
  if (!bad) return std::nullopt;
  return describe_blow_up(model_, bad->quantity, solver.steps(), solver.time(), bad->particle,
                          model_.particles().id[bad->particle]);
}

// The blow-up a serial run reports (the first bad particle by id, else a collapsed time step, told
// with particle 0 as the serial run tells it), described by the particle's owner; the same message
// on every process.
std::optional<std::string> SolverStepper::distributed_blow_up() const {
  const sph::Solver& solver = model_.solver();
  const sph::Particles& p = model_.particles();
  std::optional<sph::BlowUp> bad = solver.first_particle_problem();
  const std::uint64_t first = comm_.min(bad ? std::uint64_t{p.id[bad->particle]} : no_particle);
  if (first == no_particle) {
    bad = solver.time_step_problem();  // the same on every process
    if (!bad) return std::nullopt;
  }
  const std::uint64_t id = first == no_particle ? 0 : first;
  const std::optional<std::size_t> here = owned_index(p, owned(), id);
  const int owner = static_cast<int>(comm_.min(here ? static_cast<std::uint64_t>(comm_.rank()) : no_particle));
  std::string message;
  if (comm_.rank() == owner) message = describe_blow_up(model_, bad->quantity, solver.steps(), solver.time(), *here, id);
  comm_.broadcast(message, owner);
  return message;
}

// Left when it has for every process's owned particles (the grain's state, and so whether an
// unloading has lost contact, is the same on every process): a serial run's answer.
bool SolverStepper::grain_has_left() { return !comm_.any(!model_.grain_has_left(owned())); }

// Every process's share and what its exchanges cost, on rank 0 (null elsewhere).
nlohmann::json SolverStepper::communication_figures(double loop_seconds) const {
  if (!domain_) return nullptr;
  struct Figures {
    std::uint64_t owned, halo;
    parallel::CommStats stats;
    double loop_seconds;
  };
  const Figures mine{domain_->owned(), domain_->halo_size(), domain_->stats(), loop_seconds};
  std::vector<parallel::Bytes> all;
  comm_.gather_to_root(std::as_bytes(std::span(&mine, 1)), all);
  if (!comm_.root()) return nullptr;
  nlohmann::json j;
  j["ranks"] = comm_.size();
  const char* names[] = {"owned",          "halo",       "loop_s",          "halo_s",       "migration_s",
                         "grain_gather_s", "halo_bytes", "migration_bytes", "halo_updates", "migrations",
                         "rebalances"};
  for (const char* name : names) j[name] = nlohmann::json::array();
  for (const parallel::Bytes& part : all) {
    Figures f;
    std::memcpy(&f, part.data(), sizeof f);
    j["owned"].push_back(f.owned);
    j["halo"].push_back(f.halo);
    j["loop_s"].push_back(f.loop_seconds);
    j["halo_s"].push_back(f.stats.halo_seconds);
    j["migration_s"].push_back(f.stats.migration_seconds);
    j["grain_gather_s"].push_back(f.stats.gather_seconds);
    j["halo_bytes"].push_back(f.stats.halo_bytes);
    j["migration_bytes"].push_back(f.stats.migration_bytes);
    j["halo_updates"].push_back(f.stats.halo_updates);
    j["migrations"].push_back(f.stats.migrations);
    j["rebalances"].push_back(f.stats.rebalances);
  }
  return j;
}

}  // namespace scribesph::driver
