// The experiment runner on short runs: deterministic, errors where the
// schedule says, figure snapshots at their fractions, and the same numbers
// as feeding the quantised readings to an estimator by hand.
#include "experiment/runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/sim.hpp"
#include "experiment/conditions.hpp"

namespace bodyschema::experiment {
namespace {

const Condition& ConditionNamed(const std::string& name) {
  static const std::vector<Condition> conditions = PaperConditions();
  for (const Condition& c : conditions) {
    if (c.name == name) return c;
  }
  throw std::invalid_argument(name);
}

TEST(RunCondition, ErrorRowsSnapshotsAndFinalStateFollowTheSchedule) {
  const RunResult r =
      RunCondition(ConditionNamed("rotate"), 1, 4, 550, 100, {0.0, 0.5, 1.0}).front();
  EXPECT_EQ(r.steps, 550);
  std::vector<int64_t> steps;
  for (const ErrorRow& row : r.error_rows) steps.push_back(row.step);
  EXPECT_EQ(steps, (std::vector<int64_t>{0, 100, 200, 300, 400, 500, 550}));
  // no estimate before the first update (240 samples)
  EXPECT_FALSE(r.error_rows[2].errors.valid);
  EXPECT_TRUE(r.error_rows[3].errors.valid);
  std::vector<int64_t> snapshot_steps;
  for (const PositionSnapshot& p : r.snapshots) snapshot_steps.push_back(p.step);
  EXPECT_EQ(snapshot_steps, (std::vector<int64_t>{0, 275, 550}));
  EXPECT_EQ(r.final_dissimilarity.rows, 8);
  EXPECT_EQ(r.setting.step_seconds, 0.064);
  EXPECT_EQ(r.setting.light[2], 0.5);
  EXPECT_GT(r.min_uprightness, 0.9);
}

TEST(RunCondition, AConditionsStepsUnlessTheExperimentGivesItsOwn) {
  // the two-part quadruped: 10,000 steps, not its scenario's 40,000
  const std::vector<Condition> parts = TwoPartConditions();
  const auto two_part = std::find_if(parts.begin(), parts.end(),
                                     [](const Condition& c) { return c.name == "two-part"; });
  ASSERT_NE(two_part, parts.end());
  EXPECT_EQ(two_part->steps, 10000);
  EXPECT_EQ(LoadScenario(two_part->scenario).steps, 40000);
  Condition rotate = ConditionNamed("rotate");
  EXPECT_EQ(rotate.steps, 0);  // the paper's: the scenario's own
  rotate.steps = 420;
  EXPECT_EQ(RunCondition(rotate, 1, 4, std::nullopt, 100, {}).front().steps, 420);
  EXPECT_EQ(RunCondition(rotate, 1, 4, 380, 100, {}).front().steps, 380);  // --steps
}

TEST(RunCondition, SameSeedSameResultAndTheNumbersOfAnEstimateByHand) {
  const Condition& avoid = ConditionNamed("avoid");
  const RunResult a = RunCondition(avoid, 1, 9, 400, 50, {}).front();
  const RunResult b = RunCondition(avoid, 1, 9, 400, 50, {}).front();
  ASSERT_EQ(a.error_rows.size(), b.error_rows.size());
  for (size_t k = 0; k < a.error_rows.size(); ++k) {
    EXPECT_EQ(a.error_rows[k].errors.procrustes, b.error_rows[k].errors.procrustes);
  }
  // by hand: the scenario's readings as a recording holds them
  Scenario scenario = LoadScenario("khepera-avoid");
  scenario.seed = 9;
  Simulation simulation(scenario);
  TdoaEstimator estimator(8, avoid.options);
  std::vector<double> row(8);
  for (int s = 0; s < 400; ++s) {
    if (s > 0) simulation.Step();
    for (int i = 0; i < 8; ++i) row[i] = RecordingWriter::QuantiseReading(simulation.readings()[i]);
    estimator.AddSample(row);
  }
  const Snapshot snapshot = estimator.TakeSnapshot();
  const SchemaErrors errors = EvaluateSchema(
      TruthForEstimate(simulation.SensorPositionsInBody(), 2), snapshot.positions,
      snapshot.unmeasured_sensors);
  EXPECT_EQ(a.error_rows.back().step, 400);
  EXPECT_EQ(a.error_rows.back().errors.procrustes, errors.procrustes);
  EXPECT_EQ(a.error_rows.back().errors.relative, errors.relative);
}

TEST(RunCondition, BothMethodsOnOneSimulationEachAsIfAlone) {
  const Condition& rotate = ConditionNamed("rotate");
  const std::vector<RunResult> both = RunCondition(
      rotate, 1, 5, 1500, 100, {}, {EstimatorMethod::kPaper, EstimatorMethod::kRobust});
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0].method, EstimatorMethod::kPaper);
  EXPECT_EQ(both[1].method, EstimatorMethod::kRobust);
  const RunResult paper = RunCondition(rotate, 1, 5, 1500, 100, {}).front();
  const RunResult robust = RunCondition(rotate, 1, 5, 1500, 100, {}, {EstimatorMethod::kRobust}).front();
  ASSERT_EQ(both[0].error_rows.size(), paper.error_rows.size());
  ASSERT_EQ(both[1].error_rows.size(), robust.error_rows.size());
  for (size_t k = 0; k < paper.error_rows.size(); ++k) {
    EXPECT_EQ(both[0].error_rows[k].errors.procrustes, paper.error_rows[k].errors.procrustes);
    EXPECT_EQ(both[1].error_rows[k].errors.procrustes, robust.error_rows[k].errors.procrustes);
  }
  // the robust method's first update waits for its buffer, 3w + 6T = 720 samples
  EXPECT_FALSE(robust.error_rows[7].errors.valid);
  EXPECT_TRUE(robust.error_rows[8].errors.valid);
  EXPECT_EQ(OptionsFor(rotate, EstimatorMethod::kRobust).mapper, MapperKind::kWeightedSmacof);
  EXPECT_EQ(OptionsFor(rotate, EstimatorMethod::kPaper).mapper, MapperKind::kClassicalMds);
}

