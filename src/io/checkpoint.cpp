#include "io/checkpoint.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "build_info.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace scribesph::io {
namespace {

static_assert(std::numeric_limits<double>::is_iec559, "checkpoints store IEEE-754 doubles as they are");
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are stored as packed doubles");

constexpr std::array<char, 8> magic = {'S', 'C', 'R', 'S', 'P', 'H', 'C', 'K'};
constexpr std::array<char, 8> end_magic = {'S', 'C', 'R', 'S', 'P', 'H', 'N', 'D'};
constexpr std::uint32_t byte_order_mark = 0x01020304u;
constexpr std::size_t prefix_bytes = 32;
constexpr std::size_t trailer_bytes = 24;
constexpr std::uint32_t max_version_length = 4096;

using Tag = std::array<char, 4>;
constexpr Tag tag_case = {'C', 'A', 'S', 'E'};
constexpr Tag tag_solver = {'S', 'O', 'L', 'V'};
constexpr Tag tag_particles = {'P', 'A', 'R', 'T'};
constexpr Tag tag_grain = {'G', 'R', 'A', 'N'};
constexpr Tag tag_output = {'O', 'U', 'T', 'P'};
constexpr Tag tag_rows = {'R', 'O', 'W', 'S'};
// Written only once an unloading grain has lost contact (GrainContactState::released), so that a
// checkpoint of any other run is the same bytes as before the latch existed.
constexpr Tag tag_released = {'U', 'N', 'L', 'D'};

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}

// ---- Serialisation, written once for both directions' sizes: a Sink is either the file or a counter.

// Counts bytes, so that a block's length can be written before its contents.
struct CountingSink {
  std::uint64_t size = 0;
  void bytes(const void*, std::size_t n) { size += n; }
};

// Writes to the atomic file and keeps the payload's length and CRC.
class FileSink {
 public:
  explicit FileSink(AtomicFile& file) : file_(file) {}
  void bytes(const void* data, std::size_t n) {
    crc_ = crc32(crc_, data, n);
    size_ += n;
    file_.write(data, n);
  }
  std::uint32_t crc() const { return crc_; }
  std::uint64_t size() const { return size_; }

 private:
  AtomicFile& file_;
  std::uint32_t crc_ = 0;
  std::uint64_t size_ = 0;
};

template <class T>
constexpr bool storable = std::is_trivially_copyable_v<T> &&
                          (std::is_arithmetic_v<T> || std::is_same_v<T, Vec3>);

template <class Sink, class T>
void put(Sink& sink, const T& value) {
  static_assert(storable<T>);
  sink.bytes(&value, sizeof(T));
}

template <class Sink, class T>
void put_array(Sink& sink, const std::vector<T>& values) {
  static_assert(storable<T>);
  put<Sink, std::uint64_t>(sink, values.size());
  sink.bytes(values.data(), values.size() * sizeof(T));
}

template <class Sink>
void put_string(Sink& sink, std::string_view text) {
  put<Sink, std::uint64_t>(sink, text.size());
  sink.bytes(text.data(), text.size());
}

template <class Sink>
void put_solver(Sink& s, const sph::SolverCheckpoint& c) {
  put(s, c.time);
  put(s, c.steps);
  put(s, c.dt);
  put(s, c.first_dt);
  put(s, c.reaction_impulse);
  put(s, c.neighbour_builds);
  put_array(s, c.neighbour_build_positions);
  put_array(s, c.neighbour_build_active);
}

// PointState field by field: the struct has padding (its bool), which must not reach the file.
constexpr std::size_t point_state_bytes = 10 * sizeof(double) + 1;

void pack_point_state(const material::PointState& st, unsigned char* out) {
  const double values[10] = {st.deviatoric_stress.xx, st.deviatoric_stress.yy, st.deviatoric_stress.zz,
                             st.deviatoric_stress.xy, st.deviatoric_stress.yz, st.deviatoric_stress.xz,
                             st.pressure, st.effective_plastic_strain, st.damage, st.bulking_pressure};
  std::memcpy(out, values, sizeof values);
  out[sizeof values] = st.failed ? 1 : 0;
}

