// Statistics of the report against values worked out by hand.
#include "report/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace bodyschema::report {
namespace {

TEST(Summarise, MeanAndSampleStandardDeviation) {
  const MeanSd m = Summarise({2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0});
  EXPECT_EQ(m.count, 8);
  EXPECT_DOUBLE_EQ(m.mean, 5.0);
  EXPECT_DOUBLE_EQ(m.sd, std::sqrt(32.0 / 7.0));
  EXPECT_EQ(Summarise({3.0}).sd, 0.0);
  EXPECT_EQ(Summarise({}).count, 0);
}

experiment::RunResult RunEvery100Steps(const std::string& condition, std::vector<double> relative) {
  experiment::RunResult r;
  r.condition = condition;
  for (size_t k = 0; k < relative.size(); ++k) {
    experiment::ErrorRow row;
    row.step = static_cast<int64_t>(100 * k);
    row.errors.valid = relative[k] >= 0.0;  // -1: no estimate yet
    row.errors.relative = relative[k];
    row.errors.procrustes = relative[k] / 2;
    r.error_rows.push_back(row);
  }
  return r;
}

TEST(MakeCurve, AveragesOverRunsSkippingStepsWithoutAnEstimate) {
  const std::vector<experiment::RunResult> runs = {RunEvery100Steps("a", {-1, 0.4, 0.2}), RunEvery100Steps("b", {9, 9, 9}),
                                                   RunEvery100Steps("a", {-1, -1, 0.4})};
  const Curve curve = MakeCurve(RunsOf(runs, "a"));
  EXPECT_EQ(curve.steps, (std::vector<int64_t>{0, 100, 200}));
  EXPECT_EQ(curve.relative[0].count, 0);
  EXPECT_EQ(curve.relative[1].count, 1);
  EXPECT_DOUBLE_EQ(curve.relative[1].mean, 0.4);
  EXPECT_DOUBLE_EQ(curve.relative[2].mean, 0.3);
  EXPECT_DOUBLE_EQ(curve.procrustes[2].mean, 0.15);
  EXPECT_EQ(curve.IndexAt(200), 2);
  EXPECT_EQ(curve.IndexAt(150), -1);
}

TEST(SettlingStep, FirstStepFromWhichTheCurveStaysInItsBand) {
  // final 0.1, band 0.05 + 10% of 0.1 = 0.06: 0.2 is out, 0.15 and below in
  const std::vector<experiment::RunResult> runs = {RunEvery100Steps("a", {0.9, 0.2, 0.15, 0.3, 0.12, 0.1})};
  EXPECT_EQ(SettlingStep(MakeCurve(RunsOf(runs, "a")), 0.05, 0.1), 400);
  const std::vector<experiment::RunResult> flat = {RunEvery100Steps("a", {0.1, 0.1, 0.1})};
  EXPECT_EQ(SettlingStep(MakeCurve(RunsOf(flat, "a")), 0.05, 0.1), 0);
  // a step without an estimate breaks the settled stretch
  const std::vector<experiment::RunResult> gap = {RunEvery100Steps("a", {-1, 0.1, 0.1})};
  EXPECT_EQ(SettlingStep(MakeCurve(RunsOf(gap, "a")), 0.05, 0.1), 100);
  EXPECT_EQ(SettlingStep(Curve{}, 0.05, 0.1), 0);
}

}  // namespace
}  // namespace bodyschema::report
