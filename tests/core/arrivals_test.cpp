// Arrival-time events: the streaming quantile against sorting, the per-pair
// statistics against their definitions, and whole estimates of synthetic
// skins and arrays against their truth.
#include "bodyschema/arrivals.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "bodyschema/error_measures.hpp"
#include "support/arrival_events.hpp"

namespace bodyschema {
namespace {

using testing::EventNoise;

// The fraction of `values` below `estimate`: the rank the estimate has.
double RankOf(std::vector<double> values, double estimate) {
  std::sort(values.begin(), values.end());
  return static_cast<double>(std::lower_bound(values.begin(), values.end(), estimate) -
                             values.begin()) /
         static_cast<double>(values.size());
}

TEST(StreamingQuantile, IsExactForFiveValuesOrFewer) {
  StreamingQuantile median(0.5), upper(0.99);
  EXPECT_EQ(median.Value(), 0.0);
  const double values[] = {4.0, 1.0, 3.0, 2.0, 5.0};
  const double medians[] = {4.0, 2.5, 3.0, 2.5, 3.0};
  for (int k = 0; k < 5; ++k) {
    median.Add(values[k]);
    upper.Add(values[k]);
    EXPECT_DOUBLE_EQ(median.Value(), medians[k]) << k;
  }
  EXPECT_DOUBLE_EQ(upper.Value(), 4.0 + 0.96 * 1.0);  // rank 0.99 * 4 = 3.96
  EXPECT_THROW(StreamingQuantile(1.0), std::invalid_argument);
}

TEST(StreamingQuantile, TracksTheQuantileOfLongStreamsWithinOnePercentOfRank) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(3.0, 2.0);
  std::exponential_distribution<double> exponential(1.5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (double p : {0.5, 0.9, 0.99}) {
    for (int kind = 0; kind < 3; ++kind) {
      StreamingQuantile q(p);
      std::vector<double> values;
      for (int k = 0; k < 20000; ++k) {
        const double v = kind == 0 ? normal(rng) : kind == 1 ? exponential(rng) : uniform(rng);
        values.push_back(v);
        q.Add(v);
      }
      EXPECT_NEAR(RankOf(values, q.Value()), p, 0.01) << "p " << p << " kind " << kind;
    }
  }
}

// The fenced mean is the plain mean of the values the fence keeps: clean
// values in [1, 2] all pass, wild ones (1e6) never do.
TEST(ArrivalEstimator, FencedMeanIsTheMeanOfTheCleanValues) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 4, events = 300;
  ArrivalEstimator estimator(n, 2, ArrivalStatistic::kMean);
  std::vector<double> sum(n * n, 0.0), count(n * n, 0.0);
  std::vector<std::vector<double>> upper_values(n * n);
  for (int k = 0; k < events; ++k) {
    std::vector<double> t(n);
    t[0] = 10.0 * k;
    for (int i = 1; i < n; ++i) t[i] = t[0] + (u(rng) < 0.5 ? 1 : -1) * (i + u(rng));  // |t_i - t_0| in [i, i+1]
    if (k % 37 == 5) t[2] += 1e6;  // a wild value
    if (k % 11 == 3) t[3] = std::nan("");  // a gap
    estimator.AddEvent(t);
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (std::isnan(t[i]) || std::isnan(t[j]) || ((i == 2 || j == 2) && k % 37 == 5)) continue;
        sum[i * n + j] += std::abs(t[j] - t[i]);
        count[i * n + j] += 1;
        upper_values[i * n + j].push_back(std::abs(t[j] - t[i]));
      }
    }
  }
  const Dissimilarities mean = estimator.CurrentDissimilarities(ArrivalStatistic::kMean);
  const Dissimilarities upper = estimator.CurrentDissimilarities(ArrivalStatistic::kUpper);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      // pairs of 0 with 1..3 only: the others mix two signs, |values| may be tiny, fine either way
      if (i != 0) continue;
      EXPECT_NEAR(mean.values(i, j), sum[i * n + j] / count[i * n + j], 1e-12) << i << "," << j;
      EXPECT_EQ(mean.values(j, i), mean.values(i, j));
      EXPECT_NEAR(RankOf(upper_values[i * n + j], upper.values(i, j)), kArrivalUpperQuantile, 0.02);
    }
  }
  EXPECT_EQ(estimator.events_seen(), events);
  EXPECT_EQ(estimator.sensor_events(3), events - (events + 7) / 11);
}

