// The recipe of docs/architecture.md, "Adding an output table", followed by a table that exists only
// here: MassTable (mass_check.csv, the workpiece's particle count and mass, which a block of
// n particles at spacing h and density rho holds in closed form, n h^3 rho) appended to the list.
// The Sampler writes it beside the built-in tables; a checkpoint counts its rows in the optional
// block "ROWS"; a restart cuts it back to them and continues it. A run of the built-in tables only
// writes no "ROWS" block, so its checkpoint is the layout it always was.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "driver/run_model.hpp"
#include "driver/run_outputs.hpp"
#include "driver/tables/table.hpp"
#include "driver/tables/table_list.hpp"
#include "io/checkpoint.hpp"
#include "io/csv_writer.hpp"
#include "verify/blocks.hpp"

namespace scribesph::driver {
namespace {
namespace fs = std::filesystem;

// The test's table, as a new table's file would hold it: its columns, whether a run has it, its row.
inline constexpr std::array<std::string_view, 3> mass_columns{"time_s", "particles", "mass_kg"};

class MassTable final : public Table {
 public:
  static bool wanted(const RunModel&) { return true; }
  explicit MassTable(const TableSetUp&) : Table("mass_check.csv", mass_columns) {}

  void row(io::CsvWriter& csv, const SampleView& s) override {
    double mass = 0.0;
    for (const double m : s.particles.mass) mass += m;
    csv.row(s.time, static_cast<std::int64_t>(s.particles.size()), mass);
  }
};

// The list of the built-in tables and the test's.
using WithMass = Tables::append<MassTable>;

constexpr int block_side = 3;           // particles along each edge
constexpr double block_spacing = 1e-6;  // m
constexpr std::size_t block_particles = block_side * block_side * block_side;
constexpr double block_mass =
    block_particles * block_spacing * block_spacing * block_spacing * verify::test_density;

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A block without a grain or probes (only energy.csv of the built-in tables), stepped on the CPU
// solver between samples; each test in a folder of its own.
class TableListTest : public ::testing::Test {
 protected:
  TableListTest() {
    setup::Case c = verify::block_case(block_side, block_side, block_side, block_spacing);
    c.run.end_time = 1e-6;  // s; the tests step a few times only
    model_.emplace(build_model(c, nullptr), nullptr);
    model_->start(nullptr);
    output_ = c.output;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / fmt::format("scribesph_tables_{}_{}", info->name(), ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~TableListTest() override { fs::remove_all(dir_); }

  void sample_and_step(Sampler& sampler) {
    const RunModel& m = *model_;
    sampler.sample(m, m.solver().energy_momentum(), m.particles());
    model_->solver().step();
  }
  // The checkpoint of the model now with bookkeeping `book`, written and read back.
  io::Checkpoint checkpoint_round_trip(const io::OutputBookkeeping& book) {
    const fs::path file = dir_ / io::checkpoint_file_name;
    io::write_checkpoint(file, "# case\n", model_->particles(), model_->solver().checkpoint(), {}, book);
    return io::read_checkpoint(file);
  }

  std::optional<RunModel> model_;
  setup::OutputSettings output_;
  fs::path dir_;
};

TEST_F(TableListTest, AnAppendedTableIsWrittenBesideTheBuiltInOnes) {
  static_assert(WithMass::size == Tables::size + 1);
  Sampler sampler(dir_, output_, *model_, nullptr, &make_tables<WithMass>);
  std::vector<double> times;
  for (int k = 0; k < 3; ++k) {
    times.push_back(model_->solver().time());
    sample_and_step(sampler);
  }
  sampler.close();

  EXPECT_TRUE(fs::exists(dir_ / "energy.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "probes.csv"));  // no probes
  EXPECT_FALSE(fs::exists(dir_ / "forces.csv"));  // no grain
  const std::vector<std::string> lines = lines_of(dir_ / "mass_check.csv");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "time_s,particles,mass_kg");
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::vector<double> cells = io::read_numbers(lines[k + 1]);
    ASSERT_EQ(cells.size(), 3u);
    EXPECT_EQ(cells[0], times[k]);
    EXPECT_EQ(cells[1], static_cast<double>(block_particles));
    EXPECT_NEAR(cells[2], block_mass, 1e-12 * block_mass);
  }
  EXPECT_EQ(lines_of(dir_ / "energy.csv").size(), 4u);
}

TEST_F(TableListTest, ARestartCutsTheTableBackToTheCheckpointsRowsAndContinuesIt) {
  io::OutputBookkeeping book;
  double time_at_checkpoint = 0.0;
  {
    Sampler sampler(dir_, output_, *model_, nullptr, &make_tables<WithMass>);
    sample_and_step(sampler);
    sample_and_step(sampler);
    sampler.sync();
    sampler.record(book);
    time_at_checkpoint = model_->solver().time();
    sample_and_step(sampler);  // after the checkpoint: the restart drops this row
    sampler.close();
  }
  ASSERT_EQ(book.table_rows.size(), 1u);
  EXPECT_EQ(book.table_rows[0], (io::TableRows{"mass_check.csv", 2}));
  EXPECT_EQ(book.energy_rows, 2u);

  const io::Checkpoint restored = checkpoint_round_trip(book);
  EXPECT_EQ(restored.output, book);

  Sampler sampler(dir_, output_, *model_, &restored.output, &make_tables<WithMass>);
  EXPECT_EQ(lines_of(dir_ / "mass_check.csv").size(), 3u);  // the header and the two rows counted
  const double time_after = model_->solver().time();
  sample_and_step(sampler);
  io::OutputBookkeeping after;
  sampler.record(after);
  sampler.close();
  EXPECT_EQ(after.table_rows, (std::vector<io::TableRows>{{"mass_check.csv", 3}}));
  EXPECT_EQ(after.energy_rows, 3u);

  const std::vector<std::string> lines = lines_of(dir_ / "mass_check.csv");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "time_s,particles,mass_kg");
  EXPECT_LT(io::read_numbers(lines[2])[0], time_at_checkpoint);
  const std::vector<double> last = io::read_numbers(lines[3]);
  EXPECT_EQ(last[0], time_after);
  EXPECT_NEAR(last[2], block_mass, 1e-12 * block_mass);
  EXPECT_EQ(lines_of(dir_ / "energy.csv").size(), 4u);
}

TEST_F(TableListTest, ARestartFromACheckpointWithoutTheTableNamesIt) {
  io::OutputBookkeeping book;
  {
    Sampler sampler(dir_, output_, *model_, nullptr);  // the built-in tables only
    sample_and_step(sampler);
    sampler.record(book);
    sampler.close();
  }
  try {
    Sampler sampler(dir_, output_, *model_, &book, &make_tables<WithMass>);
    FAIL() << "a table the checkpoint does not count was continued";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find((dir_ / "mass_check.csv").string()), std::string::npos) << e.what();
  }
}

// The checkpoint of the built-in tables ends with the block "OUTP" as it always did (its 14 fields),
// the trailer after it; the test's table adds the block "ROWS" after it and nothing else.
TEST_F(TableListTest, ACheckpointOfTheBuiltInTablesHasNoRowsBlock) {
  io::OutputBookkeeping book;
  {
    Sampler sampler(dir_, output_, *model_, nullptr);
    sample_and_step(sampler);
    sampler.record(book);
    sampler.close();
  }
  EXPECT_TRUE(book.table_rows.empty());
  const io::Checkpoint plain = checkpoint_round_trip(book);
  EXPECT_TRUE(plain.output.table_rows.empty());
  EXPECT_EQ(plain.output, book);
  const std::string bytes = bytes_of(dir_ / io::checkpoint_file_name);
  constexpr std::size_t trailer = 24, outp = 4 + 8 + 14 * 8;
  ASSERT_GT(bytes.size(), trailer + outp);
  EXPECT_EQ(bytes.substr(bytes.size() - trailer - outp, 4), "OUTP");

  io::OutputBookkeeping with_rows = book;
  with_rows.table_rows = {{"mass_check.csv", 7}, {"another.csv", 0}};
  const io::Checkpoint listed = checkpoint_round_trip(with_rows);
  EXPECT_EQ(listed.output, with_rows);
  const std::size_t rows_block = 4 + 8 + 8 + (8 + 14 + 8) + (8 + 11 + 8);
  const std::string longer = bytes_of(dir_ / io::checkpoint_file_name);
  ASSERT_EQ(longer.size(), bytes.size() + rows_block);
  EXPECT_EQ(longer.substr(bytes.size() - trailer, 4), "ROWS");
  EXPECT_EQ(longer.substr(0, bytes.size() - trailer), bytes.substr(0, bytes.size() - trailer));
}

}  // namespace
}  // namespace scribesph::driver