material::PointState unpack_point_state(const unsigned char* in) {
  double v[10];
  std::memcpy(v, in, sizeof v);
  material::PointState st;
  st.deviatoric_stress = {v[0], v[1], v[2], v[3], v[4], v[5]};
  st.pressure = v[6];
  st.effective_plastic_strain = v[7];
  st.damage = v[8];
  st.bulking_pressure = v[9];
  st.failed = in[sizeof v] != 0;
  return st;
}

template <class Sink>
void put_particles(Sink& s, const sph::Particles& p) {
  put<Sink, std::uint64_t>(s, p.size());
  put_array(s, p.position);
  put_array(s, p.velocity);
  put_array(s, p.acceleration);
  put_array(s, p.dissipative_acceleration);
  put_array(s, p.external_acceleration);
  put_array(s, p.mass);
  put_array(s, p.smoothing_length);
  put_array(s, p.density);
  put_array(s, p.reference_density);
  put_array(s, p.material);
  put<Sink, std::uint64_t>(s, p.state.size());
  unsigned char packed[point_state_bytes];
  for (const material::PointState& st : p.state) {
    pack_point_state(st, packed);
    s.bytes(packed, sizeof packed);
  }
  put_array(s, p.sound_speed);
  put_array(s, p.specific_internal_energy);
  put_array(s, p.external_work);
  put_array(s, p.id);
  put_array(s, p.flags);
  put_array(s, p.faces);
}

template <class Sink>
void put_grain(Sink& s, const contact::GrainContactState& g) {
  put_array(s, g.tangential_history);
  put_array(s, g.particle_force);
  put(s, g.contact_work);
  put(s, g.force_on_grain);
  put(s, g.last_time);
  put<Sink, std::uint64_t>(s, g.contacts);
  put(s, g.max_penetration);
  put(s, g.spring_energy);
  put(s, g.peak_penetration);
}

template <class Sink>
void put_output(Sink& s, const OutputBookkeeping& o) {
  put(s, o.frames_written);
  put(s, o.last_frame_time);
  put(s, o.next_frame_time);
  put(s, o.next_sample_time);
  put(s, o.force_rows);
  put(s, o.energy_rows);
  put(s, o.probe_rows);
  put(s, o.next_checkpoint_time);
  put(s, o.peak_fn);
  put(s, o.peak_ft);
  put(s, o.sum_fn);
  put(s, o.sum_ft);
  put(s, o.force_samples);
  put(s, o.wall_seconds);
}

template <class Sink>
void put_table_rows(Sink& s, const std::vector<TableRows>& rows) {
  put<Sink, std::uint64_t>(s, rows.size());
  for (const TableRows& r : rows) {
    put_string(s, r.file);
    put(s, r.rows);
  }
}

// A block: tag, length of the contents, contents.
template <class Write>
void put_block(FileSink& sink, const Tag& tag, Write&& write) {
  CountingSink counter;
  write(counter);
  sink.bytes(tag.data(), tag.size());
  put<FileSink, std::uint64_t>(sink, counter.size);
  write(sink);
}

// ---- Reading: a bounded cursor over the payload; any overrun is a corrupt file.

class Source {
 public:
  Source(std::string_view data, const std::filesystem::path& file) : data_(data), file_(file) {}

