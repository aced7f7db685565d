#include "parallel/decomposition.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

namespace scribesph::parallel {
namespace {
double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Owned: in the part's cell; halo: active, elsewhere, nearer the cell than halo_of(i).
template <class HaloRadius>
Arrangement arrange_by(const Partition& partition, int part, std::span<const Vec3> positions,
                       std::span<const std::uint8_t> active, HaloRadius halo_of) {
  Arrangement a;
  const Box& cell = partition.cell(part);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double radius = halo_of(i);
    if (partition.owner(positions[i]) == part) {
      a.owned.push_back(static_cast<std::uint32_t>(i));
    } else if (active[i] && distance2(cell, positions[i]) < radius * radius) {
      a.halo.push_back(static_cast<std::uint32_t>(i));
    }
  }
  return a;
}
}  // namespace

Arrangement arrange(const Partition& partition, int part, std::span<const Vec3> positions,
                    std::span<const std::uint8_t> active, double radius) {
  return arrange_by(partition, part, positions, active, [radius](std::size_t) { return radius; });
}

std::vector<double> part_reach(const Partition& partition, std::span<const Vec3> positions,
                               std::span<const std::uint8_t> active, std::span<const double> radii) {
  std::vector<double> reach(static_cast<std::size_t>(partition.parts()), 0.0);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!active[i]) continue;
    double& r = reach[static_cast<std::size_t>(partition.owner(positions[i]))];
    r = std::max(r, radii[i]);
  }
  return reach;
}

double halo_radius(double own_radius, double reach) { return 0.5 * (own_radius + reach); }

Arrangement arrange(const Partition& partition, int part, std::span<const Vec3> positions,
                    std::span<const std::uint8_t> active, std::span<const double> radii,
                    std::span<const double> reach) {
  const double part_reach = reach[static_cast<std::size_t>(part)];
  return arrange_by(partition, part, positions, active,
                    [&](std::size_t i) { return halo_radius(radii[i], part_reach); });
}

Decomposition::Decomposition(const Comm& comm, Partition partition, double list_radius)
    : comm_(comm), partition_(std::move(partition)), radius_(list_radius) {
  const auto ranks = static_cast<std::size_t>(comm_.size());
  to_.resize(ranks);
  from_.resize(ranks);
  send_.resize(ranks);
  out_.resize(ranks);
  in_.resize(ranks);
}

void Decomposition::distribute(sph::Particles& p, sph::ExternalForce* external, std::vector<double> radii,
                               std::vector<Vec3>* built_positions, std::vector<std::uint8_t>* built_active) {
  std::vector<std::uint8_t> active(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) active[i] = p.is_eroded(i) ? 0 : 1;
  const bool restart = built_positions && built_active;
  const std::span<const Vec3> at = restart ? std::span<const Vec3>(*built_positions) : p.position;
  const std::span<const std::uint8_t> listed = restart ? std::span<const std::uint8_t>(*built_active) : active;
  use_reach(radii.empty() ? std::vector<double>() : part_reach(partition_, at, listed, radii));  // every process has every particle
  const Arrangement a = radii.empty() ? arrange(partition_, comm_.rank(), at, listed, radius_)
                                      : arrange(partition_, comm_.rank(), at, listed, radii, reach_);
  // Every source is local: move_bytes sends nothing (and, every process knowing it, waits for nothing).
  for (auto& s : send_) s.clear();
  sources_.clear();
  for (const std::uint32_t i : a.owned) sources_.push_back({-1, i});
  for (const std::uint32_t i : a.halo) sources_.push_back({-1, i});
  planned_owned_ = a.owned.size();
  local_only_ = true;
  p.for_each_field([&](auto& field) { move(field); });
  if (external) external->redistribute(*this);
  if (restart) {
    move(*built_positions);
    move(*built_active);
  }
  if (!radii.empty()) move(radii);
  local_only_ = false;
  if (restart) {
    adopt(*built_positions, *built_active, radii);
  } else {
    active.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) active[i] = p.is_eroded(i) ? 0 : 1;
    adopt(p.position, active, radii);
  }
  stats_ = CommStats{};  // the set-up's cut is not a migration
}

// Each owned particle goes to the owner of the cell it is in now and, when active, as a copy to the
// other processes within the list radius. Headers (id, owned or copy) go first, so that every
// process can order its new particles by id before any field arrives.
bool Decomposition::rebalance_due() {
  const double comm = stats_.halo_seconds + stats_.migration_seconds + stats_.gather_seconds;
  window_compute_ = std::max(seconds_since(window_start_) - (comm - window_comm_seconds_), 0.0);
  window_start_ = std::chrono::steady_clock::now();
  window_comm_seconds_ = comm;
  std::vector<Bytes> all;
  comm_.all_gather(std::as_bytes(std::span(&window_compute_, 1)), all);
  double max = 0.0, sum = 0.0;
  for (const Bytes& b : all) {
    double t = 0.0;
    std::memcpy(&t, b.data(), sizeof t);
    max = std::max(max, t);
    sum += t;
  }
  const double mean = sum / comm_.size();
  return mean > 0.0 && max > threshold_ * mean;
}

