// Frames, collections and whole-file outputs: the VTU header says what ParaView needs, the appended
// blocks have the sizes the header promises, an independent reader (meshio, through
// scripts/vtu_fields.py) reads back exactly what was written, and a failed write names the path and
// leaves neither a torn file nor a temporary behind.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/vec3.hpp"
#include "io/atomic_file.hpp"
#include "io/json_writer.hpp"
#include "io/pvd_writer.hpp"
#include "io/vtu_writer.hpp"

namespace {
namespace fs = std::filesystem;
using scribesph::RunError;
using scribesph::Vec3;
using namespace scribesph::io;

// A fresh folder per test, removed afterwards.
class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           fmt::format("scribesph_io_{}_{}_{}", info->test_suite_name(), info->name(), ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool has_temporaries(const fs::path& dir) {
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().extension() == ".tmp") return true;
  }
  return false;
}

// The test pattern scripts/vtu_fields.py --pattern checks: component c of a field with n components
// at point id is (id*n + c) * 0.5 (Float64), id*n + c (Int32), (id*n + c) mod 256 (UInt8).
struct PatternFrame {
  explicit PatternFrame(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      const double b = 3.0 * static_cast<double>(i);
      positions.push_back({b * 0.5, (b + 1) * 0.5, (b + 2) * 0.5});
      velocity.push_back(positions.back());
      pressure.push_back(static_cast<double>(i) * 0.5);
      for (int c = 0; c < 6; ++c) stress.push_back(static_cast<double>(6 * i + c) * 0.5);
      id.push_back(static_cast<std::int32_t>(i));
      material.push_back(static_cast<std::uint8_t>(i % 256));
      failed.push_back(i % 3 == 1 ? 1 : 0);
    }
  }
  VtuFrame frame() const {
    VtuFrame frame(positions);
    frame.add_scalar("id", id)
        .add_scalar("pressure", pressure)
        .add_vector("velocity", velocity)
        .add_components("stress", stress, 6)
        .add_scalar("material", material);
    return frame;
  }
  std::vector<Vec3> positions, velocity;
  std::vector<double> pressure, stress;
  std::vector<std::int32_t> id;
  std::vector<std::uint8_t> material, failed;
};

// One DataArray of the header: attributes by name.
using Attributes = std::map<std::string, std::string>;

