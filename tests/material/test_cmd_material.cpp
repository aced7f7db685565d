// `scribesph material` end to end: runs the built binary, reads its CSV back and checks the header,
// row 0, and the final state against closed forms (elastic, hydrostatic) and against an
// independent replay of the SPEC's JH-2 algorithm written below from the SPEC's text alone (it
// shares no code with src/material/jh2.*). Bad arguments must exit with 2 and write nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;

const char* const kHeader =
    "step,time_s,strain,density_kg_m3,mu,pressure_Pa,mises_Pa,stress_xx_Pa,stress_yy_Pa,stress_zz_Pa,"
    "stress_xy_Pa,stress_yz_Pa,stress_xz_Pa,eff_plastic_strain,damage,bulking_pressure_Pa,strength_Pa,failed";

struct Csv {
  std::string header;
  std::vector<std::string> columns;
  std::vector<std::map<std::string, double>> rows;
};

Csv read_csv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::getline(in, csv.header);
  std::stringstream h(csv.header);
  for (std::string c; std::getline(h, c, ',');) csv.columns.push_back(c);
  for (std::string line; std::getline(in, line);) {
    std::stringstream l(line);
    std::map<std::string, double> row;
    std::size_t i = 0;
    for (std::string v; std::getline(l, v, ',') && i < csv.columns.size(); ++i)
      row[csv.columns[i]] = std::strtod(v.c_str(), nullptr);
    csv.rows.push_back(row);
  }
  return csv;
}

class MaterialCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("scribesph_cmd_material_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `scribesph material ARGS --out dir/NAME`, returns the exit code.
  int run(const std::string& args, const std::string& name = "out.csv") {
    const std::string command = std::string(SCRIBESPH_BINARY) + " material " + args + " --out '" +
                                (dir_ / name).string() + "' > '" + (dir_ / "log.txt").string() + "' 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string log() const {
    std::ifstream in(dir_ / "log.txt");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // Everything in the folder except the log: what the command left behind.
  std::vector<std::string> written() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename() != "log.txt") names.push_back(e.path().filename().string());
    return names;
  }

  fs::path dir_;
};

// --- an independent replay of the SPEC's 11 steps (scalar code, straight from the text) ---
struct Jh2 {
  double A = 0.96, B = 0.35, C = 0.09, M = 1, N = 0.65, EPSI = 1, SFMAX = 0.132, BETA = 1, D1 = 0.48,
         D2 = 0.48;
  double HEL = 11.7e9, PHEL = 7e9, K1 = 220e9, K2 = 361e9, K3 = 0, FS = 0.2, rho0 = 3163, G = 170e9,
         T = 0.75e9;
};
struct Point {
  double s[6] = {0, 0, 0, 0, 0, 0};  // xx yy zz xy yz xz
  double P = 0, ep = 0, D = 0, dP = 0;
  bool failed = false;
  double strength = 0;
};