  [[noreturn]] void fail(const std::string& reason) const {
    throw InputError(fmt::format("{}: not a usable checkpoint: {}", file_.string(), reason));
  }
  void bytes(void* out, std::size_t n) {
    if (n == 0) return;  // an empty array's data() may be null, which memcpy must not get
    if (n > data_.size() - pos_) fail(fmt::format("the data end inside block '{}'", block_));
    std::memcpy(out, data_.data() + pos_, n);
    pos_ += n;
  }
  template <class T>
  T get() {
    static_assert(storable<T>);
    T v;
    bytes(&v, sizeof(T));
    return v;
  }
  std::uint64_t get_count(std::uint64_t element_bytes) {
    const auto n = get<std::uint64_t>();
    if (element_bytes > 0 && n > (data_.size() - pos_) / element_bytes) {
      fail(fmt::format("block '{}' announces {} elements, more than it holds", block_, n));
    }
    return n;
  }
  template <class T>
  void get_array(std::vector<T>& out, std::uint64_t expected, const char* what) {
    const std::uint64_t n = get_count(sizeof(T));
    if (n != expected) fail(fmt::format("{} has {} entries for {} particles", what, n, expected));
    out.resize(n);
    bytes(out.data(), n * sizeof(T));
  }
  std::string get_string() {
    const std::uint64_t n = get_count(1);
    std::string s(n, '\0');
    bytes(s.data(), n);
    return s;
  }
  // Starts block `tag`; returns false (reading nothing) when the next block is another one.
  bool begin_block(const Tag& tag, bool required) {
    Tag found{};
    if (data_.size() - pos_ >= found.size()) std::memcpy(found.data(), data_.data() + pos_, found.size());
    if (found != tag) {
      if (!required) return false;
      fail(fmt::format("block '{}' missing", std::string_view(tag.data(), tag.size())));
    }
    pos_ += tag.size();
    block_ = std::string(tag.data(), tag.size());
    const auto length = get<std::uint64_t>();
    if (length > data_.size() - pos_) fail(fmt::format("block '{}' runs past the end", block_));
    block_end_ = pos_ + length;
    return true;
  }
  void end_block() {
    if (pos_ != block_end_) fail(fmt::format("block '{}' has a length that does not match its contents", block_));
  }
  bool at_end() const { return pos_ == data_.size(); }

 private:
  std::string_view data_;
  const std::filesystem::path& file_;
  std::size_t pos_ = 0;
  std::size_t block_end_ = 0;
  std::string block_ = "header";
};

void get_particles(Source& s, sph::Particles& p, std::uint64_t expected) {
  const auto n = s.get<std::uint64_t>();
  if (n != expected) s.fail(fmt::format("the particle block holds {} particles, the header says {}", n, expected));
  p.resize(n);
  s.get_array(p.position, n, "position");
  s.get_array(p.velocity, n, "velocity");
  s.get_array(p.acceleration, n, "acceleration");
  s.get_array(p.dissipative_acceleration, n, "dissipative_acceleration");
  s.get_array(p.external_acceleration, n, "external_acceleration");
  s.get_array(p.mass, n, "mass");
  s.get_array(p.smoothing_length, n, "smoothing_length");
  s.get_array(p.density, n, "density");
  s.get_array(p.reference_density, n, "reference_density");
  s.get_array(p.material, n, "material");
  if (s.get_count(point_state_bytes) != n) s.fail("the material states do not match the particle count");
  unsigned char packed[point_state_bytes];
  for (std::uint64_t i = 0; i < n; ++i) {
    s.bytes(packed, sizeof packed);
    p.state[i] = unpack_point_state(packed);
  }
  s.get_array(p.sound_speed, n, "sound_speed");
  s.get_array(p.specific_internal_energy, n, "specific_internal_energy");
  s.get_array(p.external_work, n, "external_work");
  s.get_array(p.id, n, "id");
  s.get_array(p.flags, n, "flags");
  s.get_array(p.faces, n, "faces");
}

void get_solver(Source& s, sph::SolverCheckpoint& c, std::uint64_t n) {
  c.time = s.get<double>();
  c.steps = s.get<std::uint64_t>();
  c.dt = s.get<double>();
  c.first_dt = s.get<double>();
  c.reaction_impulse = s.get<Vec3>();
  c.neighbour_builds = s.get<std::uint64_t>();
  s.get_array(c.neighbour_build_positions, n, "the neighbour-list reference");
  s.get_array(c.neighbour_build_active, n, "the neighbour-list active mask");
}

void get_grain(Source& s, contact::GrainContactState& g, std::uint64_t n) {
  s.get_array(g.tangential_history, n, "the grain's tangential history");
  s.get_array(g.particle_force, n, "the grain's per-particle forces");
  g.contact_work = s.get<double>();
  g.force_on_grain = s.get<Vec3>();
  g.last_time = s.get<double>();
  g.contacts = s.get<std::uint64_t>();
  g.max_penetration = s.get<double>();
  g.spring_energy = s.get<double>();
  g.peak_penetration = s.get<double>();
}

