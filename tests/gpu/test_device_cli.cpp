// `scribesph run --device`: the refusals (one line, exit 2, nothing written) and the GPU backend's
// code on the host executor (`--device gpu-on-host`) through the whole run: the same forces.csv,
// energy.csv, probes.csv and frames as the CPU solver, byte for byte.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gpu/device_solver.hpp"

namespace scribesph {
namespace {

namespace fs = std::filesystem;

class DeviceCli : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test and process: two builds' suites may run side by side.
    dir_ = fs::temp_directory_path() /
           ("scribesph-device-cli-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  int run(const std::string& args) {
    const std::string command =
        std::string(SCRIBESPH_BINARY) + " run " + args + " > '" + (dir_ / "log.txt").string() + "' 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string log() const {
    std::ifstream in(dir_ / "log.txt");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  static std::string read(const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // The largest fz_N (column 7) in forces.csv.
  static double max_fz(const std::string& forces) {
    std::istringstream in(forces);
    std::string row;
    std::getline(in, row);  // header
    double largest = 0.0;
    while (std::getline(in, row)) {
      std::size_t pos = 0;
      for (int column = 0; column < 6; ++column) pos = row.find(',', pos) + 1;
      largest = std::max(largest, std::stod(row.substr(pos)));
    }
    return largest;
  }
  fs::path dir_;
};

TEST_F(DeviceCli, GpuWithoutAUsableDeviceIsRefusedInOneLineAndWritesNothing) {
  if (gpu::cuda_backend_built() && gpu::cuda_device_problem().empty()) GTEST_SKIP() << "a GPU is present";
  const fs::path out = dir_ / "run";
  EXPECT_EQ(run("--device gpu --quiet --out '" + out.string() + "'"), 2);
  const std::string text = log();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  if (gpu::cuda_backend_built()) {
    // A CUDA build on a machine without a GPU: the CUDA error named.
    EXPECT_EQ(text.rfind("scribesph: error: --device gpu: no ", 0), 0u) << text;
    EXPECT_NE(text.find("CUDA"), std::string::npos) << text;
  } else {
    EXPECT_EQ(text.rfind("scribesph: error: --device gpu: this build has no CUDA backend (configure with nvcc on PATH", 0),
              0u)
        << text;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(DeviceCli, InfoEstimatesTheGpuMemoryAndTimeAtAStatedAssumedRate) {
  const std::string command =
      std::string(SCRIBESPH_BINARY) + " info --device gpu --no-sample > '" + (dir_ / "log.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << log();
  const std::string text = log();
  const std::size_t line = text.find("\ngpu ");
  ASSERT_NE(line, std::string::npos) << text;
  const std::string gpu = text.substr(line + 1, text.find('\n', line + 1) - line - 1);
  EXPECT_NE(gpu.find("device memory about"), std::string::npos) << gpu;
  EXPECT_NE(gpu.find("at an assumed 2e+08 particle-steps/s (issue 16's goal, not measured)"), std::string::npos) << gpu;
}

TEST_F(DeviceCli, UnknownDeviceIsABadCommandLine) {
  EXPECT_EQ(run("--device tpu --quiet --out '" + (dir_ / "run").string() + "'"), 2);
  EXPECT_NE(log().find("--device"), std::string::npos) << log();
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

TEST_F(DeviceCli, StlGrainIsRefusedOnTheDeviceNamingTheKey) {
  // An STL grain: a closed tetrahedron written here.
  const fs::path stl = dir_ / "grain.stl";
  {
    std::ofstream f(stl);
    f << "solid g\n";
    const double v[4][3] = {{0, 0, 0}, {10e-6, 0, 0}, {0, 10e-6, 0}, {0, 0, 10e-6}};
    const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (const auto& t : faces) {
      f << " facet normal 0 0 0\n  outer loop\n";
      for (int k : t) f << "   vertex " << v[k][0] << " " << v[k][1] << " " << v[k][2] << "\n";
      f << "  endloop\n endfacet\n";
    }
    f << "endsolid g\n";
  }
  const fs::path case_file = dir_ / "stl.toml";
  {
    std::ofstream f(case_file);
    f << "[run]\nend_time = \"1 ns\"\n[workpiece]\nsize = [\"8 um\", \"8 um\", \"4 um\"]\nspacing = \"1 um\"\n"
         "material = \"block\"\n[materials.block]\nmodel = \"elastic\"\ndensity = 3000\n"
         "youngs_modulus = \"200 GPa\"\npoisson_ratio = 0.25\n[tool]\nshape = \"stl\"\nfile = \"grain.stl\"\n"
         "depth_of_cut = \"1 um\"\nstart_gap = \"1 um\"\nspeed = \"20 m/s\"\n";
  }
  const fs::path out = dir_ / "run";
  std::string args = case_file.string();  // (built up: GCC 12 warns falsely on "'" + string)
  args.insert(0, 1, '\'');
  args += "' --device gpu-on-host --quiet --out '" + out.string() + "'";
  const int code = run(args);
  const std::string text = log();
  if (text.find("tool.shape: the GPU backend has no triangle-mesh contact") == std::string::npos) {
    // The case did not get as far as the device check: say why, so the test is mended, not skipped.
    FAIL() << "exit " << code << ": " << text;
  }
  EXPECT_EQ(code, 2);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(DeviceCli, GpuCodeOnTheHostGivesTheCpuOutputsOfTheDemoByteForByte) {
  // 1500 steps of the built-in demo (JH-2 matrix and fibres, failure as fluid, the tetra grain with
  // friction) with the grain 0.2 um from the block: about 1000 steps in contact, F_n up to ~0.4 N.
  // Then a checkpoint: the device's full copy back, continued on the CPU; and the CPU's checkpoint
  // continued on the device.
  const fs::path cpu = dir_ / "cpu", host = dir_ / "host";
  const std::string common = " --quiet --no-plot --threads 1 --stop-after-steps 1500 --set output.frame_interval=\"10 ns\""
                             " --set 'tool.start_gap=\"0.2 um\"'";
  EXPECT_EQ(run("--out '" + cpu.string() + "'" + common), 4) << log();
  EXPECT_EQ(run("--out '" + host.string() + "' --device gpu-on-host" + common), 4) << log();
  for (const char* f : {"forces.csv", "energy.csv", "probes.csv", "frames.pvd", "frames/frame_000015.vtu"}) {
    ASSERT_TRUE(fs::exists(cpu / f)) << f;
    EXPECT_TRUE(read(cpu / f) == read(host / f)) << f << " differs";
  }
  // The grain is in contact by then (fz_N of the last row, column 7, is not zero): the comparison
  // includes the contact. (Without contact the block stays at rest and every output is trivially
  // the same: 600 steps of the demo with its own 2 um gap are such a run.)
  EXPECT_GT(max_fz(read(cpu / "forces.csv")), 0.2);
  // A CPU checkpoint continued on the device, too.
  const fs::path cpu_to_host = dir_ / "cpu-to-host";
  fs::copy(cpu, cpu_to_host, fs::copy_options::recursive);
  EXPECT_EQ(run("--restart '" + cpu_to_host.string() + "' --device gpu-on-host --quiet --no-plot --threads 1 --stop-after-steps 1700"),
            4)
      << log();
  EXPECT_EQ(run("--restart '" + cpu.string() + "' --quiet --no-plot --threads 1 --stop-after-steps 1700"), 4) << log();
  EXPECT_EQ(run("--restart '" + host.string() + "' --quiet --no-plot --threads 1 --stop-after-steps 1700"), 4) << log();
  EXPECT_TRUE(read(cpu / "forces.csv") == read(host / "forces.csv"));
  EXPECT_TRUE(read(cpu / "energy.csv") == read(host / "energy.csv"));
  EXPECT_TRUE(read(cpu / "forces.csv") == read(cpu_to_host / "forces.csv"));
  EXPECT_TRUE(read(cpu / "probes.csv") == read(cpu_to_host / "probes.csv"));
}

TEST_F(DeviceCli, GpuCodeOnTheHostGivesTheCpuOutputsWithErosionAndOnAnIndentationPath) {
  // The demo's material eroded instead of kept as a fluid (particles leave the sums: eroded
  // energies in energy.csv, lists rebuilt without them), the grain pressed straight down (an
  // indentation path) instead of scribing, and the demo's block graded.
  const struct {
    const char* name;
    const char* sets;
    const char* steps;
  } variants[] = {
      {"erode", " --set 'tool.start_gap=\"0.2 um\"' --set 'solver.failure=\"erode\"'", "2500"},
      {"indent", " --set 'tool.direction=[0, 0, -1]' --set 'run.end_time=\"1 us\"'", "1500"},
      // A graded block (docs/grading.md): 4 um cubes beyond the fine box, too coarse for the fibres,
      // of the homogenised material; the grain's stiffness per particle.
      {"graded", " --set 'tool.start_gap=\"0.2 um\"' --set workpiece.grading.levels=2", "1500"},
  };
  for (const auto& v : variants) {
    const fs::path cpu = dir_ / (std::string(v.name) + "-cpu"), host = dir_ / (std::string(v.name) + "-host");
    const std::string common = std::string(" --quiet --no-plot --threads 1 --stop-after-steps ") + v.steps + v.sets;
    EXPECT_EQ(run("--out '" + cpu.string() + "'" + common), 4) << v.name << ": " << log();
    EXPECT_EQ(run("--out '" + host.string() + "' --device gpu-on-host" + common), 4) << v.name << ": " << log();
    for (const char* f : {"forces.csv", "energy.csv", "probes.csv"}) {
      EXPECT_TRUE(read(cpu / f) == read(host / f)) << v.name << ": " << f << " differs";
    }
    EXPECT_GT(max_fz(read(cpu / "forces.csv")), 0.1) << v.name << ": the grain never pressed: no test of the contact";
  }
}

}  // namespace
}  // namespace scribesph
