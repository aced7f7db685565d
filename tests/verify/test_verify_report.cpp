// The machinery of `scribesph verify` without running a problem: how a check passes, how --only
// selects, what the table, verify.json and verify.md say of a made-up report, and a problem that
// stops with an error.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "verify/report.hpp"

namespace {
using namespace scribesph::verify;

TEST(VerifyCheck, ComparisonsAndNaN) {
  EXPECT_TRUE(within("x", 1.04, 1.0, 0.05).pass);
  EXPECT_FALSE(within("x", 1.06, 1.0, 0.05).pass);
  EXPECT_TRUE(within("exact", 0.0, 0.0, 0.0).pass);
  EXPECT_FALSE(below("drift", 1e-13, 1e-13).pass);  // strict, as EXPECT_LT
  EXPECT_TRUE(below("drift", 9e-14, 1e-13).pass);
  EXPECT_FALSE(above("damage", 0.01, 0.01).pass);
  EXPECT_TRUE(above("damage", 0.02, 0.01).pass);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(within("x", nan, 1.0, 1e30).pass);
  EXPECT_FALSE(below("x", nan, 1e30).pass);
  EXPECT_FALSE(above("x", nan, -1e30).pass);
  EXPECT_FALSE(all_pass({}));
  EXPECT_EQ(count_differing({1.0, 2.0, 0.0}, {1.0, 2.5, -0.0}), 2u);  // -0.0 differs in its bytes
  EXPECT_EQ(count_differing({1.0}, {1.0, 2.0}), 2u);
}

TEST(VerifySelection, NamesAndFamilies) {
  EXPECT_EQ(select_problems({}).size(), problems().size());
  const auto hertz = select_problems({"hertz"});
  ASSERT_EQ(hertz.size(), 1u);
  EXPECT_EQ(hertz[0]->name, "hertz");
  // A family by prefix, in the table's order, each problem once.
  const auto family = select_problems({"threads", "threads_grain"});
  ASSERT_EQ(family.size(), 2u);
  EXPECT_EQ(family[0]->name, "threads_state");
  EXPECT_EQ(family[1]->name, "threads_grain");
  try {
    select_problems({"herz"});
    FAIL() << "an unknown name must be refused";
  } catch (const scribesph::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'hertz'"), std::string::npos) << e.what();
  }
  // Every name is unique and a prefix of no other problem's name but its family's.
  for (const Problem& p : problems()) EXPECT_EQ(select_problems({p.name}).size(), 1u) << p.name;
}

std::vector<Check> blows_up(bool) { throw scribesph::RunError("the particle at (1, 2, 3) um left the block"); }
std::vector<Check> passes(bool) { return {within("one", 1.0, 1.0, 1e-12)}; }

TEST(VerifyReport, AProblemThatStopsWithAnErrorFailsAndTheOthersStillRun) {
  const Problem bad{"bad", 1, "throws", &blows_up}, good{"good", 2, "passes", &passes};
  const Report r = run_problems({&bad, &good}, RunSettings{});
  ASSERT_EQ(r.outcomes.size(), 2u);
  EXPECT_FALSE(r.outcomes[0].pass);
  ASSERT_EQ(r.outcomes[0].checks.size(), 1u);
  EXPECT_TRUE(std::isnan(r.outcomes[0].checks[0].measured));
  EXPECT_NE(r.outcomes[0].checks[0].note.find("stopped with an error: the particle at (1, 2, 3) um left the block"),
            std::string::npos);
  EXPECT_TRUE(r.outcomes[1].pass);
}

TEST(VerifyReport, TableJsonAndMarkdownSayTheSame) {
  Report r;
  r.threads = 2;
  r.command = "scribesph verify --only demo";
  r.outcomes.push_back({"demo",
                        "a made-up problem",
                        {within("ratio", 1.01, 1.0, 0.05), below("drift", 2e-12, 1e-13, "", "too much")},
                        0.5,
                        false});
  EXPECT_FALSE(r.pass());
  EXPECT_EQ(r.checks(), 2u);
  EXPECT_EQ(r.failed_checks(), 1u);
  const std::string table = format_table(r);
  EXPECT_NE(table.find("ratio"), std::string::npos);
  EXPECT_NE(table.find("±0.05"), std::string::npos);
  EXPECT_NE(table.find("< 1e-13"), std::string::npos);
  EXPECT_NE(table.find("FAIL"), std::string::npos);
  EXPECT_NE(table.find("1 FAILED"), std::string::npos);
  const nlohmann::json j = report_json(r);
  EXPECT_FALSE(j["pass"].get<bool>());
  EXPECT_EQ(j["problems"][0]["checks"][1]["comparison"], "below");
  EXPECT_TRUE(j["problems"][0]["checks"][1]["tolerance"].is_null());
  EXPECT_EQ(j["problems"][0]["checks"][0]["tolerance"].get<double>(), 0.05);
  const std::string md = report_markdown(r);
  EXPECT_NE(md.find("| demo | ratio | 1.01 | 1 | ±0.05 |  | pass |"), std::string::npos) << md;
  EXPECT_NE(md.find("| demo | drift | 2e-12 | < 1e-13 | - |  | FAIL |"), std::string::npos) << md;
  EXPECT_NE(md.find("too much"), std::string::npos);
}

}  // namespace