void get_output(Source& s, OutputBookkeeping& o) {
  o.frames_written = s.get<std::uint64_t>();
  o.last_frame_time = s.get<double>();
  o.next_frame_time = s.get<double>();
  o.next_sample_time = s.get<double>();
  o.force_rows = s.get<std::uint64_t>();
  o.energy_rows = s.get<std::uint64_t>();
  o.probe_rows = s.get<std::uint64_t>();
  o.next_checkpoint_time = s.get<double>();
  o.peak_fn = s.get<double>();
  o.peak_ft = s.get<double>();
  o.sum_fn = s.get<double>();
  o.sum_ft = s.get<double>();
  o.force_samples = s.get<std::uint64_t>();
  o.wall_seconds = s.get<double>();
}

void get_table_rows(Source& s, std::vector<TableRows>& rows) {
  const std::uint64_t n = s.get_count(2 * sizeof(std::uint64_t));  // a name's length and the rows at least
  for (std::uint64_t k = 0; k < n; ++k) {
    TableRows r;
    r.file = s.get_string();
    r.rows = s.get<std::uint64_t>();
    for (const TableRows& before : rows) {
      if (before.file == r.file) s.fail(fmt::format("block 'ROWS' counts the table '{}' twice", r.file));
    }
    rows.push_back(std::move(r));
  }
}

template <class T>
T load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

}  // namespace

std::uint32_t crc32(std::uint32_t crc, const void* data, std::size_t size) {
  static const std::array<std::uint32_t, 256> table = make_crc_table();
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::uint32_t c = ~crc;
  for (std::size_t i = 0; i < size; ++i) c = table[(c ^ bytes[i]) & 0xFFu] ^ (c >> 8);
  return ~c;
}

void write_checkpoint(const std::filesystem::path& file, std::string_view case_text,
                      const sph::Particles& particles, const sph::SolverCheckpoint& solver,
                      std::span<const contact::GrainContactState* const> grains, const OutputBookkeeping& output) {
  const std::string_view version = build::version;
  const std::uint64_t n = particles.size();

  std::array<char, prefix_bytes> prefix{};
  std::memcpy(prefix.data(), magic.data(), magic.size());
  const auto length = static_cast<std::uint32_t>(std::min<std::size_t>(version.size(), max_version_length));
  std::memcpy(prefix.data() + 8, &byte_order_mark, 4);
  std::memcpy(prefix.data() + 12, &checkpoint_format_version, 4);
  std::memcpy(prefix.data() + 16, &n, 8);
  std::memcpy(prefix.data() + 24, &length, 4);
  const std::uint32_t header_crc = crc32(crc32(0, prefix.data(), 28), version.data(), length);
  std::memcpy(prefix.data() + 28, &header_crc, 4);

  AtomicFile out(file);
  out.write(prefix.data(), prefix.size());
  out.write(version.data(), length);

  FileSink sink(out);
  put_block(sink, tag_case, [&](auto& s) { put_string(s, case_text); });
  put_block(sink, tag_solver, [&](auto& s) { put_solver(s, solver); });
  put_block(sink, tag_particles, [&](auto& s) { put_particles(s, particles); });
  for (const contact::GrainContactState* grain : grains) {
    put_block(sink, tag_grain, [&](auto& s) { put_grain(s, *grain); });
    if (grain->released) put_block(sink, tag_released, [&](auto& s) { put(s, std::uint64_t{1}); });
  }
  put_block(sink, tag_output, [&](auto& s) { put_output(s, output); });
  if (!output.table_rows.empty()) {
    put_block(sink, tag_rows, [&](auto& s) { put_table_rows(s, output.table_rows); });
  }

  std::array<char, trailer_bytes> trailer{};
  const std::uint64_t payload = sink.size();
  const std::uint32_t payload_crc = sink.crc();
  std::memcpy(trailer.data(), &payload, 8);
  std::memcpy(trailer.data() + 8, &payload_crc, 4);
  std::memcpy(trailer.data() + 16, end_magic.data(), end_magic.size());
  out.write(trailer.data(), trailer.size());
  out.commit();
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw InputError(fmt::format("{}: cannot open the checkpoint: {}", file.string(),
                                 std::error_code(errno, std::generic_category()).message()));
  }
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    throw InputError(fmt::format("{}: cannot read the checkpoint: {}", file.string(),
                                 std::error_code(errno, std::generic_category()).message()));
  }
  return parse_checkpoint(data, file);
}