std::vector<Attributes> data_arrays(const std::string& header) {
  std::vector<Attributes> arrays;
  const std::regex tag(R"(<DataArray([^>]*)/>)");
  const std::regex attribute(R"re((\w+)="([^"]*)")re");
  for (auto t = std::sregex_iterator(header.begin(), header.end(), tag); t != std::sregex_iterator(); ++t) {
    Attributes a;
    const std::string body = (*t)[1];
    for (auto m = std::sregex_iterator(body.begin(), body.end(), attribute); m != std::sregex_iterator();
         ++m) {
      a[(*m)[1]] = (*m)[2];
    }
    arrays.push_back(a);
  }
  return arrays;
}

std::size_t type_size(const std::string& type) {
  if (type == "Float64" || type == "Int64") return 8;
  if (type == "Int32") return 4;
  if (type == "UInt8") return 1;
  ADD_FAILURE() << "unexpected type " << type;
  return 0;
}

// The frame split at the start of its raw data: header text (up to and including the '_') and the
// data bytes up to the closing "\n  </AppendedData>".
struct SplitFrame {
  std::string header;
  std::string data;
};

SplitFrame split(const std::string& file) {
  const std::size_t marker = file.find("<AppendedData encoding=\"raw\">");
  EXPECT_NE(marker, std::string::npos);
  const std::size_t start = file.find('_', marker) + 1;
  const std::string closing = "\n  </AppendedData>\n</VTKFile>\n";
  EXPECT_EQ(file.substr(file.size() - closing.size()), closing);
  return {file.substr(0, start), file.substr(start, file.size() - closing.size() - start)};
}

// Each block's size header equals points * components * value size, and the blocks follow each
// other without gaps exactly as the offsets say. Returns the arrays' data by name.
std::map<std::string, std::string> check_blocks(const fs::path& path, std::size_t points) {
  const SplitFrame frame = split(read_all(path));
  std::map<std::string, std::string> blocks;
  std::uint64_t expected_offset = 0;
  for (const Attributes& a : data_arrays(frame.header)) {
    EXPECT_EQ(a.at("format"), "appended");
    EXPECT_EQ(std::stoull(a.at("offset")), expected_offset) << a.at("Name");
    const std::uint64_t bytes = points * std::stoul(a.at("NumberOfComponents")) * type_size(a.at("type"));
    std::uint64_t header_bytes = 0;
    std::memcpy(&header_bytes, frame.data.data() + expected_offset, sizeof header_bytes);
    EXPECT_EQ(header_bytes, bytes) << a.at("Name");
    blocks[a.at("Name")] = frame.data.substr(expected_offset + 8, bytes);
    expected_offset += 8 + bytes;
  }
  EXPECT_EQ(expected_offset, frame.data.size());
  return blocks;
}

template <class T>
std::vector<T> values(const std::string& block) {
  std::vector<T> v(block.size() / sizeof(T));
  std::memcpy(v.data(), block.data(), block.size());
  return v;
}

int run_vtu_fields(const std::string& arguments) {
  const std::string command =
      fmt::format("{} {}/scripts/vtu_fields.py {}", SCRIBESPH_PYTHON, SCRIBESPH_SOURCE_DIR, arguments);
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST_F(IoTest, VtuHeaderHasTheKeyAttributes) {
  const PatternFrame pattern(5);
  pattern.frame().set_time(1.5e-6).write(dir_ / "f.vtu");
  const std::string header = split(read_all(dir_ / "f.vtu")).header;

  EXPECT_EQ(header.rfind("<?xml version=\"1.0\"?>\n", 0), 0u);
  EXPECT_NE(header.find("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                        "header_type=\"UInt64\">"),
            std::string::npos);
  EXPECT_NE(header.find("<Piece NumberOfPoints=\"5\" NumberOfCells=\"5\">"), std::string::npos);
  EXPECT_NE(header.find("Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">1.5e-06<"),
            std::string::npos);
  const std::vector<Attributes> arrays = data_arrays(header);
  std::vector<std::string> names;
  for (const auto& a : arrays) names.push_back(a.at("Name"));
  EXPECT_EQ(names, (std::vector<std::string>{"id", "pressure", "velocity", "stress", "material", "Points",
                                             "connectivity", "offsets", "types"}));
  EXPECT_EQ(arrays[0].at("type"), "Int32");
  EXPECT_EQ(arrays[2].at("NumberOfComponents"), "3");
  EXPECT_EQ(arrays[3].at("NumberOfComponents"), "6");
  EXPECT_EQ(arrays[4].at("type"), "UInt8");
  EXPECT_EQ(arrays[5].at("type"), "Float64");
  EXPECT_FALSE(has_temporaries(dir_));
}

TEST_F(IoTest, VtuBlocksHaveTheSizesTheHeaderPromises) {
  const PatternFrame pattern(7);
  pattern.frame().write(dir_ / "f.vtu");
  const auto blocks = check_blocks(dir_ / "f.vtu", 7);
  EXPECT_EQ(values<double>(blocks.at("pressure")), pattern.pressure);
  EXPECT_EQ(values<double>(blocks.at("stress")), pattern.stress);
  EXPECT_EQ(values<std::uint8_t>(blocks.at("types")), std::vector<std::uint8_t>(7, 1));  // VTK_VERTEX
  EXPECT_EQ(values<std::int64_t>(blocks.at("offsets")), (std::vector<std::int64_t>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(values<std::int64_t>(blocks.at("connectivity")),
            (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6}));
}

TEST_F(IoTest, VtuSubsetWritesOnlyTheKeptPoints) {
  const PatternFrame pattern(10);
  pattern.frame().exclude_flagged(pattern.failed).write(dir_ / "f.vtu");
  const auto blocks = check_blocks(dir_ / "f.vtu", 7);  // points 1, 4, 7 are flagged
  EXPECT_EQ(values<std::int32_t>(blocks.at("id")), (std::vector<std::int32_t>{0, 2, 3, 5, 6, 8, 9}));

  pattern.frame().select({9, 0}).write(dir_ / "g.vtu");
  const auto selected = check_blocks(dir_ / "g.vtu", 2);
  EXPECT_EQ(values<double>(selected.at("pressure")), (std::vector<double>{4.5, 0.0}));
}

TEST_F(IoTest, VtuWithoutPointsIsStillAFrame) {
  VtuFrame(std::span<const Vec3>{}).add_scalar("p", std::span<const double>{}).write(dir_ / "f.vtu");
  check_blocks(dir_ / "f.vtu", 0);
}

TEST_F(IoTest, MeshioReadsBackExactlyWhatWasWritten) {
  const PatternFrame pattern(1000);
  const fs::path all = dir_ / "all.vtu";
  pattern.frame().set_time(0.25).write(all);
  EXPECT_EQ(run_vtu_fields(fmt::format("--check '{}' --points 1000 --fields id,pressure,velocity,stress,"
                                       "material --time 0.25 --pattern",
                                       all.string())),
            0);

  const fs::path subset = dir_ / "subset.vtu";
  pattern.frame().exclude_flagged(pattern.failed).write(subset);
  EXPECT_EQ(run_vtu_fields(fmt::format("--check '{}' --points 667 --pattern", subset.string())), 0);

  // The check is not vacuous: a wrong expectation or one wrong value fails it.
  EXPECT_NE(run_vtu_fields(fmt::format("--check '{}' --points 999 2>/dev/null", all.string())), 0);
  PatternFrame tampered(1000);
  tampered.stress[6 * 500 + 4] = std::nextafter(tampered.stress[6 * 500 + 4], 1e300);
  const fs::path wrong = dir_ / "wrong.vtu";
  tampered.frame().write(wrong);
  EXPECT_NE(run_vtu_fields(fmt::format("--check '{}' --pattern 2>/dev/null", wrong.string())), 0);
  if (std::getenv("SCRIBESPH_KEEP_TEST_FRAME")) fs::copy_file(all, std::getenv("SCRIBESPH_KEEP_TEST_FRAME"));
}

TEST_F(IoTest, MisuseIsAProgrammingError) {
  const PatternFrame pattern(4);
  const std::vector<double> short_array(3);
  EXPECT_THROW(VtuFrame(pattern.positions).add_scalar("p", short_array), std::invalid_argument);
  EXPECT_THROW(pattern.frame().add_scalar("pressure", pattern.pressure), std::invalid_argument);
  EXPECT_THROW(pattern.frame().add_components("s", pattern.stress, 0), std::invalid_argument);
  EXPECT_THROW(pattern.frame().add_scalar("", pattern.pressure), std::invalid_argument);
  EXPECT_THROW(pattern.frame().select({4}), std::invalid_argument);
}

TEST_F(IoTest, WriteIntoAMissingOrNonDirectoryThrowsRunErrorNamingThePath) {
  const PatternFrame pattern(3);
  const fs::path missing = dir_ / "no_such_folder" / "f.vtu";
  try {
    pattern.frame().write(missing);
    FAIL() << "no exception";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
  // A regular file where the folder should be: refused even for root, who ignores permissions.
  std::ofstream(dir_ / "plain_file") << "x";
  EXPECT_THROW(pattern.frame().write(dir_ / "plain_file" / "f.vtu"), RunError);
  EXPECT_THROW(write_json(dir_ / "plain_file" / "s.json", nlohmann::json::object()), RunError);
  EXPECT_THROW(PvdWriter(dir_ / "plain_file" / "c.pvd"), RunError);
}

// A full disk in the middle of a frame, simulated by a file-size limit (write(2) fails with EFBIG
// once SIGXFSZ is ignored): the error names the file, the previous frame stays, no temporary is left.
TEST_F(IoTest, FailedWriteKeepsThePreviousFileAndLeavesNoTemporary) {
  const fs::path path = dir_ / "f.vtu";
  PatternFrame(10).frame().write(path);
  const std::string before = read_all(path);

  const PatternFrame big(200000);  // about 20 MB
  rlimit old_limit{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old_limit;
  small.rlim_cur = 1 << 20;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    big.frame().write(path);
  } catch (const RunError& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);

  EXPECT_NE(message.find(temporary_path(path).string()), std::string::npos) << message;
  EXPECT_EQ(read_all(path), before);
  EXPECT_FALSE(has_temporaries(dir_));
}

TEST_F(IoTest, AtomicFileAbandonedBeforeCommitLeavesNothing) {
  {
    AtomicFile file(dir_ / "x.txt");
    file.write("half");
    EXPECT_TRUE(fs::exists(dir_ / "x.txt.tmp"));
  }
  EXPECT_FALSE(fs::exists(dir_ / "x.txt"));
  EXPECT_FALSE(has_temporaries(dir_));
  write_file_atomically(dir_ / "x.txt", "whole");
  EXPECT_EQ(read_all(dir_ / "x.txt"), "whole");
  EXPECT_FALSE(has_temporaries(dir_));
}

TEST_F(IoTest, PvdListsFramesRelativeToItsFolderAndResumes) {
  fs::create_directories(dir_ / "frames");
  {
    PvdWriter pvd(dir_ / "frames.pvd");
    EXPECT_NE(read_all(dir_ / "frames.pvd").find("<Collection>\n  </Collection>"), std::string::npos);
    for (std::size_t i = 0; i < 3; ++i) {
      const fs::path frame = dir_ / "frames" / frame_file_name(i);
      PatternFrame(2).frame().write(frame);
      pvd.add(static_cast<double>(i) * 0.1e-6, frame);
    }
  }
  const std::string text = read_all(dir_ / "frames.pvd");
  EXPECT_NE(text.find("<VTKFile type=\"Collection\""), std::string::npos);
  EXPECT_NE(text.find("<DataSet timestep=\"1e-07\" group=\"\" part=\"0\" file=\"frames/frame_000001.vtu\"/>"),
            std::string::npos)
      << text;
  EXPECT_FALSE(has_temporaries(dir_));

  // Restart from a checkpoint at t = 0.1 us: the frame at 0.2 us is forgotten.
  PvdWriter resumed = PvdWriter::resume(dir_ / "frames.pvd", 1e-7);
  ASSERT_EQ(resumed.entries().size(), 2u);
  EXPECT_EQ(resumed.entries()[1].time_s, 1e-7);
  EXPECT_EQ(resumed.entries()[1].file, "frames/frame_000001.vtu");
  EXPECT_EQ(read_all(dir_ / "frames.pvd").find("frame_000002"), std::string::npos);
  resumed.add(0.15e-6, dir_ / "frames" / "a&b.vtu");
  EXPECT_NE(read_all(dir_ / "frames.pvd").find("file=\"frames/a&amp;b.vtu\""), std::string::npos);
  EXPECT_EQ(PvdWriter::resume(dir_ / "frames.pvd", 1.0).entries().back().file, "frames/a&b.vtu");
  EXPECT_EQ(frame_file_name(12), "frame_000012.vtu");
}

TEST_F(IoTest, JsonIsWrittenWholeAndReadsBack) {
  const nlohmann::json summary = {{"peak_fn_N", 0.1 + 0.2}, {"particles", 970000}, {"bad", std::nan("")}};
  write_json(dir_ / "summary.json", summary);
  const nlohmann::json back = nlohmann::json::parse(read_all(dir_ / "summary.json"));
  EXPECT_EQ(back.at("peak_fn_N").get<double>(), 0.1 + 0.2);  // bit for bit
  EXPECT_EQ(back.at("particles").get<int>(), 970000);
  EXPECT_TRUE(back.at("bad").is_null());
  EXPECT_FALSE(has_temporaries(dir_));
}

}  // namespace