// Every owned particle's position and weight, on every process in id order, then the same
// weighted bisection everywhere. A process's measured time is shared out among its particles in
// proportion to their work.
void Decomposition::rebalance(std::span<const Vec3> positions, std::span<const std::uint32_t> ids,
                              std::span<const std::uint32_t> work) {
  struct Record {
    std::uint64_t id;
    Vec3 x;
    double weight;
  };
  double total_work = 0.0;
  for (std::size_t i = 0; i < owned_; ++i) total_work += work[i];
  const double per_work = total_work > 0.0 ? std::max(window_compute_, 1e-9) / total_work : 0.0;
  std::vector<Record> mine(owned_);
  for (std::size_t i = 0; i < owned_; ++i) mine[i] = {ids[i], positions[i], work[i] * per_work};
  std::vector<std::byte> merged;
  const double gathered = stats_.gather_seconds;  // that stays the grain's
  all_gather_ordered(sph::record_bytes(mine), sizeof(Record), merged);
  stats_.gather_seconds = gathered;
  std::vector<Record> all;
  sph::records_from_bytes(merged, all);
  std::vector<Vec3> x(all.size());
  std::vector<double> w(all.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    x[k] = all[k].x;
    w[k] = all[k].weight;
  }
  partition_ = Partition::bisect(x, comm_.size(), w);
  ++stats_.rebalances;
}

void Decomposition::parts_needing(const Vec3& x, double own_radius, int except) {
  if (reach_.empty()) {
    partition_.parts_near(x, radius_, except, near_);
    return;
  }
  // The candidates within the largest halo radius, then each part's own.
  partition_.parts_near(x, halo_radius(own_radius, max_reach_), except, near_);
  std::erase_if(near_, [&](int r) {
    const double radius = halo_radius(own_radius, reach_[static_cast<std::size_t>(r)]);
    return !(distance2(partition_.cell(r), x) < radius * radius);
  });
}

// Each process's reach per part from the particles it owns now, at their new owners, and the
// largest over the processes (max is exact: every process gets the same values).
void Decomposition::gather_reach(std::span<const Vec3> positions, std::span<const std::uint8_t> active,
                                 std::span<const double> radii) {
  if (radii.empty()) {
    use_reach({});
    return;
  }
  const std::vector<double> mine =
      part_reach(partition_, positions.first(owned_), active.first(owned_), radii.first(owned_));
  std::vector<Bytes> all;
  comm_.all_gather(std::as_bytes(std::span(mine)), all);
  std::vector<double> reach(mine.size(), 0.0);
  for (const Bytes& b : all) {
    for (std::size_t r = 0; r < reach.size(); ++r) {
      double v = 0.0;
      std::memcpy(&v, b.data() + r * sizeof v, sizeof v);
      reach[r] = std::max(reach[r], v);
    }
  }
  use_reach(std::move(reach));
}

void Decomposition::use_reach(std::vector<double> reach) {
  reach_ = std::move(reach);
  max_reach_ = reach_.empty() ? 0.0 : *std::max_element(reach_.begin(), reach_.end());
}

void Decomposition::plan(std::span<const Vec3> positions, std::span<const std::uint32_t> ids,
                         std::span<const std::uint8_t> active, std::span<const std::uint32_t> work,
                         std::span<const double> radii) {
  plan_start_ = std::chrono::steady_clock::now();  // a re-balancing counts as part of the migration
  if (rebalance_due()) rebalance(positions, ids, work);
  gather_reach(positions, active, radii);
  struct Header {
    std::uint32_t id;
    std::uint32_t owned;
  };
  struct Slot {
    std::uint32_t id;
    Source source;
  };
  const int me = comm_.rank();
  std::vector<Slot> owned, halo;
  for (auto& s : send_) s.clear();
  std::vector<std::vector<Header>> headers(send_.size());
  const auto send = [&](int to, std::uint32_t i, bool as_owner) {
    send_[static_cast<std::size_t>(to)].push_back(i);
    headers[static_cast<std::size_t>(to)].push_back({ids[i], as_owner ? 1u : 0u});
  };
  for (std::uint32_t i = 0; i < owned_; ++i) {
    const int owner = partition_.owner(positions[i]);
    if (owner == me) owned.push_back({ids[i], {-1, i}});
    else send(owner, i, true);
    if (!active[i]) continue;
    parts_needing(positions[i], reach_.empty() ? radius_ : radii[i], owner);
    for (const int r : near_) {
      if (r == me) halo.push_back({ids[i], {-1, i}});
      else send(r, i, false);
    }
  }
  for (std::size_t r = 0; r < headers.size(); ++r) {
    out_[r].resize(headers[r].size() * sizeof(Header));
    if (!headers[r].empty()) std::memcpy(out_[r].data(), headers[r].data(), out_[r].size());
  }
  comm_.all_to_all(out_, in_);
  for (std::size_t r = 0; r < in_.size(); ++r) {
    const std::size_t count = in_[r].size() / sizeof(Header);
    for (std::uint32_t k = 0; k < count; ++k) {
      Header h;
      std::memcpy(&h, in_[r].data() + k * sizeof(Header), sizeof h);
      (h.owned ? owned : halo).push_back({h.id, {static_cast<int>(r), k}});
    }
  }
  const auto by_id = [](const Slot& a, const Slot& b) { return a.id < b.id; };
  std::sort(owned.begin(), owned.end(), by_id);
  std::sort(halo.begin(), halo.end(), by_id);
  sources_.clear();
  for (const Slot& s : owned) sources_.push_back(s.source);
  for (const Slot& s : halo) sources_.push_back(s.source);
  planned_owned_ = owned.size();
}