void replay_step(const Jh2& m, Point& p, const double d[6], double dt, double rho) {
  const double shel = 1.5 * (m.HEL - m.PHEL), ts = m.T / m.PHEL;
  const double mu = rho / m.rho0 - 1;
  const double ptr =
      mu > 0 ? m.K1 * mu + m.K2 * mu * mu + m.K3 * mu * mu * mu + p.dP : m.K1 * mu + p.dP;  // 1
  if (p.failed || (m.FS < 0 && ptr / m.PHEL + ts < 0)) {                                    // 2
    p.failed = true;
    for (double& c : p.s) c = 0;
    p.P = std::max(ptr, 0.0);
    p.strength = 0;
    return;
  }
  const double P = std::max(ptr, -m.T * (1 - p.D));  // 3
  const double tr = d[0] + d[1] + d[2];
  const double e[6] = {d[0] - tr / 3, d[1] - tr / 3, d[2] - tr / 3, d[3], d[4], d[5]};
  double s[6];
  for (int i = 0; i < 6; ++i) s[i] = p.s[i] + dt * 2 * m.G * e[i];  // 4 (zero spin)
  const double ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + 2 * (e[3] * e[3] + e[4] * e[4] + e[5] * e[5]);
  const double rate = std::sqrt(2.0 / 3.0 * ee);
  const double R = rate > m.EPSI ? 1 + m.C * std::log(rate / m.EPSI) : 1;  // 5
  const double ps = P / m.PHEL;
  const double si = ps + ts > 0 ? m.A * std::pow(ps + ts, m.N) * R : 0;
  const double sf = ps > 0 ? std::min(m.B * std::pow(ps, m.M) * R, m.SFMAX) : 0;
  const double sy = shel * ((1 - p.D) * si + p.D * sf);  // 6
  const double ss = s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + 2 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]);
  const double str = std::sqrt(1.5 * ss);
  double dep = 0;
  if (str > sy) {  // 7
    for (double& c : s) c *= sy / str;
    dep = (str - sy) / (3 * m.G);
  }
  double Dn = p.D;  // 8
  if (dep > 0) Dn = ps + ts <= 0 ? 1.0 : std::min(1.0, p.D + dep / (m.D1 * std::pow(ps + ts, m.D2)));
  if (Dn > p.D && mu > 0) {  // 9
    const double sy2 = shel * ((1 - Dn) * si + Dn * sf);
    const double dU = (sy * sy - sy2 * sy2) / (6 * m.G);
    p.dP = -m.K1 * mu + std::sqrt((m.K1 * mu + p.dP) * (m.K1 * mu + p.dP) + 2 * m.BETA * m.K1 * dU);
  }
  p.ep += dep;
  p.D = Dn;
  p.strength = sy;
  if (m.FS > 0 && p.ep > m.FS) {  // 10
    p.failed = true;
    for (double& c : p.s) c = 0;
    p.P = std::max(ptr, 0.0);
    return;
  }
  std::copy(s, s + 6, p.s);
  p.P = P;
}

Point replay(const Jh2& m, const double d[6], double end_time, int steps) {
  Point p;
  const double dt = end_time / steps, tr = d[0] + d[1] + d[2];
  for (int n = 1; n <= steps; ++n) replay_step(m, p, d, dt, m.rho0 * std::exp(-tr * n * dt));
  return p;
}

void expect_close(double got, double want, const char* what) {
  EXPECT_NEAR(got, want, 1e-12 * std::abs(want) + 1e-3) << what;
}

void expect_row_matches(const std::map<std::string, double>& row, const Point& p) {
  expect_close(row.at("pressure_Pa"), p.P, "pressure");
  expect_close(row.at("stress_xx_Pa"), p.s[0] - p.P, "stress_xx");
  expect_close(row.at("stress_yy_Pa"), p.s[1] - p.P, "stress_yy");
  expect_close(row.at("stress_zz_Pa"), p.s[2] - p.P, "stress_zz");
  expect_close(row.at("stress_xy_Pa"), p.s[3], "stress_xy");
  expect_close(row.at("stress_yz_Pa"), p.s[4], "stress_yz");
  expect_close(row.at("stress_xz_Pa"), p.s[5], "stress_xz");
  EXPECT_NEAR(row.at("eff_plastic_strain"), p.ep, 1e-12 * p.ep + 1e-15);
  EXPECT_NEAR(row.at("damage"), p.D, 1e-12);
  expect_close(row.at("bulking_pressure_Pa"), p.dP, "bulking");
  expect_close(row.at("strength_Pa"), p.strength, "strength");
  EXPECT_EQ(row.at("failed"), p.failed ? 1.0 : 0.0);
}

