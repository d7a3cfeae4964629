// The feed-and-evaluate loop: when it evaluates, and that what it reports is
// what the estimator and the error measures give directly.
#include "bodyschema/evaluation.hpp"

#include <gtest/gtest.h>

#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

EstimatorOptions SmallOptions() {
  EstimatorOptions options = EstimatorOptions::Khepera();
  options.window = 20;
  options.max_lag = 15;  // first update after 50 samples
  options.stride = 5;
  options.rate = 0.05;
  return options;
}

TEST(EvaluationLoop, EveryNUpdatesMatchesAHandWrittenLoop) {
  const Matrix layout = testing::RandomLayout(5, 2, 41);
  const std::vector<double> rows = testing::SweepRecording(layout, 400, 3);
  // by hand: evaluate after an update whose count is a multiple of 7
  TdoaEstimator by_hand(5, SmallOptions());
  std::vector<int64_t> expected_steps;
  std::vector<Matrix> expected_positions;
  for (size_t t = 0; t < 400; ++t) {
    if (by_hand.AddSample(std::span(rows).subspan(t * 5, 5)) && by_hand.updates() % 7 == 0) {
      expected_steps.push_back(by_hand.samples_seen());
      expected_positions.push_back(by_hand.Positions());
    }
  }
  ASSERT_GE(expected_steps.size(), 5u);

  TdoaEstimator estimator(5, SmallOptions());
  EvaluationSchedule schedule;
  schedule.unit = EvaluationSchedule::Unit::kUpdates;
  schedule.every = 7;
  std::vector<Evaluation> seen;
  EvaluationLoop loop(&estimator, schedule, &layout, [&](const Evaluation& e) { seen.push_back(e); });
  for (size_t t = 0; t < 400; ++t) loop.AddSample(std::span(rows).subspan(t * 5, 5));
  loop.Finish();
  ASSERT_EQ(seen.size(), expected_steps.size());
  for (size_t k = 0; k < seen.size(); ++k) {
    EXPECT_EQ(seen[k].snapshot.samples_seen, expected_steps[k]);
    EXPECT_EQ(seen[k].snapshot.updates % 7, 0);
    EXPECT_TRUE(seen[k].on_schedule);
    EXPECT_EQ(seen[k].snapshot.positions, expected_positions[k]);
    const SchemaErrors direct =
        EvaluateSchema(layout, expected_positions[k], seen[k].snapshot.unmeasured_sensors);
    EXPECT_EQ(seen[k].errors.valid, direct.valid);
    EXPECT_EQ(seen[k].errors.procrustes, direct.procrustes);
    EXPECT_EQ(seen[k].errors.relative, direct.relative);
  }
}

TEST(EvaluationLoop, EveryNSamplesFromStepZeroExtrasAndTheEnd) {
  const Matrix layout = testing::RandomLayout(4, 2, 42);
  const std::vector<double> rows = testing::SweepRecording(layout, 230, 4);
  TdoaEstimator estimator(4, SmallOptions());
  EvaluationSchedule schedule;
  schedule.unit = EvaluationSchedule::Unit::kSamples;
  schedule.every = 50;
  schedule.at_end = true;
  schedule.extra_samples = {0, 73, 100};
  std::vector<std::tuple<int64_t, bool, bool>> seen;  // step, on schedule, at end
  EvaluationLoop loop(&estimator, schedule, nullptr, [&](const Evaluation& e) {
    seen.emplace_back(e.snapshot.samples_seen, e.on_schedule, e.at_end);
    EXPECT_FALSE(e.errors.valid);  // no truth, no errors
  });
  for (size_t t = 0; t < 230; ++t) loop.AddSample(std::span(rows).subspan(t * 4, 4));
  loop.Finish();
  const std::vector<std::tuple<int64_t, bool, bool>> expected = {
      {0, true, false},   {50, true, false},  {73, false, false}, {100, true, false},
      {150, true, false}, {200, true, false}, {230, true, true}};
  EXPECT_EQ(seen, expected);
}

// The last step asked for as an extra only: evaluated again at the end, on
// the schedule, so an error row and a snapshot each come once.
TEST(EvaluationLoop, AnExtraLastStepIsEvaluatedAgainOnTheSchedule) {
  TdoaEstimator estimator(4, SmallOptions());
  EvaluationSchedule schedule;
  schedule.unit = EvaluationSchedule::Unit::kSamples;
  schedule.every = 10;
  schedule.at_end = true;
  schedule.extra_samples = {25};
  std::vector<std::tuple<int64_t, bool, bool, bool>> seen;  // step, on schedule, extra, at end
  EvaluationLoop loop(&estimator, schedule, nullptr, [&](const Evaluation& e) {
    seen.emplace_back(e.snapshot.samples_seen, e.on_schedule, e.extra, e.at_end);
  });
  const double row[4] = {0.1, 0.2, 0.3, 0.4};
  for (int t = 0; t < 25; ++t) loop.AddSample(row);
  loop.Finish();
  const std::vector<std::tuple<int64_t, bool, bool, bool>> expected = {
      {0, true, false, false}, {10, true, false, false}, {20, true, false, false},
      {25, false, true, false}, {25, true, false, true}};
  EXPECT_EQ(seen, expected);
}

TEST(EvaluationLoop, TheEndIsNotEvaluatedTwice) {
  TdoaEstimator estimator(4, SmallOptions());
  EvaluationSchedule schedule;
  schedule.unit = EvaluationSchedule::Unit::kSamples;
  schedule.every = 10;
  schedule.at_end = true;
  int count = 0;
  EvaluationLoop loop(&estimator, schedule, nullptr, [&](const Evaluation&) { ++count; });
  const double row[4] = {0.1, 0.2, 0.3, 0.4};
  for (int t = 0; t < 20; ++t) loop.AddSample(row);
  loop.Finish();
  EXPECT_EQ(count, 3);  // steps 0, 10 and 20
}

TEST(EvaluationLoop, RefusesABadScheduleOrTruth) {
  TdoaEstimator estimator(4, SmallOptions());
  EvaluationSchedule schedule;
  schedule.every = 0;
  EXPECT_THROW(EvaluationLoop(&estimator, schedule, nullptr, [](const Evaluation&) {}),
               std::invalid_argument);
  schedule.every = 1;
  const Matrix wrong(3, 2);
  EXPECT_THROW(EvaluationLoop(&estimator, schedule, &wrong, [](const Evaluation&) {}),
               std::invalid_argument);
}

TEST(TruthForEstimate, ProjectsAndRefusesACollapsedTruth) {
  Matrix flat_ring(4, 3);
  for (int i = 0; i < 4; ++i) {
    flat_ring(i, 0) = i % 2;
    flat_ring(i, 1) = i / 2;
    flat_ring(i, 2) = 0.3;  // constant height: dropped, the frame kept
  }
  const Matrix projected = TruthForEstimate(flat_ring, 2);
  ASSERT_EQ(projected.cols, 2);
  EXPECT_EQ(projected(3, 0), 1.0);
  EXPECT_EQ(projected(3, 1), 1.0);
  EXPECT_THROW(TruthForEstimate(Matrix(4, 3, 0.5), 2), std::invalid_argument);
}

}  // namespace
}  // namespace bodyschema