TEST(ArrivalEstimator, EventsSeenByFewerThanTwoSensorsAreSkippedAndCounted) {
  ArrivalEstimator estimator(3, 2, ArrivalStatistic::kAuto);
  const double nan = std::nan("");
  EXPECT_FALSE(estimator.AddEvent(std::vector<double>{1.0, nan, nan}));
  EXPECT_FALSE(estimator.AddEvent(std::vector<double>{nan, nan, nan}));
  EXPECT_TRUE(estimator.AddEvent(std::vector<double>{1.0, 2.0, nan}));
  EXPECT_EQ(estimator.events_seen(), 3);
  EXPECT_EQ(estimator.events_skipped(), 2);
  EXPECT_EQ(estimator.sensor_events(0), 1);  // skipped events do not count
  const ArrivalSnapshot s = estimator.TakeSnapshot();
  EXPECT_EQ(s.unmeasured_sensors, std::vector<int>{2});
  EXPECT_THROW(estimator.AddEvent(std::vector<double>{1.0, INFINITY, 0.0}), std::invalid_argument);
  EXPECT_THROW(estimator.AddEvent(std::vector<double>{1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(ArrivalEstimator(1, 2, ArrivalStatistic::kMean), std::invalid_argument);
}

// Events whose differences are all 0 have no layout, and differences too
// large to square would give NaN: a status and a reason, positions all zero,
// never "ok".
TEST(ArrivalEstimator, DegenerateTablesGetAStatusNotPositions) {
  for (ArrivalStatistic statistic :
       {ArrivalStatistic::kAuto, ArrivalStatistic::kMean, ArrivalStatistic::kUpper}) {
    ArrivalEstimator equal(4, 2, statistic);
    for (int k = 0; k < 10; ++k) equal.AddEvent(std::vector<double>(4, k * 1.5));
    const ArrivalSnapshot flat = equal.TakeSnapshot();
    EXPECT_EQ(flat.status, MappingStatus::kNotEnoughData);
    EXPECT_NE(flat.message.find("every pair's |t_j - t_i| is 0"), std::string::npos);
    ArrivalEstimator huge(4, 2, statistic);
    for (int k = 0; k < 10; ++k) {
      huge.AddEvent(std::vector<double>{0.0, 1.0 + k % 3, 2.0 - k % 2, 1e160});
    }
    const ArrivalSnapshot overflow = huge.TakeSnapshot();
    EXPECT_EQ(overflow.status, MappingStatus::kFailed);
    EXPECT_NE(overflow.message.find("not finite"), std::string::npos) << overflow.message;
    for (const ArrivalSnapshot* s : {&flat, &overflow}) {
      for (double v : s->positions.data) EXPECT_EQ(v, 0.0);
    }
  }
}

ArrivalSnapshot Estimate(const testing::EventSet& set, int dim, ArrivalStatistic statistic) {
  ArrivalEstimator estimator(set.times.rows, dim, statistic);
  for (int k = 0; k < set.times.cols; ++k) estimator.AddEvent(testing::EventTimes(set, k));
  return estimator.TakeSnapshot();
}

// Near field: touches on a skin patch. Only the upper envelope of |t_j - t_i|
// is the pair's distance / speed; auto must find that.
TEST(ArrivalEstimator, SyntheticSkinsComeOutWithinFivePercentWithoutAModel) {
  struct Case { int taxels, touches; double sigma, missing; unsigned seed; };
  for (const Case c : {Case{30, 500, 0.01, 0.2, 1}, Case{64, 2000, 0.01, 0.2, 2},
                       Case{16, 400, 0.02, 0.1, 3}, Case{40, 1000, 0.005, 0.3, 4}}) {
    std::mt19937_64 rng(c.seed);
    const Matrix layout = testing::UniformLayout(c.taxels, 2, 1.0, rng);
    const auto set = testing::SkinEvents(layout, c.touches, 1.0, 1.0,
                                         EventNoise{c.sigma, c.missing, 0.0}, c.seed);
    const ArrivalSnapshot s = Estimate(set, 2, ArrivalStatistic::kAuto);
    ASSERT_EQ(s.status, MappingStatus::kOk) << s.message;
    EXPECT_EQ(s.statistic, ArrivalStatistic::kUpper) << c.taxels;
    EXPECT_LE(ProcrustesError(layout, s.positions), 0.05) << c.taxels << " taxels";
    // near field the mean is the wrong statistic: much worse, and auto saw it
    const ArrivalSnapshot mean = Estimate(set, 2, ArrivalStatistic::kMean);
    EXPECT_GT(ProcrustesError(layout, mean.positions), 2 * ProcrustesError(layout, s.positions));
  }
}

// Far field, planar array, directions all around: the mean suits it, and the
// fence keeps 1% of wild values out.
TEST(ArrivalEstimator, PlanarArraysWithWildValuesComeOutWithinTwoPercent) {
  std::mt19937_64 rng(9);
  const Matrix layout = testing::UniformLayout(24, 2, 0.3, rng);
  const auto set = testing::FarFieldEvents(layout, 600, 343.0,
                                           EventNoise{5e-6, 0.2, 0.01, 0.5}, 9);
  const ArrivalSnapshot s = Estimate(set, 2, ArrivalStatistic::kAuto);
  ASSERT_EQ(s.status, MappingStatus::kOk) << s.message;
  EXPECT_LE(ProcrustesError(layout, s.positions), 0.02);
  EXPECT_LT(s.mean_stress, 0.05);
  EXPECT_GE(s.upper_stress, 0.0);
}

}  // namespace
}  // namespace bodyschema