TEST_F(MaterialCommand, Jh2UniaxialStrainMatchesTheReplay) {
  // -15 % at 1e3/s in 400 steps: yields, damages and bulks, short of FS = 0.2.
  ASSERT_EQ(
      run("--model jh2 --preset sic_matrix --path uniaxial_strain --strain -0.15 --rate 1e3 --steps 400"), 0)
      << log();
  const Csv csv = read_csv(dir_ / "out.csv");
  EXPECT_EQ(csv.header, kHeader);
  ASSERT_EQ(csv.rows.size(), 401u);

  // Row 0: the initial state. Strength at P = 0, D = 0 with eps_rate = 2/3 * 1e3:
  // sigma_y = 7.05e9 * 0.96 (3/28)^0.65 (1 + 0.09 ln 666.67) = 6.768e9 * 0.234140 * 1.585206 = 2.51201 GPa.
  const auto& r0 = csv.rows.front();
  for (const char* c : {"step", "time_s", "strain", "mu", "pressure_Pa", "mises_Pa", "stress_xx_Pa",
                        "stress_xy_Pa", "eff_plastic_strain", "damage", "bulking_pressure_Pa", "failed"}) {
    EXPECT_EQ(r0.at(c), 0.0) << c;
  }
  EXPECT_EQ(r0.at("density_kg_m3"), 3163.0);
  const double s0 = 7.05e9 * 0.96 * std::pow(3.0 / 28.0, 0.65) * (1 + 0.09 * std::log(2.0 / 3.0 * 1e3));
  EXPECT_NEAR(r0.at("strength_Pa"), s0, 1e-12 * s0);
  EXPECT_NEAR(s0, 2.51201e9, 1e4);

  const double d[6] = {-1e3, 0, 0, 0, 0, 0};
  const Point p = replay(Jh2{}, d, 0.15 / 1e3, 400);
  const auto& last = csv.rows.back();
  EXPECT_EQ(last.at("step"), 400.0);
  EXPECT_NEAR(last.at("time_s"), 1.5e-4, 1e-18);
  EXPECT_NEAR(last.at("strain"), -0.15, 1e-15);
  // rho = rho0 exp(0.15) exactly (not accumulated).
  EXPECT_NEAR(last.at("density_kg_m3"), 3163.0 * std::exp(0.15), 1e-11);
  EXPECT_GT(p.D, 0.01);  // the path really damages (D = 0.035: eps_f grows with pressure)
  EXPECT_GT(p.dP, 0.0);
  expect_row_matches(last, p);
  // Every row, not only the last.
  const Point mid = replay(Jh2{}, d, 0.075 / 1e3, 200);
  expect_row_matches(csv.rows[200], mid);
}

TEST_F(MaterialCommand, Jh2PureShearToFailureMatchesTheReplay) {
  // gamma = 0.6 at 1e4/s: the matrix at P = 0 damages fully and fails by plastic strain (FS = 0.3).
  ASSERT_EQ(run("--model jh2 --preset sic_matrix --set FS=0.3 --path pure_shear --strain 0.6 --rate 1e4 "
                "--steps 300"),
            0)
      << log();
  const Csv csv = read_csv(dir_ / "out.csv");
  Jh2 m;
  m.FS = 0.3;
  const double d[6] = {0, 0, 0, 0.5e4, 0, 0};
  const Point p = replay(m, d, 0.6 / 1e4, 300);
  EXPECT_TRUE(p.failed);
  expect_row_matches(csv.rows.back(), p);
  EXPECT_NEAR(csv.rows.back().at("strain"), 0.6, 1e-14);
}