void Decomposition::move_bytes(const std::byte* old_entries, std::byte* new_entries, std::size_t width) const {
  if (!local_only_) {
    for (std::size_t r = 0; r < send_.size(); ++r) {
      out_[r].resize(send_[r].size() * width);
      for (std::size_t k = 0; k < send_[r].size(); ++k)
        std::memcpy(out_[r].data() + k * width, old_entries + std::size_t{send_[r][k]} * width, width);
    }
    for (const Bytes& b : out_) stats_.migration_bytes += b.size();
    comm_.all_to_all(out_, in_);
  }
  for (std::size_t k = 0; k < sources_.size(); ++k) {
    const Source& s = sources_[k];
    const std::byte* from = s.rank < 0 ? old_entries + std::size_t{s.index} * width
                                       : in_[static_cast<std::size_t>(s.rank)].data() + std::size_t{s.index} * width;
    std::memcpy(new_entries + k * width, from, width);
  }
}

// Who sends halo updates to whom, from the positions alone: the owner and the holder of a copy
// decide alike (the same test as in plan() and arrange()).
void Decomposition::adopt(std::span<const Vec3> positions, std::span<const std::uint8_t> active,
                          std::span<const double> radii) {
  owned_ = planned_owned_;
  halo_size_ = positions.size() - owned_;
  for (auto& t : to_) t.clear();
  for (auto& f : from_) f.clear();
  const int me = comm_.rank();
  for (std::uint32_t i = 0; i < owned_; ++i) {
    if (!active[i]) continue;
    parts_needing(positions[i], reach_.empty() ? radius_ : radii[i], me);
    for (const int r : near_) to_[static_cast<std::size_t>(r)].push_back(i);
  }
  for (std::size_t k = owned_; k < positions.size(); ++k)
    from_[static_cast<std::size_t>(partition_.owner(positions[k]))].push_back(static_cast<std::uint32_t>(k));
  if (!local_only_) {
    stats_.migration_seconds += seconds_since(plan_start_);
    ++stats_.migrations;
  }
}

void Decomposition::update_halo(std::span<const sph::FieldRef> fields) {
  const auto start = std::chrono::steady_clock::now();
  std::size_t record = 0;
  for (const sph::FieldRef& f : fields) record += f.width;
  for (std::size_t r = 0; r < to_.size(); ++r) {
    out_[r].resize(to_[r].size() * record);
    std::byte* out = out_[r].data();
    for (const std::uint32_t i : to_[r]) {
      for (const sph::FieldRef& f : fields) {
        std::memcpy(out, static_cast<const std::byte*>(f.data) + i * f.width, f.width);
        out += f.width;
      }
    }
    in_[r].resize(from_[r].size() * record);
  }
  for (const Bytes& b : out_) stats_.halo_bytes += b.size();
  comm_.exchange(out_, in_);
  for (std::size_t r = 0; r < from_.size(); ++r) {
    const std::byte* in = in_[r].data();
    for (const std::uint32_t k : from_[r]) {
      for (const sph::FieldRef& f : fields) {
        std::memcpy(static_cast<std::byte*>(f.data) + k * f.width, in, f.width);
        in += f.width;
      }
    }
  }
  stats_.halo_seconds += seconds_since(start);
  ++stats_.halo_updates;
}

void Decomposition::all_gather_ordered(std::span<const std::byte> records, std::size_t width,
                                       std::vector<std::byte>& merged) const {
  const auto start = std::chrono::steady_clock::now();
  comm_.all_gather(records, in_);
  struct Entry {
    std::uint64_t key;
    const std::byte* record;
  };
  std::vector<Entry> entries;
  for (const Bytes& part : in_) {
    for (std::size_t k = 0; k + width <= part.size(); k += width) {
      std::uint64_t key;
      std::memcpy(&key, part.data() + k, sizeof key);
      entries.push_back({key, part.data() + k});
    }
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
  merged.resize(entries.size() * width);
  for (std::size_t k = 0; k < entries.size(); ++k) std::memcpy(merged.data() + k * width, entries[k].record, width);
  stats_.gather_seconds += seconds_since(start);
}

}  // namespace scribesph::parallel