Checkpoint parse_checkpoint(std::string_view data, const std::filesystem::path& file) {
  auto fail = [&](const std::string& reason) -> void {
    throw InputError(fmt::format("{}: not a usable checkpoint: {}", file.string(), reason));
  };

  if (data.size() >= magic.size() && std::memcmp(data.data(), magic.data(), magic.size()) != 0) {
    fail("it is not a scribesph checkpoint (wrong magic number)");
  }
  if (data.size() < prefix_bytes) fail(fmt::format("truncated ({} bytes, shorter than the header)", data.size()));
  const auto mark = load<std::uint32_t>(data.data() + 8);
  if (mark == 0x04030201u) {  // byte_order_mark with its bytes reversed
    fail("written on a machine of the other byte order; restart on a machine like the one that wrote it");
  }
  if (mark != byte_order_mark) fail("the header is corrupt (byte-order mark)");
  const auto version_length = load<std::uint32_t>(data.data() + 24);
  if (version_length > max_version_length) fail("the header is corrupt (version string length)");
  if (data.size() < prefix_bytes + version_length) fail("truncated inside the header");
  const std::uint32_t header_crc = crc32(crc32(0, data.data(), 28), data.data() + prefix_bytes, version_length);
  if (header_crc != load<std::uint32_t>(data.data() + 28)) fail("the header checksum does not match (corrupt file)");

  Checkpoint c;
  c.format_version = load<std::uint32_t>(data.data() + 12);
  c.program_version.assign(data.data() + prefix_bytes, version_length);
  if (c.format_version != checkpoint_format_version) {
    fail(fmt::format("format version {} (written by scribesph {}); this scribesph ({}) reads format version {}",
                     c.format_version, c.program_version, build::version, checkpoint_format_version));
  }
  const auto n = load<std::uint64_t>(data.data() + 16);

  const std::size_t payload_start = prefix_bytes + version_length;
  if (data.size() < payload_start + trailer_bytes ||
      std::memcmp(data.data() + data.size() - end_magic.size(), end_magic.data(), end_magic.size()) != 0) {
    fail(fmt::format("truncated ({} bytes and no end marker): the write did not finish", data.size()));
  }
  const char* trailer = data.data() + data.size() - trailer_bytes;
  const std::uint64_t payload_size = data.size() - payload_start - trailer_bytes;
  if (load<std::uint64_t>(trailer) != payload_size) {
    fail(fmt::format("the payload is {} bytes, the trailer says {} (truncated or corrupt)", payload_size,
                     load<std::uint64_t>(trailer)));
  }
  if (load<std::uint32_t>(trailer + 12) != 0) fail("the trailer is corrupt");
  const std::string_view payload(data.data() + payload_start, payload_size);
  if (crc32(0, payload.data(), payload.size()) != load<std::uint32_t>(trailer + 8)) {
    fail("the payload checksum does not match (corrupt file)");
  }

  Source s(payload, file);
  s.begin_block(tag_case, true);
  c.case_text = s.get_string();
  s.end_block();
  s.begin_block(tag_solver, true);
  get_solver(s, c.solver, n);
  s.end_block();
  s.begin_block(tag_particles, true);
  get_particles(s, c.particles, n);
  s.end_block();
  while (s.begin_block(tag_grain, false)) {
    contact::GrainContactState& grain = c.grains.emplace_back();
    get_grain(s, grain, n);
    s.end_block();
    if (s.begin_block(tag_released, false)) {
      if (s.get<std::uint64_t>() != 1) s.fail("block 'UNLD' holds something other than 1");
      grain.released = true;
      s.end_block();
    }
  }
  s.begin_block(tag_output, true);
  get_output(s, c.output);
  s.end_block();
  if (s.begin_block(tag_rows, false)) {
    get_table_rows(s, c.output.table_rows);
    s.end_block();
  }
  if (!s.at_end()) s.fail("unexpected data after the last block");
  return c;
}

}  // namespace scribesph::io
