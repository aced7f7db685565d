// parallel::Comm over MPI (built with SCRIBESPH_MPI): MPI_COMM_WORLD, bytes as MPI_BYTE. Message
// sizes are ints (MPI's counts): below 2 GiB between two processes, which phase 1 does not check.
#include <mpi.h>

#include <cstdlib>
#include <limits>

#include "parallel/comm.hpp"

namespace scribesph::parallel {
namespace {

Comm*& world_pointer() {
  static Comm* world = nullptr;
  return world;
}

bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(name)) return true;
  return false;
}

int count_of(std::size_t bytes) { return static_cast<int>(bytes); }

// Counts and displacements of byte buffers, for the v-collectives.
struct Layout {
  std::vector<int> counts, displacements;
  int total = 0;
  explicit Layout(const std::vector<int>& c) : counts(c), displacements(c.size(), 0) {
    for (std::size_t r = 0; r < c.size(); ++r) {
      displacements[r] = total;
      total += c[r];
    }
  }
};

void split(const Bytes& flat, const Layout& layout, std::vector<Bytes>& parts) {
  parts.resize(layout.counts.size());
  for (std::size_t r = 0; r < parts.size(); ++r) {
    const auto first = flat.begin() + layout.displacements[r];
    parts[r].assign(first, first + layout.counts[r]);
  }
}

}  // namespace

const Comm& Comm::world() {
  static const Comm one(0, 1);
  return world_pointer() ? *world_pointer() : one;
}

Session::Session(int& argc, char**& argv) {
  if (!launched_by_mpi()) return;
  int provided = 0;
  // Only the main thread calls MPI (OpenMP regions do not).
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  world_pointer() = new Comm(rank, size);
}

Session::~Session() {
  if (!world_pointer()) return;
  MPI_Finalize();
  delete world_pointer();
  world_pointer() = nullptr;
}

bool mpi_built() { return true; }

bool Comm::any(bool local) const {
  if (size_ == 1) return local;
  int value = local ? 1 : 0, result = 0;
  MPI_Allreduce(&value, &result, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  return result != 0;
}

double Comm::min(double local) const {
  if (size_ == 1) return local;
  double result = 0.0;
  MPI_Allreduce(&local, &result, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  return result;
}

double Comm::max(double local) const {
  if (size_ == 1) return local;
  double result = 0.0;
  MPI_Allreduce(&local, &result, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return result;
}

void Comm::min(std::span<double> values) const {
  if (size_ > 1) MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
}

void Comm::max(std::span<double> values) const {
  if (size_ > 1) MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
}

std::uint64_t Comm::sum(std::uint64_t local) const {
  if (size_ == 1) return local;
  std::uint64_t result = 0;
  MPI_Allreduce(&local, &result, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  return result;
}

std::uint64_t Comm::min(std::uint64_t local) const {
  if (size_ == 1) return local;
  std::uint64_t result = 0;
  MPI_Allreduce(&local, &result, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
  return result;
}

void Comm::all_to_all(const std::vector<Bytes>& send, std::vector<Bytes>& recv) const {
  std::vector<int> send_counts(static_cast<std::size_t>(size_)), recv_counts(send_counts.size());
  Bytes flat;
  for (int r = 0; r < size_; ++r) {
    send_counts[static_cast<std::size_t>(r)] = count_of(send[static_cast<std::size_t>(r)].size());
    flat.insert(flat.end(), send[static_cast<std::size_t>(r)].begin(), send[static_cast<std::size_t>(r)].end());
  }
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  const Layout out(send_counts), in(recv_counts);
  Bytes received(static_cast<std::size_t>(in.total));
  MPI_Alltoallv(flat.data(), out.counts.data(), out.displacements.data(), MPI_BYTE, received.data(),
                in.counts.data(), in.displacements.data(), MPI_BYTE, MPI_COMM_WORLD);
  split(received, in, recv);
}

void Comm::exchange(const std::vector<Bytes>& send, std::vector<Bytes>& recv) const {
  std::vector<MPI_Request> requests;
  requests.reserve(2 * static_cast<std::size_t>(size_));
  constexpr int tag = 15;
  for (int r = 0; r < size_; ++r) {
    Bytes& in = recv[static_cast<std::size_t>(r)];
    if (in.empty()) continue;
    requests.emplace_back();
    MPI_Irecv(in.data(), count_of(in.size()), MPI_BYTE, r, tag, MPI_COMM_WORLD, &requests.back());
  }
  for (int r = 0; r < size_; ++r) {
    const Bytes& out = send[static_cast<std::size_t>(r)];
    if (out.empty()) continue;
    requests.emplace_back();
    MPI_Isend(out.data(), count_of(out.size()), MPI_BYTE, r, tag, MPI_COMM_WORLD, &requests.back());
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
}

void Comm::all_gather(std::span<const std::byte> mine, std::vector<Bytes>& all) const {
  std::vector<int> counts(static_cast<std::size_t>(size_));
  int count = count_of(mine.size());
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  const Layout in(counts);
  Bytes flat(static_cast<std::size_t>(in.total));
  MPI_Allgatherv(mine.data(), count, MPI_BYTE, flat.data(), in.counts.data(), in.displacements.data(), MPI_BYTE,
                 MPI_COMM_WORLD);
  split(flat, in, all);
}

void Comm::gather_to_root(std::span<const std::byte> mine, std::vector<Bytes>& all) const {
  std::vector<int> counts(static_cast<std::size_t>(size_));
  int count = count_of(mine.size());
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  const Layout in(counts);
  Bytes flat(root() ? static_cast<std::size_t>(in.total) : 0);
  MPI_Gatherv(mine.data(), count, MPI_BYTE, flat.data(), in.counts.data(), in.displacements.data(), MPI_BYTE, 0,
              MPI_COMM_WORLD);
  if (root()) split(flat, in, all);
  else all.clear();
}

void Comm::broadcast(std::string& value, int root) const {
  if (size_ == 1) return;
  int length = static_cast<int>(value.size());
  MPI_Bcast(&length, 1, MPI_INT, root, MPI_COMM_WORLD);
  value.resize(static_cast<std::size_t>(length));
  MPI_Bcast(value.data(), length, MPI_CHAR, root, MPI_COMM_WORLD);
}

void Comm::broadcast(int& value, int root) const {
  if (size_ > 1) MPI_Bcast(&value, 1, MPI_INT, root, MPI_COMM_WORLD);
}

void Comm::abort(int code) const {
  if (world_pointer()) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

}  // namespace scribesph::parallel
