#pragma once
// What the solver and the grain contact see of a domain decomposition (docs/mpi.md): the process's
// share of the particles, the exchanges that keep the halo copies current, the migration at
// neighbour-list rebuilds and the reductions. No MPI here: src/parallel implements it. A serial run
// has no Domain and takes the serial path unchanged.
//
// Contract of the local particle arrays while a Domain is in use: indices [0, owned()) are the
// process's own particles, sorted by id; [owned(), size) are halo copies of other processes'
// particles, sorted by id, holding every active particle within the list radius of the process's
// cell. Each owned particle thus finds in the local arrays the neighbours it has in the serial run.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

#include "core/vec3.hpp"

namespace scribesph::sph {

// One per-particle array for an exchange: `width` bytes per particle.
struct FieldRef {
  void* data = nullptr;
  std::size_t width = 0;

  template <class T>
  static FieldRef of(std::vector<T>& field) {
    return {field.data(), sizeof(T)};
  }
};

class Domain {
 public:
  virtual ~Domain() = default;

  // The process's own particles: the first owned() local ones.
  virtual std::size_t owned() const = 0;
  // True on one process only (rank 0): the one that holds the whole of a quantity kept once, such
  // as a restored sum that the processes go on adding to.
  virtual bool leads() const = 0;
  // Exact reductions over all processes (collective).
  virtual bool any(bool local) const = 0;
  virtual double min(double local) const = 0;
  virtual double max(double local) const = 0;
  virtual std::uint64_t sum(std::uint64_t local) const = 0;

  // Copies the owners' values of `fields` into the halo copies, bit for bit (collective).
  virtual void update_halo(std::span<const FieldRef> fields) = 0;

  // Migration, at a neighbour-list rebuild: plan() decides at the current positions who owns and
  // who needs each particle (only `active` ones get halo copies); then move() carries every
  // per-particle field to its new place (the same plan for each, collective), and adopt(), given
  // the moved positions and activity, makes the new arrangement current (owned(), the halo's
  // senders and receivers).
  // `work`: a cost measure per owned particle (its list entries, + 1), by which a re-balancing
  // (docs/mpi.md) shares the measured time out among the particles. `radii`: a graded block's list
  // radius per local particle (before the migration in plan(), after it in adopt()), by which the
  // halos follow the local radius; empty for one radius.
  virtual void plan(std::span<const Vec3> positions, std::span<const std::uint32_t> ids,
                    std::span<const std::uint8_t> active, std::span<const std::uint32_t> work,
                    std::span<const double> radii) = 0;
  virtual std::size_t planned_size() const = 0;
  template <class T>
  void move(std::vector<T>& field) const {
    static_assert(std::is_trivially_copyable_v<T>, "fields move as bytes");
    std::vector<T> moved(planned_size());
    move_bytes(reinterpret_cast<const std::byte*>(field.data()), reinterpret_cast<std::byte*>(moved.data()),
               sizeof(T));
    field.swap(moved);
  }
  virtual void adopt(std::span<const Vec3> positions, std::span<const std::uint8_t> active,
                     std::span<const double> radii) = 0;

  // Every process's `records` (each `width` bytes, starting with a std::uint64_t key, each process's
  // in ascending key order), merged into ascending key order on every process (collective).
  virtual void all_gather_ordered(std::span<const std::byte> records, std::size_t width,
                                  std::vector<std::byte>& merged) const = 0;

 protected:
  // new[k] (planned_size() entries of `width` bytes) from the old local entries and the received ones.
  virtual void move_bytes(const std::byte* old_entries, std::byte* new_entries, std::size_t width) const = 0;
};

// Records of trivially copyable T as bytes, for Domain::all_gather_ordered.
template <class T>
std::span<const std::byte> record_bytes(const std::vector<T>& records) {
  return {reinterpret_cast<const std::byte*>(records.data()), records.size() * sizeof(T)};
}
template <class T>
void records_from_bytes(const std::vector<std::byte>& bytes, std::vector<T>& records) {
  records.resize(bytes.size() / sizeof(T));
  if (!bytes.empty()) std::memcpy(records.data(), bytes.data(), records.size() * sizeof(T));
}

}  // namespace scribesph::sph
