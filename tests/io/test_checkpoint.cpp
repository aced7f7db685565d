// Checkpoint files: every field comes back bit for bit; a file that is corrupt in any byte, cut short
// at any length, of another format version or byte order is refused with a message naming the file;
// a write that dies half way (a crash, a kill) leaves the previous checkpoint readable. Also the two
// checksums against their published check values.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/case_hash.hpp"
#include "io/checkpoint.hpp"

namespace {
namespace fs = std::filesystem;
using namespace scribesph;
using io::Checkpoint;
using io::OutputBookkeeping;

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / fmt::format("scribesph_ckpt_{}_{}", info->name(), ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    file_ = dir_ / "checkpoint.bin";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_, file_;
};

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_all(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Distinct random values in every field, so that a field written into another's place, or dropped,
// shows up.
struct State {
  sph::Particles particles;
  sph::SolverCheckpoint solver;
  contact::GrainContactState grain;
  OutputBookkeeping output;
  std::string case_text = "# resolved\n[run]\nend_time = 1e-07\n";
};

State random_state(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  auto vec = [&] { return Vec3{u(rng), u(rng), u(rng)}; };
  State s;
  sph::Particles& p = s.particles;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.position[i] = vec();
    p.velocity[i] = vec();
    p.acceleration[i] = vec();
    p.dissipative_acceleration[i] = vec();
    p.external_acceleration[i] = vec();
    p.mass[i] = u(rng);
    p.density[i] = u(rng);
    p.reference_density[i] = u(rng);
    p.material[i] = static_cast<std::uint16_t>(rng());
    material::PointState& st = p.state[i];
    st.deviatoric_stress = {u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
    st.pressure = u(rng);
    st.effective_plastic_strain = u(rng);
    st.damage = u(rng);
    st.bulking_pressure = u(rng);
    st.failed = (rng() & 1u) != 0;
    p.sound_speed[i] = u(rng);
    p.specific_internal_energy[i] = u(rng);
    p.external_work[i] = u(rng);
    p.id[i] = static_cast<std::uint32_t>(rng());
    p.flags[i] = static_cast<std::uint8_t>(rng());
    p.faces[i] = static_cast<std::uint8_t>(rng());
  }
  s.solver.time = u(rng);
  s.solver.steps = rng();
  s.solver.dt = u(rng);
  s.solver.first_dt = u(rng);
  s.solver.reaction_impulse = vec();
  s.solver.neighbour_builds = rng();
  for (std::size_t i = 0; i < n; ++i) {
    s.solver.neighbour_build_positions.push_back(vec());
    s.solver.neighbour_build_active.push_back(static_cast<std::uint8_t>(rng() & 1u));
    s.grain.tangential_history.push_back(vec());
    s.grain.particle_force.push_back(vec());
  }
  s.grain.contact_work = u(rng);
  s.grain.force_on_grain = vec();
  s.grain.last_time = u(rng);
  s.grain.contacts = rng();
  s.grain.max_penetration = u(rng);
  s.grain.spring_energy = u(rng);
  s.grain.peak_penetration = u(rng);
  OutputBookkeeping& o = s.output;
  o.frames_written = rng();
  o.last_frame_time = u(rng);
  o.next_frame_time = u(rng);
  o.next_sample_time = u(rng);
  o.force_rows = rng();
  o.energy_rows = rng();
  o.probe_rows = rng();
  o.next_checkpoint_time = u(rng);
  o.peak_fn = u(rng);
  o.peak_ft = u(rng);
  o.sum_fn = u(rng);
  o.sum_ft = u(rng);
  o.force_samples = rng();
  o.wall_seconds = u(rng);
  return s;
}

void write(const fs::path& file, const State& s, bool with_grain = true) {
  std::vector<const scribesph::contact::GrainContactState*> grains;
  if (with_grain) grains.push_back(&s.grain);
  io::write_checkpoint(file, s.case_text, s.particles, s.solver, grains, s.output);
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

bool same_state(const material::PointState& a, const material::PointState& b) {
  return a.deviatoric_stress == b.deviatoric_stress && a.pressure == b.pressure &&
         a.effective_plastic_strain == b.effective_plastic_strain && a.damage == b.damage &&
         a.bulking_pressure == b.bulking_pressure && a.failed == b.failed;
}

// The message names the file and says why (a fragment of the reason).
void expect_refused(const fs::path& file, const std::string& reason) {
  try {
    (void)io::read_checkpoint(file);
    ADD_FAILURE() << file << " was accepted; expected refusal: " << reason;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(Checksums, PublishedCheckValues) {
  // CRC-32/ISO-HDLC check value for "123456789" (the catalogue's "check" entry).
  EXPECT_EQ(io::crc32(0, "123456789", 9), 0xCBF43926u);
  EXPECT_EQ(io::crc32(0, "", 0), 0u);
  // Continuation over pieces equals the whole.
  EXPECT_EQ(io::crc32(io::crc32(0, "1234", 4), "56789", 5), 0xCBF43926u);
  // FNV-1a 64 test vectors (Fowler, Noll, Vo).
  EXPECT_EQ(io::fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(io::fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(io::fnv1a64("foobar"), 0x85944171f73967e8ull);
  EXPECT_EQ(io::case_hash("a"), "fnv1a64:af63dc4c8601ec8c");
  EXPECT_NE(io::case_hash("[run]\nend_time = 1e-07\n"), io::case_hash("[run]\nend_time = 2e-07\n"));
}

TEST_F(CheckpointTest, RoundTripKeepsEveryFieldBitForBit) {
  const State s = random_state(37, 1);
  write(file_, s);
  const Checkpoint c = io::read_checkpoint(file_);
  EXPECT_EQ(c.format_version, io::checkpoint_format_version);
  EXPECT_FALSE(c.program_version.empty());
  EXPECT_EQ(c.case_text, s.case_text);
  const sph::Particles &a = s.particles, &b = c.particles;
  ASSERT_EQ(b.size(), a.size());
  EXPECT_TRUE(same_bits(a.position, b.position));
  EXPECT_TRUE(same_bits(a.velocity, b.velocity));
  EXPECT_TRUE(same_bits(a.acceleration, b.acceleration));
  EXPECT_TRUE(same_bits(a.dissipative_acceleration, b.dissipative_acceleration));
  EXPECT_TRUE(same_bits(a.external_acceleration, b.external_acceleration));
  EXPECT_TRUE(same_bits(a.mass, b.mass));
  EXPECT_TRUE(same_bits(a.density, b.density));
  EXPECT_TRUE(same_bits(a.reference_density, b.reference_density));
  EXPECT_TRUE(same_bits(a.material, b.material));
  ASSERT_EQ(b.state.size(), a.state.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_state(a.state[i], b.state[i])) << i;
  EXPECT_TRUE(same_bits(a.sound_speed, b.sound_speed));
  EXPECT_TRUE(same_bits(a.specific_internal_energy, b.specific_internal_energy));
  EXPECT_TRUE(same_bits(a.external_work, b.external_work));
  EXPECT_TRUE(same_bits(a.id, b.id));
  EXPECT_TRUE(same_bits(a.flags, b.flags));
  EXPECT_TRUE(same_bits(a.faces, b.faces));
  EXPECT_EQ(c.solver, s.solver);
  ASSERT_TRUE(!c.grains.empty());
  EXPECT_TRUE(same_bits(c.grains.front().tangential_history, s.grain.tangential_history));
  EXPECT_EQ(c.grains.front().contact_work, s.grain.contact_work);
  EXPECT_EQ(c.grains.front().force_on_grain, s.grain.force_on_grain);
  EXPECT_EQ(c.grains.front().last_time, s.grain.last_time);
  EXPECT_TRUE(same_bits(c.grains.front().particle_force, s.grain.particle_force));
  EXPECT_EQ(c.grains.front().contacts, s.grain.contacts);
  EXPECT_EQ(c.grains.front().max_penetration, s.grain.max_penetration);
  EXPECT_EQ(c.grains.front().spring_energy, s.grain.spring_energy);
  EXPECT_EQ(c.grains.front().peak_penetration, s.grain.peak_penetration);
  EXPECT_EQ(c.output, s.output);
  // Special values survive too (a checkpoint is raw bits, not text).
  State t = random_state(2, 2);
  t.particles.velocity[0] = {-0.0, 1e-310, std::numeric_limits<double>::infinity()};
  write(file_, t, false);
  const Checkpoint d = io::read_checkpoint(file_);
  EXPECT_TRUE(same_bits(d.particles.velocity, t.particles.velocity));
  EXPECT_FALSE(!d.grains.empty());
}

TEST_F(CheckpointTest, EmptyModelRoundTrips) {
  const State s = random_state(0, 3);
  write(file_, s);
  const Checkpoint c = io::read_checkpoint(file_);
  EXPECT_EQ(c.particles.size(), 0u);
  EXPECT_EQ(c.output, s.output);
}

// The rows of tables beyond the fixed fields (block "ROWS", after "OUTP", only when there are any):
// back as written, with or without a grain; a table counted twice is refused.
TEST_F(CheckpointTest, TableRowsRoundTripInTheirOptionalBlock) {
  State s = random_state(5, 4);
  s.output.table_rows = {{"mass_check.csv", 12}, {"x.csv", 0}};
  write(file_, s);
  EXPECT_EQ(io::read_checkpoint(file_).output, s.output);
  write(file_, s, false);
  EXPECT_EQ(io::read_checkpoint(file_).output.table_rows, s.output.table_rows);
  s.output.table_rows.push_back({"x.csv", 3});
  write(file_, s);
  expect_refused(file_, "counts the table 'x.csv' twice");
}

// The unloading grain's latch (block "UNLD", after "GRAN", only once it is set): back as written;
// a checkpoint without it is the same bytes as one written before the latch existed.
TEST_F(CheckpointTest, ReleasedGrainRoundTripsInItsOptionalBlock) {
  State s = random_state(5, 6);
  write(file_, s);
  const auto size_without = fs::file_size(file_);
  EXPECT_FALSE(io::read_checkpoint(file_).grains.front().released);
  s.grain.released = true;
  write(file_, s);
  EXPECT_GT(fs::file_size(file_), size_without);
  const Checkpoint c = io::read_checkpoint(file_);
  EXPECT_TRUE(c.grains.front().released);
  EXPECT_EQ(c.grains.front().contact_work, s.grain.contact_work);
  EXPECT_EQ(c.output, s.output);
}

TEST_F(CheckpointTest, AnyCorruptByteIsRefused) {
  write(file_, random_state(3, 4));
  const std::string good = read_all(file_);
  const fs::path bad = dir_ / "bad.bin";
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (const unsigned char flip : {0x01, 0x10, 0x80, 0xFF}) {
      std::string b = good;
      b[i] = static_cast<char>(b[i] ^ flip);
      EXPECT_THROW((void)io::parse_checkpoint(b, bad), InputError) << "byte " << i << " of " << good.size();
    }
  }
  // The reason, for a byte in the middle of the particle data.
  std::string b = good;
  b[good.size() / 2] = static_cast<char>(b[good.size() / 2] ^ 0x01);
  write_all(bad, b);
  expect_refused(bad, "checksum does not match");
  b = good;
  b[0] = 'X';
  write_all(bad, b);
  expect_refused(bad, "wrong magic");
}

TEST_F(CheckpointTest, AnyTruncationIsRefused) {
  write(file_, random_state(3, 5));
  const std::string good = read_all(file_);
  const fs::path cut = dir_ / "cut.bin";
  for (std::size_t n = 0; n < good.size(); ++n) {
    EXPECT_THROW((void)io::parse_checkpoint(good.substr(0, n), cut), InputError) << n << " of " << good.size();
  }
  write_all(cut, good.substr(0, good.size() - 100));
  expect_refused(cut, "truncated");
  write_all(cut, good + "x");  // something appended is not a checkpoint either
  EXPECT_THROW((void)io::read_checkpoint(cut), InputError);
}

TEST_F(CheckpointTest, OtherFormatVersionOrByteOrderIsRefused) {
  write(file_, random_state(3, 6));
  std::string b = read_all(file_);
  // A well-formed file of the next format version: the header checksum is recomputed, so only the version
  // can be the reason.
  const std::uint32_t other = io::checkpoint_format_version + 1;
  std::memcpy(b.data() + 12, &other, 4);
  std::uint32_t length;
  std::memcpy(&length, b.data() + 24, 4);
  const std::uint32_t crc = io::crc32(io::crc32(0, b.data(), 28), b.data() + 32, length);
  std::memcpy(b.data() + 28, &crc, 4);
  write_all(file_, b);
  expect_refused(file_, fmt::format("format version {}", other));
  expect_refused(file_, fmt::format("reads format version {}", io::checkpoint_format_version));

  const std::uint32_t swapped = 0x04030201u;
  std::memcpy(b.data() + 8, &swapped, 4);
  write_all(file_, b);
  expect_refused(file_, "other byte order");
}

TEST_F(CheckpointTest, MissingFileIsRefusedByName) {
  try {
    (void)io::read_checkpoint(dir_ / "none.bin");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none.bin"), std::string::npos);
  }
}

// A crash in the middle of a write (simulated in a child that writes half the bytes through the
// real AtomicFile and dies without committing) leaves the previous checkpoint readable and equal to
// what it was; the torn temporary is itself refused; the next write replaces it.
TEST_F(CheckpointTest, CrashDuringWriteLeavesPreviousCheckpoint) {
  const State a = random_state(50, 7);
  write(file_, a);
  const State b = random_state(50, 8);
  write(dir_ / "b.bin", b);
  const std::string b_bytes = read_all(dir_ / "b.bin");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    io::AtomicFile f(file_);
    f.write(b_bytes.data(), b_bytes.size() / 2);
    f.write(std::string(2 << 20, 'x'));  // past the buffer: the bytes reach the temporary file
    ::_exit(0);                          // dies: no commit, no destructor
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(fs::exists(io::temporary_path(file_)));
  const Checkpoint c = io::read_checkpoint(file_);
  EXPECT_TRUE(same_bits(c.particles.position, a.particles.position));
  EXPECT_EQ(c.output, a.output);
  EXPECT_THROW((void)io::read_checkpoint(io::temporary_path(file_)), InputError);
  write(file_, b);
  EXPECT_TRUE(same_bits(io::read_checkpoint(file_).particles.position, b.particles.position));
}

// A child rewrites the checkpoint in a loop and is killed with SIGKILL at some moment during a write:
// whatever the moment, the file is a complete checkpoint, the first one or one of the child's.
TEST_F(CheckpointTest, KillDuringWriteLeavesACompleteCheckpoint) {
  const State a = random_state(20000, 9);
  write(file_, a);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    State b = random_state(20000, 10);
    for (std::uint64_t k = 0;; ++k) {
      b.output.frames_written = k;
      write(file_, b);
    }
  }
  // Wait until a write is under way, then a little more, so that the kill lands mid-write.
  const fs::path tmp = io::temporary_path(file_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!fs::exists(tmp) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  ::kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  const Checkpoint c = io::read_checkpoint(file_);
  const bool is_first = same_bits(c.particles.position, a.particles.position);
  const bool is_childs = same_bits(c.particles.position, random_state(20000, 10).particles.position);
  EXPECT_TRUE(is_first || is_childs);
  if (is_first) {
    EXPECT_EQ(c.output, a.output);
  }
}

}  // namespace
