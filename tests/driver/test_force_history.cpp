// The figures summary.json reports from the force history (driver/force_history.hpp), on histories
// whose peaks and means are worked out by hand.
#include <gtest/gtest.h>

#include "driver/force_history.hpp"

namespace scribesph::driver {
namespace {

// F_n = travel in um (N), F_t = a tenth of it, a sample per um of travel from 0 to `last` um.
ForceHistory ramp(double to_block, double through, int last) {
  ForceHistory h(to_block * 1e-6, through * 1e-6);
  for (int s = 0; s <= last; ++s) h.add({s * 1e-7, s * 1e-6, static_cast<double>(s), 0.1 * s});
  return h;
}

TEST(ForceHistory, MeansOverTheSecondHalfOfTheTravelThroughTheBlock) {
  // First contact at 2 um, the grain leaves after 6 um more (at 8 um); the run went on to 10 um.
  // Window [5, 8] um: samples 5, 6, 7, 8 -> mean F_n 6.5, mean F_t 0.65. Peaks over all samples: 10, 1.
  const ForceFigures f = ramp(2, 6, 10).figures(10e-6);
  ASSERT_TRUE(f.peak_fn && f.mean_fn && f.peak_ft && f.mean_ft);
  EXPECT_DOUBLE_EQ(*f.peak_fn, 10.0);
  EXPECT_DOUBLE_EQ(*f.peak_ft, 1.0);
  EXPECT_NEAR(f.mean_from, 5e-6, 1e-18);
  EXPECT_NEAR(f.mean_to, 8e-6, 1e-18);
  EXPECT_EQ(f.mean_samples, 4u);
  EXPECT_DOUBLE_EQ(*f.mean_fn, 6.5);
  EXPECT_NEAR(*f.mean_ft, 0.65, 1e-15);
  // p95 of {5, 6, 7, 8}: rank 0.95 * 3 = 2.85, 7 + 0.85 * (8 - 7) = 7.85.
  ASSERT_TRUE(f.p95_fn);
  EXPECT_NEAR(*f.p95_fn, 7.85, 1e-12);
}

TEST(ForceHistory, TheDynamometersPeakIsTheLargestOneMicrosecondAverage) {
  // Samples every 10 ns for 3 us: F_n = 0 but 1 N over 20 samples (0.2 us) from t = 1.5 us. A window
  // of 1.005 us centred inside the history holds 101 samples (+-50, the edge clear of round-off): the
  // largest average is 20 / 101. A constant signal averages to itself, also in the clipped windows at
  // the ends.
  std::vector<ForceSample> pulse, flat;
  for (int i = 0; i <= 300; ++i) {
    pulse.push_back({i * 1e-8, 0.0, (i >= 150 && i < 170) ? 1.0 : 0.0, 0.0});
    flat.push_back({i * 1e-8, 0.0, 0.7, 0.0});
  }
  EXPECT_NEAR(peak_of_moving_average(pulse, 1.005e-6), 20.0 / 101.0, 1e-12);
  EXPECT_NEAR(peak_of_moving_average(flat, 1.005e-6), 0.7, 1e-12);
  // A window shorter than the sampling interval is the history itself.
  EXPECT_DOUBLE_EQ(peak_of_moving_average(pulse, 1e-9), 1.0);
  // Through figures(), over the dynamometer's 1 us: a constant 2 N gives 2 N; a ramp F_n = 0 .. 10
  // (one sample per 0.1 us) less than its peak 10, more than the mean of the last 1 us's (7.5 or 8,
  // as the window's edge at 5 samples back falls at round-off).
  ForceHistory constant(1e-6, 5e-6);
  for (int s = 0; s <= 30; ++s) constant.add({s * 1e-7, s * 1e-6, 2.0, 0.0});
  EXPECT_NEAR(*constant.figures(30e-6).peak_fn_1mhz, 2.0, 1e-12);
  const ForceFigures f = ramp(2, 6, 10).figures(10e-6);
  ASSERT_TRUE(f.peak_fn_1mhz);
  EXPECT_GE(*f.peak_fn_1mhz, 7.5 - 1e-12);
  EXPECT_LE(*f.peak_fn_1mhz, 8.0 + 1e-12);
}

TEST(ForceHistory, PercentileInterpolatesBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(percentile({3.0}, 0.95), 3.0);
  EXPECT_DOUBLE_EQ(percentile({4.0, 1.0, 3.0, 2.0}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile({4.0, 1.0, 3.0, 2.0}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(percentile({4.0, 1.0, 3.0, 2.0}, 0.5), 2.5);  // rank 1.5
  // numpy.percentile(range(1, 21), 95) = 19.05: rank 0.95 * 19 = 18.05 -> 19 + 0.05.
  std::vector<double> twenty;
  for (int i = 20; i >= 1; --i) twenty.push_back(i);
  EXPECT_NEAR(percentile(twenty, 0.95), 19.05, 1e-12);
}

TEST(ForceHistory, ARunEndingInsideTheBlockAveragesTheSecondHalfOfWhatItDid) {
  // Ended at 6 um, before the grain left (8 um): window [4, 6] -> samples 4, 5, 6, mean 5.
  const ForceFigures f = ramp(2, 6, 6).figures(6e-6);
  ASSERT_TRUE(f.mean_fn);
  EXPECT_EQ(f.mean_samples, 3u);
  EXPECT_DOUBLE_EQ(*f.mean_fn, 5.0);
  EXPECT_DOUBLE_EQ(*f.peak_fn, 6.0);
}

TEST(ForceHistory, NoMeanBeforeTheGrainReachesTheBlock) {
  const ForceFigures f = ramp(5, 6, 4).figures(4e-6);
  EXPECT_TRUE(f.peak_fn);
  EXPECT_FALSE(f.mean_fn);
  EXPECT_FALSE(f.mean_ft);
}

TEST(ForceHistory, NoSamplesNoFigures) {
  const ForceFigures f = ForceHistory(1e-6, 1e-6).figures(1e-5);
  EXPECT_FALSE(f.peak_fn);
  EXPECT_FALSE(f.mean_fn);
}

TEST(ForceHistory, TruncateDropsSamplesAfterTheTime) {
  ForceHistory h = ramp(2, 6, 10);
  h.truncate_after(0.45e-6);  // keeps samples at t = 0 ... 0.4 us (travel 0 ... 4 um)
  EXPECT_EQ(h.samples().size(), 5u);
  EXPECT_DOUBLE_EQ(*h.figures(4e-6).peak_fn, 4.0);
}

TEST(ForceHistory, NormalAndTangentialComponents) {
  // The workpiece pushes the grain up (+z) and back (-x) while it travels along +x.
  const Vec3 f{-0.3, 0.1, 2.0};
  EXPECT_DOUBLE_EQ(normal_force(f), 2.0);
  EXPECT_DOUBLE_EQ(tangential_force(f, {1.0, 0.0, 0.0}), 0.3);
  EXPECT_DOUBLE_EQ(tangential_force(f, {0.0, -1.0, 0.0}), 0.1);
}

}  // namespace
}  // namespace scribesph::driver