TEST_F(MaterialCommand, TensorPathMatchesTheReplay) {
  // Any constant d; the fibre with a custom T and tensile failure (FS < 0); the negative first
  // component must be read as a number, not an option.
  ASSERT_EQ(
      run("--model jh2 --preset sic_fiber --set FS=-1 --set \"T=2 GPa\" --tensor -2e3,500,500,800,-300,100 "
          "--time \"20 us\" --steps 250"),
      0)
      << log();
  const Csv csv = read_csv(dir_ / "out.csv");
  Jh2 m;
  m.rho0 = 2370;
  m.G = 56.67e9;
  m.T = 2e9;
  m.FS = -1;
  const double d[6] = {-2e3, 500, 500, 800, -300, 100};
  expect_row_matches(csv.rows.back(), replay(m, d, 20e-6, 250));
  // strain column for --tensor: sqrt(2/3 d:d) t.
  const double dd = 4e6 + 2.5e5 + 2.5e5 + 2 * (6.4e5 + 9e4 + 1e4);
  EXPECT_NEAR(csv.rows.back().at("strain"), std::sqrt(2.0 / 3.0 * dd) * 20e-6, 1e-14);
}

TEST_F(MaterialCommand, ElasticUniaxialStrainIsClosedForm) {
  // E = 400 GPa, nu = 0.25: G = 160 GPa, K = 266.667 GPa. Zero spin: s accumulates linearly,
  // s_xx = 2G (2/3) e = 4/3 G e; rho = rho0 exp(-e), P = K (exp(-e) - 1).
  // e = -0.01: s_xx = -2.13333 GPa, P = 266.667e9 * 0.0100502 = 2.68004 GPa, sigma_xx = -4.81338 GPa.
  ASSERT_EQ(
      run("--model elastic --set density=3000 --set \"youngs_modulus=400 GPa\" --set poisson_ratio=0.25 "
          "--path uniaxial_strain --strain=-0.01 --rate 100 --steps 50"),
      0)
      << log();
  const Csv csv = read_csv(dir_ / "out.csv");
  ASSERT_EQ(csv.rows.size(), 51u);
  const double g = 160e9, k = 400e9 / 1.5, e = -0.01;
  const double p = k * (std::exp(-e) - 1.0);
  const auto& last = csv.rows.back();
  EXPECT_NEAR(last.at("pressure_Pa"), p, 1e-12 * p);
  EXPECT_NEAR(last.at("stress_xx_Pa"), 4.0 / 3.0 * g * e - p, 1e-11 * p);
  EXPECT_NEAR(last.at("stress_yy_Pa"), -2.0 / 3.0 * g * e - p, 1e-11 * p);
  EXPECT_NEAR(last.at("stress_xx_Pa"), -4.81338e9, 1e4);
  EXPECT_NEAR(last.at("mises_Pa"), 2.0 * g * std::abs(e), 1e-3);
  EXPECT_TRUE(std::isinf(last.at("strength_Pa")));
  EXPECT_TRUE(std::isinf(csv.rows.front().at("strength_Pa")));
}

TEST_F(MaterialCommand, HydrostaticAndShearClosedForms) {
  // Hydrostatic compression to ln(rho0/rho) = -0.05: mu = e^0.05 - 1 = 0.0512711, elastic,
  // P = K1 mu + K2 mu^2 = 11.2796 + 0.9490 = 12.2286 GPa, no deviator.
  ASSERT_EQ(run("--model jh2 --preset sic_matrix --path hydrostatic --strain -0.05 --rate 1e3 --steps 10"), 0)
      << log();
  Csv csv = read_csv(dir_ / "out.csv");
  const double mu = std::exp(0.05) - 1.0;
  EXPECT_NEAR(csv.rows.back().at("pressure_Pa"), 220e9 * mu + 361e9 * mu * mu, 1e-3);
  EXPECT_NEAR(csv.rows.back().at("pressure_Pa"), 12.2286e9, 1e5);
  EXPECT_NEAR(csv.rows.back().at("mises_Pa"), 0.0, 1e-3);
  EXPECT_NEAR(csv.rows.back().at("mu"), mu, 1e-15);
  // Elastic pure shear: gamma = 0.002 -> s_xy = G gamma = 160e9 * 0.002 = 0.32 GPa, P = 0.
  ASSERT_EQ(run("--model elastic --set density=3000 --set bulk_modulus=266.666666666666667e9 --set "
                "shear_modulus=160e9 "
                "--path pure_shear --strain 0.002 --rate 10 --steps 20",
                "shear.csv"),
            0)
      << log();
  csv = read_csv(dir_ / "shear.csv");
  EXPECT_NEAR(csv.rows.back().at("stress_xy_Pa"), 0.32e9, 1e-3);
  EXPECT_EQ(csv.rows.back().at("pressure_Pa"), 0.0);
}

