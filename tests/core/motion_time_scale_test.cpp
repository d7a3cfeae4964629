// The motion's period beside the paper's method: a periodic motion's period
// within a few percent, none for noise or before the buffer fills, and the
// same from a skin's thousands of channels as from a few.
#include "bodyschema/motion_time_scale.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace bodyschema {
namespace {

// n channels of a periodic pattern (a turning light: each sensor sees it
// with its own phase), period `period` samples, plus white noise.
std::vector<std::vector<double>> PeriodicLightRows(int n, int samples, double period, double noise,
                                                   unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
  std::vector<double> phases(n);
  for (double& p : phases) p = phase(rng);
  std::vector<std::vector<double>> rows(samples, std::vector<double>(n));
  for (int t = 0; t < samples; ++t) {
    for (int c = 0; c < n; ++c) {
      const double angle = 2.0 * std::numbers::pi * t / period + phases[c];
      // a light seen through a sensor's cone: brighter half the turn, not a pure sine
      rows[t][c] = std::max(0.0, std::cos(angle)) + 0.2 * std::cos(2 * angle) + noise * gauss(rng);
    }
  }
  return rows;
}

TEST(MotionTimeScale, FindsAPeriodicMotionsPeriodAndTheLagRangeItNeeds) {
  for (const double period : {110.0, 218.0, 426.0}) {
    MotionTimeScale scale(8, 60, 90);
    for (const auto& row : PeriodicLightRows(8, 6000, period, 0.05, 1)) scale.AddSample(row);
    EXPECT_NEAR(scale.period(), period, 0.05 * period) << period;
    EXPECT_EQ(scale.lag_range(), static_cast<int>(std::lround(0.43 * scale.period())));
  }
}

TEST(MotionTimeScale, NoPeriodInNoiseOrBeforeTheBufferFills) {
  MotionTimeScale noise(8, 60, 90);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> row(8);
  for (int t = 0; t < 6000; ++t) {
    for (double& v : row) v = gauss(rng);
    noise.AddSample(row);
  }
  EXPECT_EQ(noise.period(), 0.0);
  EXPECT_EQ(noise.lag_range(), 0);
  // the buffer is 3 x 60 + 6 x 90 = 720 samples: nothing before it is full
  MotionTimeScale early(8, 60, 90);
  const auto rows = PeriodicLightRows(8, 719, 218.0, 0.05, 3);
  for (const auto& r : rows) early.AddSample(r);
  EXPECT_EQ(early.period(), 0.0);
}

TEST(MotionTimeScale, ASkinsThousandsOfChannelsGiveTheSamePeriodAsAFew) {
  MotionTimeScale many(1000, 60, 90);
  for (const auto& row : PeriodicLightRows(1000, 2000, 218.0, 0.05, 4)) many.AddSample(row);
  EXPECT_NEAR(many.period(), 218.0, 0.05 * 218.0);
  EXPECT_THROW(MotionTimeScale(0, 60, 90), std::invalid_argument);
  EXPECT_THROW(MotionTimeScale(8, 0, 90), std::invalid_argument);
  EXPECT_THROW(MotionTimeScale(8, 60, 0), std::invalid_argument);
}

}  // namespace
}  // namespace bodyschema