TEST(RunExperiment, ResultsComeBackInConditionThenRunOrder) {
  ExperimentOptions options;
  options.conditions = {ConditionNamed("random"), ConditionNamed("rotate")};
  options.runs = 2;
  options.jobs = 2;
  options.steps = 260;
  int last_done = -1;
  const std::vector<RunResult> runs = RunExperiment(options, [&](int done, int total) {
    EXPECT_EQ(total, 4);
    EXPECT_GE(done, last_done);
    last_done = done;
  });
  EXPECT_EQ(last_done, 4);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].condition, "random");
  EXPECT_EQ(runs[1].run, 2);
  EXPECT_EQ(runs[1].seed, 2u);
  EXPECT_EQ(runs[2].condition, "rotate");
}

// A shard runs job k (condition then run order, counted from first_job) when
// k % shard_count == shard_index, and each of its runs is the unsharded one.
TEST(RunExperiment, AShardRunsItsShareOfTheJobsAndTheSameRuns) {
  ExperimentOptions options;
  options.conditions = {ConditionNamed("random"), ConditionNamed("rotate")};
  options.runs = 3;
  options.jobs = 2;
  options.steps = 260;
  const std::vector<RunResult> all = RunExperiment(options, [](int, int) {});
  ASSERT_EQ(all.size(), 6u);
  options.shard_count = 4;
  options.first_job = 2;  // jobs 2 .. 7: shard index 0 has job 4 only, index 2 has 2 and 6
  std::vector<std::pair<std::string, int>> seen;
  for (int shard = 0; shard < 4; ++shard) {
    options.shard_index = shard;
    for (const RunResult& r : RunExperiment(options, [](int, int) {})) {
      const int k = 2 + (r.condition == "rotate" ? 3 : 0) + r.run - 1;
      EXPECT_EQ(k % 4, shard) << r.condition << " run " << r.run;
      const RunResult& whole = all[static_cast<size_t>(k - 2)];
      EXPECT_EQ(r.condition, whole.condition);
      EXPECT_EQ(r.seed, whole.seed);
      EXPECT_EQ(r.final_dissimilarity, whole.final_dissimilarity);
      ASSERT_EQ(r.error_rows.size(), whole.error_rows.size());
      EXPECT_EQ(r.error_rows.back().errors.procrustes, whole.error_rows.back().errors.procrustes);
      seen.push_back({r.condition, r.run});
    }
  }
  EXPECT_EQ(seen.size(), 6u);  // each job in exactly one shard
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::unique(seen.begin(), seen.end()), seen.end());
}

}  // namespace
}  // namespace bodyschema::experiment
