#pragma once
// The MPI calls of a distributed run, on the world communicator, behind an interface without MPI
// types: comm_mpi.cpp implements it when the build has MPI (SCRIBESPH_MPI), comm_serial.cpp as one
// process otherwise, so the rest of the code compiles and the decomposition can be tested either way.
//
// MPI is initialised only when the process was started by an MPI launcher (mpirun sets
// OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK): a binary built with MPI started alone is the serial
// program, without MPI_Init.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace scribesph::parallel {

using Bytes = std::vector<std::byte>;

class Comm {
 public:
  // The world communicator (one process when MPI is not in use).
  static const Comm& world();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }

  // Exact reductions over every process.
  bool any(bool local) const;
  double min(double local) const;
  double max(double local) const;
  void min(std::span<double> values) const;  // element by element, in place
  void max(std::span<double> values) const;
  std::uint64_t sum(std::uint64_t local) const;
  std::uint64_t min(std::uint64_t local) const;

  // send[r] to process r; recv[r] from r (sized here).
  void all_to_all(const std::vector<Bytes>& send, std::vector<Bytes>& recv) const;
  // send[r] to r and recv[r] from r where either is not empty, recv[r] already of the size r sends
  // (both sides know the sizes); point to point, only between neighbours.
  void exchange(const std::vector<Bytes>& send, std::vector<Bytes>& recv) const;
  // Every process's `mine`, on every process (all[r] from r).
  void all_gather(std::span<const std::byte> mine, std::vector<Bytes>& all) const;
  // Every process's `mine` on the root (all[r] from r; left empty elsewhere).
  void gather_to_root(std::span<const std::byte> mine, std::vector<Bytes>& all) const;
  // `value` from `root` to every process.
  void broadcast(std::string& value, int root) const;
  void broadcast(int& value, int root) const;

  // Ends every process with `code` (after the caller printed why).
  [[noreturn]] void abort(int code) const;

 private:
  Comm(int rank, int size) : rank_(rank), size_(size) {}
  friend class Session;
  int rank_ = 0;
  int size_ = 1;
};

// MPI_Init when started by an MPI launcher, MPI_Finalize at the end; one per program (main).
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

// True in a binary built with MPI.
bool mpi_built();
// True when this run is spread over more than one process.
inline bool distributed() { return Comm::world().size() > 1; }

}  // namespace scribesph::parallel
