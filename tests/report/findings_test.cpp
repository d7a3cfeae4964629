// The findings' verdicts follow from the numbers and the named thresholds.
#include "report/document.hpp"
#include "report/findings.hpp"

#include <gtest/gtest.h>


namespace bodyschema::report {
namespace {

using experiment::Condition;
using experiment::ExperimentResults;
using experiment::RunResult;

// The report reads conditions as plain data; these are the paper's, written out.
std::vector<Condition> Conditions() {
  const EstimatorOptions k = EstimatorOptions::Khepera(), q = EstimatorOptions::Quadruped();
  return {{"rotate", "(a) rotation", "khepera-rotate", "khepera", k},
          {"random", "(b) random", "khepera-random", "khepera", k},
          {"avoid", "(c) obstacle avoidance", "khepera-avoid", "khepera", k},
          {"quadruped", "(d) quadruped walking", "quadruped-walk", "quadruped", q}};
}

// One run of `condition` whose e_r takes `relative` at steps 0, 1000, 2000, ...
RunResult RunOfRelativeErrors(const std::string& condition, const std::vector<double>& relative) {
  RunResult r;
  r.condition = condition;
  r.run = 1;
  for (size_t k = 0; k < relative.size(); ++k) {
    experiment::ErrorRow row;
    row.step = static_cast<int64_t>(1000 * k);
    row.errors.valid = true;
    row.errors.relative = relative[k];
    row.errors.procrustes = relative[k];
    r.error_rows.push_back(row);
  }
  return r;
}

ExperimentResults Khepera(std::vector<double> rotate, std::vector<double> random,
                          std::vector<double> avoid) {
  ExperimentResults results;
  for (const auto& c : Conditions()) {
    if (c.robot == "khepera") results.options.conditions.push_back(c);
  }
  results.runs = {RunOfRelativeErrors("rotate", rotate), RunOfRelativeErrors("random", random), RunOfRelativeErrors("avoid", avoid)};
  return results;
}

FindingOutcome Evaluate(const ExperimentResults& results, size_t finding) {
  return PaperFindings()[finding].evaluate(SummariseExperiment(results));
}

TEST(PaperFindings, RotationFirstAndRandomLikeAvoidanceAgreeWhenTheNumbersDo) {
  const ExperimentResults results =
      Khepera({0.5, 0.05, 0.05, 0.05}, {0.9, 0.5, 0.2, 0.12}, {0.9, 0.6, 0.3, 0.13});
  const FindingOutcome first = Evaluate(results, 0);
  EXPECT_EQ(first.verdict, Verdict::kAgrees);
  EXPECT_NE(first.ours.find("at step 1000 for rotation, 3000 for random, 3000 for avoidance"),
            std::string::npos) << first.ours;
  const FindingOutcome alike = Evaluate(results, 1);
  EXPECT_EQ(alike.verdict, Verdict::kAgrees) << alike.ours;
  EXPECT_EQ(VerdictCell(alike), "**Agrees**.");
}

TEST(PaperFindings, VerdictsTurnWithTheNumbers) {
  // rotation settles last; random and avoidance far apart but both above rotation
  const ExperimentResults results =
      Khepera({0.9, 0.8, 0.5, 0.05}, {0.2, 0.2, 0.2, 0.2}, {0.6, 0.6, 0.6, 0.6});
  EXPECT_EQ(Evaluate(results, 0).verdict, Verdict::kDisagrees);
  const FindingOutcome alike = Evaluate(results, 1);
  EXPECT_EQ(alike.verdict, Verdict::kPartlyAgrees);
  EXPECT_NE(alike.reason.find("end apart"), std::string::npos);
  // neither alike nor above rotation
  const ExperimentResults worse =
      Khepera({0.9, 0.9, 0.9, 0.9}, {0.2, 0.2, 0.2, 0.2}, {0.6, 0.6, 0.6, 0.6});
  EXPECT_EQ(Evaluate(worse, 1).verdict, Verdict::kDisagrees);
}

TEST(PaperFindings, ShortQuadrupedRunsAreNotMeasured) {
  ExperimentResults results;
  for (const auto& c : Conditions()) {
    if (c.name == "quadruped") results.options.conditions.push_back(c);
  }
  results.runs = {RunOfRelativeErrors("quadruped", {0.9, 0.8, 0.7})};  // to step 2000 only
  const FindingOutcome outcome = Evaluate(results, 2);
  EXPECT_EQ(outcome.verdict, Verdict::kNotMeasured);
  EXPECT_EQ(VerdictCell(outcome), "-");
  // long enough: 0.6 at 5,000 and 0.25 at 10,000 agrees (within 0.1 of 0.2)
  std::vector<double> curve(11, 0.6);
  for (size_t k = 6; k < curve.size(); ++k) curve[k] = 0.25;
  results.runs = {RunOfRelativeErrors("quadruped", curve)};
  EXPECT_EQ(Evaluate(results, 2).verdict, Verdict::kAgrees);
  curve[10] = 0.45;  // still high first, but far from 0.2
  results.runs = {RunOfRelativeErrors("quadruped", curve)};
  EXPECT_EQ(Evaluate(results, 2).verdict, Verdict::kPartlyAgrees);
}

TEST(Fixed, RoundsAndNeverPrintsMinusZero) {
  EXPECT_EQ(Fixed(0.12345), "0.123");
  EXPECT_EQ(Fixed(-0.0001), "0.000");
  EXPECT_EQ(Fixed(2.5, 0), "2");
}

}  // namespace
}  // namespace bodyschema::report
