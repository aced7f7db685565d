// parallel::Comm for a build without MPI: one process, every collective a copy.
#include "parallel/comm.hpp"

#include <cstdio>
#include <cstdlib>

namespace scribesph::parallel {

const Comm& Comm::world() {
  static const Comm one(0, 1);
  return one;
}

bool Comm::any(bool local) const { return local; }
double Comm::min(double local) const { return local; }
double Comm::max(double local) const { return local; }
void Comm::min(std::span<double>) const {}
void Comm::max(std::span<double>) const {}
std::uint64_t Comm::sum(std::uint64_t local) const { return local; }
std::uint64_t Comm::min(std::uint64_t local) const { return local; }

void Comm::all_to_all(const std::vector<Bytes>& send, std::vector<Bytes>& recv) const { recv = send; }
void Comm::exchange(const std::vector<Bytes>&, std::vector<Bytes>&) const {}
void Comm::all_gather(std::span<const std::byte> mine, std::vector<Bytes>& all) const {
  all.assign(1, Bytes(mine.begin(), mine.end()));
}
void Comm::gather_to_root(std::span<const std::byte> mine, std::vector<Bytes>& all) const { all_gather(mine, all); }
void Comm::broadcast(std::string&, int) const {}
void Comm::broadcast(int&, int) const {}
void Comm::abort(int code) const { std::exit(code); }

namespace {
long launcher_value(const char* a, const char* b) {
  for (const char* name : {a, b})
    if (const char* v = std::getenv(name)) return std::strtol(v, nullptr, 10);
  return -1;
}
}  // namespace

// Started by mpirun on several processes, a build without MPI would run the same case that many
// times into the same folder: refused, one line (from the first process), exit 2.
Session::Session(int&, char**&) {
  const long size = launcher_value("OMPI_COMM_WORLD_SIZE", "PMI_SIZE");
  if (size <= 1) return;
  if (launcher_value("OMPI_COMM_WORLD_RANK", "PMI_RANK") <= 0) {
    std::fprintf(stderr,
                 "scribesph: error: started on %ld MPI processes, but this scribesph was built without MPI "
                 "(install libopenmpi-dev and rebuild; docs/mpi.md)\n",
                 size);
  }
  std::exit(2);
}
Session::~Session() = default;

bool mpi_built() { return false; }

}  // namespace scribesph::parallel
