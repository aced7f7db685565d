// parallel::Comm for a build without MPI: one process, every collective a copy.
#include "parallel/comm.hpp"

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

Session::Session(int&, char**&) {}
Session::~Session() = default;

bool mpi_built() { return false; }

}  // namespace scribesph::parallel
