#include "parallel/gather.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

namespace scribesph::parallel {
namespace {

std::size_t record_width(const sph::Particles& p) {
  std::size_t width = 0;
  p.for_each_field([&](const auto& field) { width += sizeof(field[0]); });
  return width;
}

}  // namespace

void gather_particles(const Comm& comm, const sph::Particles& local, std::size_t owned,
                      std::span<const std::uint32_t> ids, sph::Particles& mirror) {
  // A record: the id, then every field.
  const std::size_t width = sizeof(std::uint32_t) + record_width(local);
  Bytes mine;
  for (std::size_t i = 0; i < owned; ++i) {
    if (!ids.empty() && !std::binary_search(ids.begin(), ids.end(), local.id[i])) continue;
    const std::size_t at = mine.size();
    mine.resize(at + width);
    std::byte* out = mine.data() + at;
    std::memcpy(out, &local.id[i], sizeof(std::uint32_t));
    out += sizeof(std::uint32_t);
    local.for_each_field([&](const auto& field) {
      std::memcpy(out, &field[i], sizeof(field[i]));
      out += sizeof(field[i]);
    });
  }
  std::vector<Bytes> all;
  comm.gather_to_root(mine, all);
  if (!comm.root()) return;
  for (const Bytes& part : all) {
    for (std::size_t at = 0; at + width <= part.size(); at += width) {
      const std::byte* in = part.data() + at;
      std::uint32_t id = 0;
      std::memcpy(&id, in, sizeof id);
      in += sizeof id;
      mirror.for_each_field([&](auto& field) {
        std::memcpy(&field[id], in, sizeof(field[id]));
        in += sizeof(field[id]);
      });
    }
  }
}

sph::EnergyMomentum gather_energy_momentum(const Comm& comm, const sph::Particles& local, std::size_t owned,
                                           std::size_t total) {
  struct Term {
    std::uint32_t id;
    std::uint8_t flags;
    double mass, u, external_work;
    Vec3 velocity;
  };
  std::vector<Term> terms(owned);
  for (std::size_t i = 0; i < owned; ++i)
    terms[i] = {local.id[i],  local.flags[i], local.mass[i], local.specific_internal_energy[i],
                local.external_work[i], local.velocity[i]};
  std::vector<Bytes> all;
  comm.gather_to_root(sph::record_bytes(terms), all);
  if (!comm.root()) return {};
  // The fields energy_momentum reads, at index = id, then the serial sum.
  sph::Particles p;
  p.mass.resize(total);
  p.velocity.resize(total);
  p.specific_internal_energy.resize(total);
  p.external_work.resize(total);
  p.flags.resize(total);
  for (const Bytes& part : all) {
    for (std::size_t at = 0; at + sizeof(Term) <= part.size(); at += sizeof(Term)) {
      Term t;
      std::memcpy(&t, part.data() + at, sizeof t);
      p.mass[t.id] = t.mass;
      p.velocity[t.id] = t.velocity;
      p.specific_internal_energy[t.id] = t.u;
      p.external_work[t.id] = t.external_work;
      p.flags[t.id] = t.flags;
    }
  }
  return sph::energy_momentum(p, total);
}

Vec3 sum_on_root(const Comm& comm, const Vec3& value) {
  std::vector<Bytes> all;
  comm.gather_to_root(std::as_bytes(std::span(&value, 1)), all);
  Vec3 sum;
  for (const Bytes& part : all) {
    Vec3 v;
    std::memcpy(&v, part.data(), sizeof v);
    sum += v;
  }
  return sum;
}

}  // namespace scribesph::parallel
