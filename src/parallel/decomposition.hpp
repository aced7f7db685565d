#pragma once
// sph::Domain over parallel::Comm (docs/mpi.md): the cells of a recursive bisection, one per
// process; each process owns the particles in its cell and keeps halo copies of the active
// particles within the list radius of it. Halo updates go point to point between neighbouring
// processes; a migration is one all-to-all of headers and one per field.
//
// Invariants after distribute() and every adopt(): local particles are [owned, ascending id][halo,
// ascending id]; to_[r] lists (ascending) the owned particles process r holds copies of, from_[r]
// (ascending) the halo slots r's copies go to: the same particles in the same order on both sides,
// since both are decided by the same function of the same positions.
#include <chrono>
#include <cstdint>
#include <span>
#include <vector>

#include "parallel/bisection.hpp"
#include "parallel/comm.hpp"
#include "sph/domain.hpp"
#include "sph/external_force.hpp"
#include "sph/particles.hpp"

namespace scribesph::parallel {

// Which of a set of particles one process holds: owned (in its cell) and halo (active, in another
// cell, at a distance below `radius` from this one), each ascending by index. Pure: also the unit
// tests' view of the halo.
struct Arrangement {
  std::vector<std::uint32_t> owned, halo;
};
Arrangement arrange(const Partition& partition, int part, std::span<const Vec3> positions,
                    std::span<const std::uint8_t> active, double radius);

// A graded block's halos (docs/mpi.md, "Halos of the local radius"): the pair (i, k) is in a list
// when |x_i − x_k| < (R_i + R_k)/2 (sph/neighbour_list.hpp), so part r, whose active owned particles
// have list radii up to reach_r, needs the active particle i of another cell when
// distance(cell r, x_i) < (R_i + reach_r)/2: a fine particle next to a fine part goes to a fine
// depth, not to the coarsest level's. part_reach gives reach_r for every part (0 for a part with no
// active particle) from all the particles' positions, activity and list radii.
std::vector<double> part_reach(const Partition& partition, std::span<const Vec3> positions,
                               std::span<const std::uint8_t> active, std::span<const double> radii);
double halo_radius(double own_radius, double reach);
Arrangement arrange(const Partition& partition, int part, std::span<const Vec3> positions,
                    std::span<const std::uint8_t> active, std::span<const double> radii,
                    std::span<const double> reach);

// What the decomposition cost this process (docs/mpi.md, Measured): wall time and bytes sent.
struct CommStats {
  double halo_seconds = 0.0;       // halo updates (packing, messages, unpacking)
  double migration_seconds = 0.0;  // plan() to adopt(): headers, fields, the new halo pattern
  double gather_seconds = 0.0;     // all_gather_ordered (the grain's contributions)
  std::uint64_t halo_updates = 0, migrations = 0;
  std::uint64_t halo_bytes = 0, migration_bytes = 0;  // sent to other processes
  std::uint64_t rebalances = 0;                       // new cuts by measured cost
};

class Decomposition final : public sph::Domain {
 public:
  Decomposition(const Comm& comm, Partition partition, double list_radius);

  // Cuts the set-up's particles (the same on every process) down to this process's share, and the
  // external force's per-particle state with them. No messages: every process has every particle.
  // `radii`: a graded block's list radius per particle (sph::list_radii), empty for one radius.
  // On a restart, `built_positions` and `built_active` are the checkpoint's neighbour-list reference
  // (the positions and activity of the last list build, by id): the share is decided at those, as
  // the run that wrote the checkpoint decided it at that build, and they are cut down alongside.
  void distribute(sph::Particles& particles, sph::ExternalForce* external, std::vector<double> radii,
                  std::vector<Vec3>* built_positions = nullptr, std::vector<std::uint8_t>* built_active = nullptr);

  const Comm& comm() const { return comm_; }
  const Partition& partition() const { return partition_; }

  std::size_t owned() const override { return owned_; }
  bool leads() const override { return comm_.root(); }
  bool any(bool local) const override { return comm_.any(local); }
  double min(double local) const override { return comm_.min(local); }
  double max(double local) const override { return comm_.max(local); }
  std::uint64_t sum(std::uint64_t local) const override { return comm_.sum(local); }
  void update_halo(std::span<const sph::FieldRef> fields) override;
  void plan(std::span<const Vec3> positions, std::span<const std::uint32_t> ids,
            std::span<const std::uint8_t> active, std::span<const std::uint32_t> work,
            std::span<const double> radii) override;

  // Re-balancing by measured cost: at a migration, when the busiest process's compute time since the
  // last migration (wall time less the time in exchanges) is more than `threshold` times the mean,
  // the cells are cut afresh, sharing that time out (docs/mpi.md). Default 1.1; 0 cuts at every
  // migration; infinity never. SCRIBESPH_REBALANCE_THRESHOLD sets it for a run (tests).
  void set_rebalance_threshold(double threshold) { threshold_ = threshold; }
  std::size_t planned_size() const override { return sources_.size(); }
  void adopt(std::span<const Vec3> positions, std::span<const std::uint8_t> active,
             std::span<const double> radii) override;
  void all_gather_ordered(std::span<const std::byte> records, std::size_t width,
                          std::vector<std::byte>& merged) const override;

  // The halo: how many copies this process holds.
  std::size_t halo_size() const { return halo_size_; }
  const CommStats& stats() const { return stats_; }

 protected:
  void move_bytes(const std::byte* old_entries, std::byte* new_entries, std::size_t width) const override;

 private:
  // Where a new local slot's particle comes from: old local index (rank < 0), or entry `index` of
  // the message from `rank`.
  struct Source {
    int rank = -1;
    std::uint32_t index = 0;
  };

  const Comm& comm_;
  Partition partition_;
  double radius_;
  // A graded block's reach per part (part_reach) and its largest value; empty for one radius.
  std::vector<double> reach_;
  double max_reach_ = 0.0;
  std::size_t owned_ = 0, halo_size_ = 0;
  std::vector<std::vector<std::uint32_t>> to_, from_;  // halo updates, per process
  // The planned migration.
  std::vector<std::vector<std::uint32_t>> send_;  // old local indices to each process
  std::vector<Source> sources_;                   // per new local slot
  std::size_t planned_owned_ = 0;
  bool local_only_ = false;  // distribute(): every source local, no messages
  // True (on every process alike) when the last window's compute times are out of balance.
  bool rebalance_due();
  void rebalance(std::span<const Vec3> positions, std::span<const std::uint32_t> ids,
                 std::span<const std::uint32_t> work);
  // The parts other than `except` that need a copy of the particle at x with list radius
  // `own_radius` (ignored for one radius), into near_.
  void parts_needing(const Vec3& x, double own_radius, int except);
  // Every part's reach (part_reach) from this process's owned particles, gathered (collective).
  void gather_reach(std::span<const Vec3> positions, std::span<const std::uint8_t> active,
                    std::span<const double> radii);
  // Sets reach_ and max_reach_ (empty: one radius).
  void use_reach(std::vector<double> reach);

  mutable CommStats stats_;
  std::chrono::steady_clock::time_point plan_start_;
  double threshold_ = 1.1;
  std::chrono::steady_clock::time_point window_start_ = std::chrono::steady_clock::now();
  double window_comm_seconds_ = 0.0;  // exchange time before the window began
  double window_compute_ = 0.0;       // this process's compute time in the last window
  // Message buffers, kept between calls.
  mutable std::vector<Bytes> out_, in_;
  std::vector<int> near_;
};

}  // namespace scribesph::parallel