TEST_F(MaterialCommand, PlotIsWritten) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  const fs::path png = dir_ / "plot.png";
  ASSERT_EQ(run("--model jh2 --preset sic_matrix --path uniaxial_strain --strain -0.05 --rate 1 --steps 50 "
                "--plot '" +
                png.string() + "'"),
            0)
      << log();
  ASSERT_TRUE(fs::exists(png)) << log();
  EXPECT_GT(fs::file_size(png), 1000u);
}

TEST_F(MaterialCommand, BadArgumentsExitTwoAndWriteNothing) {
  const std::string ok = " --path uniaxial_strain --strain -0.01 --rate 1e3 --steps 10";
  const std::vector<std::string> bad = {
      "--model jh3 --preset sic_matrix" + ok,                        // unknown model
      "--model jh2 --preset sic_matrx" + ok,                         // unknown preset
      "--model jh2 --preset sic_matrix --set FSS=0.3" + ok,          // unknown parameter
      "--model jh2 --preset sic_matrix --set FS" + ok,               // not NAME=VALUE
      "--model jh2 --preset sic_matrix --set \"G=170 m/s\"" + ok,    // wrong dimension
      "--model jh2 --preset sic_matrix --set \"PHEL=12 GPa\"" + ok,  // PHEL >= HEL
      "--model jh2 --preset sic_matrix --set BETA=2" + ok,           // out of range
      "--model jh2" + ok,                                            // no preset: parameters missing
      "--model jh2 --preset sic_matrix --path uniaxial --strain -0.01 --rate 1e3",
      "--model jh2 --preset sic_matrix --path uniaxial_strain --strain -0.01 --rate -5",
      "--model jh2 --preset sic_matrix --path uniaxial_strain --strain 0 --rate 1e3",
      "--model jh2 --preset sic_matrix --path uniaxial_strain --strain \"5 GPa\" --rate 1e3",
      "--model jh2 --preset sic_matrix --path uniaxial_strain --strain -0.01",
      "--model jh2 --preset sic_matrix --path uniaxial_strain --strain -0.01 --rate 1e3 --steps 0",
      "--model jh2 --preset sic_matrix --path uniaxial_strain --strain -0.01 --rate 1e3 --tensor 1,0,0,0,0,0",
      "--model jh2 --preset sic_matrix --tensor 1,0,0,0,0 --time 1e-6",
      "--model jh2 --preset sic_matrix --tensor 1,0,0,0,0,0",
      "--model jh2 --preset sic_matrix --tensor 1,0,0,0,0,0 --time 0",
      "--model jh2 --preset sic_matrix --tensor 1,0,0,0,0,0 --time 1e-6 --rate 5",
      "--model jh2 --preset sic_matrix",
      "--preset sic_matrix" + ok,
      "--model elastic --set density=3000 --set youngs_modulus=400e9" + ok,
  };
  for (const std::string& args : bad) {
    EXPECT_EQ(run(args), 2) << args << "\n" << log();
    EXPECT_TRUE(written().empty()) << args;
    EXPECT_NE(log().find("error"), std::string::npos) << args << "\n" << log();
  }
  // An output folder that does not exist.
  EXPECT_EQ(run("--model jh2 --preset sic_matrix" + ok, "missing/out.csv"), 2) << log();
  EXPECT_TRUE(written().empty());
  // And the suggestion reaches the user.
  run("--model jh2 --preset sic_matrix --set HELL=1" + ok);
  EXPECT_NE(log().find("did you mean 'HEL'?"), std::string::npos) << log();
}

}  // namespace
