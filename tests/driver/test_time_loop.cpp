// The one time loop (driver/time_loop.hpp) against its contract, with a scripted stepper and outputs
// that record what the loop asks of them: the order of the calls between two steps, the end of the
// run, a stop with its checkpoint, a blow-up and an output that fails. The real steppers are held to
// the serial run's bytes elsewhere (scripts/output-identity.sh, tests/mpi, tests/gpu).
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "driver/loop_outputs.hpp"
#include "driver/progress.hpp"
#include "driver/run_checkpoints.hpp"
#include "driver/run_model.hpp"
#include "driver/stepper.hpp"
#include "driver/stop_request.hpp"
#include "driver/time_loop.hpp"
#include "parallel/comm.hpp"
#include "verify/blocks.hpp"

namespace scribesph::driver {
namespace {

// Steps of dt = 1 s from t = 0; blows up after step `blow_up_after` if set.
class ScriptedStepper final : public Stepper {
 public:
  explicit ScriptedStepper(std::vector<std::string>& log) : log_(log) {}
  double time() const override { return static_cast<double>(steps_); }
  std::uint64_t steps() const override { return steps_; }
  double dt() const override { return 1.0; }
  void advance() override {
    ++steps_;
    log_.push_back("advance");
  }
  void sync(Sync what) override { log_.push_back(what == Sync::fields ? "sync fields" : "sync checkpoint"); }
  std::optional<std::string> blow_up() override {
    if (blow_up_after && steps_ >= *blow_up_after) return "NaN velocity at step " + std::to_string(steps_);
    return std::nullopt;
  }
  bool grain_has_left() override {
    log_.push_back("grain_has_left");
    return false;
  }
  nlohmann::json communication_figures(double) const override { return nullptr; }

  std::optional<std::uint64_t> blow_up_after;

 private:
  std::vector<std::string>& log_;
  std::uint64_t steps_ = 0;
};

// A sample due every `every` s; a checkpoint due at `checkpoint_at`; `fail_at` makes the write at
// that time throw as a full disk would.
class RecordingOutputs final : public LoopOutputs {
 public:
  explicit RecordingOutputs(std::vector<std::string>& log) : log_(log) {}
  bool due(double t) const override { return static_cast<int>(t) % every == 0; }
  void write_if_due(const RunModel&, double t) override {
    if (fail_at && t == *fail_at) throw RunError("forces.csv: no space left on device");
    if (due(t)) log_.push_back("write " + std::to_string(static_cast<int>(t)));
  }
  bool checkpoint_due(double t, double) override { return checkpoint_at && t == *checkpoint_at; }
  void write_checkpoint(const RunModel&, const WallClock&) override { log_.push_back("checkpoint"); }
  void write_final_state(const RunModel&, const WallClock&) override { log_.push_back("final state"); }
  void write_final(const RunModel&, double t) override { log_.push_back("final " + std::to_string(static_cast<int>(t))); }
  void flush() override { log_.push_back("flush"); }
  void close() override { log_.push_back("close"); }
  std::string blow_up_note() const override { return "the last good frame is f.vtu; checkpoint c"; }
  std::string stop_message(std::uint64_t steps, double) const override {
    return "stopped at step " + std::to_string(steps);
  }
  std::string annotate(const std::string& error) const override { return error + "; checkpoint c"; }

  int every = 2;
  std::optional<double> checkpoint_at, fail_at;

 private:
  std::vector<std::string>& log_;
};

// A small block without a grain that ends at t = 5 s (the loop reads only the end time and the
// particle count of the model; the scripted stepper never touches its solver).
struct TimeLoopContract : ::testing::Test {
  TimeLoopContract() {
    setup::Case c = verify::block_case(3, 3, 3);
    c.run.end_time = 5.0;
    model.emplace(build_model(c, nullptr), nullptr);
  }
  void run(const StopRule& stop = StopRule(std::nullopt), bool final_state = false) {
    Progress progress(true, model->end_time());
    const WallClock clock(nullptr);
    TimeLoop(*model, stepper, outputs, stop, progress, clock, parallel::Comm::world(), final_state).run_to_end();
  }

  std::vector<std::string> log;
  ScriptedStepper stepper{log};
  RecordingOutputs outputs{log};
  std::optional<RunModel> model;
};

TEST_F(TimeLoopContract, RunsToTheEndTimeSyncingBeforeEveryWriteThenFinalFrameAndClose) {
  run();
  const std::vector<std::string> expected = {
      "sync fields", "write 0", "advance",  // due at 0 (and a grain-check step, no grain)
      "advance",                            // t = 1: nothing due, nothing synced
      "sync fields", "write 2", "advance", "advance", "sync fields", "write 4", "advance",
      "sync fields",                        // t = 5: the end, synced for the final frame
      "final 5",    "close"};
  EXPECT_EQ(log, expected);
  EXPECT_EQ(stepper.steps(), 5u);
}

// The message of the E that f throws; "(nothing thrown)" when it returns.
template <class E, class F>
std::string thrown(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST_F(TimeLoopContract, TheFinalStateFollowsTheFinalFrameFromACheckpointSync) {
  run(StopRule(std::nullopt), true);
  const std::vector<std::string> tail = {"final 5", "sync checkpoint", "final state", "close"};
  ASSERT_GE(log.size(), tail.size());
  EXPECT_TRUE(std::equal(tail.begin(), tail.end(), log.end() - static_cast<std::ptrdiff_t>(tail.size())));
  EXPECT_EQ(std::count(log.begin(), log.end(), "final state"), 1);
}

TEST_F(TimeLoopContract, AStoppedRunWritesNoFinalState) {
  EXPECT_EQ(thrown<RunInterrupted>([&] { run(StopRule(std::uint64_t{3}), true); }), "stopped at step 3");
  EXPECT_EQ(std::count(log.begin(), log.end(), "final state"), 0);
}

TEST_F(TimeLoopContract, ACheckpointDueIsWrittenFromASyncedStateBeforeTheNextStep) {
  outputs.checkpoint_at = 3.0;
  run();
  const std::vector<std::string> around = {"advance", "sync checkpoint", "checkpoint", "advance"};
  const auto at = std::search(log.begin(), log.end(), around.begin(), around.end());
  ASSERT_NE(at, log.end());
  EXPECT_EQ(std::count(log.begin(), log.end(), "checkpoint"), 1);
}

TEST_F(TimeLoopContract, AStopWritesACheckpointAndThrowsTheOutputsStopMessage) {
  EXPECT_EQ(thrown<RunInterrupted>([&] { run(StopRule(std::uint64_t{3})); }), "stopped at step 3");
  ASSERT_GE(log.size(), 2u);
  EXPECT_EQ(log[log.size() - 2], "sync checkpoint");
  EXPECT_EQ(log.back(), "checkpoint");
  EXPECT_EQ(std::count(log.begin(), log.end(), "advance"), 3);
  EXPECT_EQ(std::count(log.begin(), log.end(), "close"), 0);
}

TEST_F(TimeLoopContract, ABlowUpFlushesTheTablesAndNamesWhatSurvivesWithoutClosing) {
  stepper.blow_up_after = 2;
  EXPECT_EQ(thrown<RunError>([&] { run(); }), "NaN velocity at step 2; the last good frame is f.vtu; checkpoint c");
  EXPECT_EQ(log.back(), "flush");
  EXPECT_EQ(std::count(log.begin(), log.end(), "close"), 0);
  EXPECT_EQ(std::count(log.begin(), log.end(), "final 2"), 0);
}

TEST_F(TimeLoopContract, AnOutputThatCannotBeWrittenEndsTheRunWithTheCheckpointNote) {
  outputs.fail_at = 4.0;
  EXPECT_EQ(thrown<RunError>([&] { run(); }), "forces.csv: no space left on device; checkpoint c");
  EXPECT_EQ(stepper.steps(), 4u);
}

}  // namespace
}  // namespace scribesph::driver
