// The paper's findings as data: each claim, the conditions it needs, and a
// function that measures it on this run's results and computes a verdict
// from named thresholds. No verdict or number is written by hand.
#ifndef BODYSCHEMA_SRC_REPORT_FINDINGS_HPP_
#define BODYSCHEMA_SRC_REPORT_FINDINGS_HPP_

#include <string>
#include <vector>

#include "report/statistics.hpp"

namespace bodyschema::report {

enum class Verdict { kAgrees, kPartlyAgrees, kDisagrees, kNotMeasured };

struct FindingOutcome {
  Verdict verdict = Verdict::kNotMeasured;
  std::string ours;    // what this run measured, with its numbers
  std::string reason;  // why it agrees or not (no uncomputed numbers)
};

struct Finding {
  std::string claim;                    // the paper's statement and its figure
  std::vector<std::string> conditions;  // all must have been run
  FindingOutcome (*evaluate)(const ExperimentSummary& summary) = nullptr;
};

// The thresholds behind the verdicts.
struct FindingThresholds {
  // a curve has settled once its mean e_r stays within this of its final value
  static constexpr double kSettleAbsolute = 0.05;
  static constexpr double kSettleRelative = 0.1;  // of the final value
  // "about the same value": final means within this fraction of their mean
  static constexpr double kSameValueFraction = 0.25;
  // the quadruped's e_r at 10,000 steps, the paper's figure and how close
  static constexpr double kQuadrupedTarget = 0.2;
  static constexpr double kQuadrupedTolerance = 0.1;
  // "high until 5,000 steps": e_r at 5,000 at least this times e_r at 10,000
  static constexpr double kHighFirstRatio = 1.2;
  // "placed too far away": estimated distance from the centroid over the true one
  static constexpr double kTooFarRatio = 1.2;
};

// The paper's statements of section 3, in the report's order.
const std::vector<Finding>& PaperFindings();

// "Agrees", "Partly agrees", "Does not agree", "-".
std::string VerdictName(Verdict verdict);
// The verdict cell: "**Agrees**: reason" (or the name alone without a reason).
std::string VerdictCell(const FindingOutcome& outcome);

}  // namespace bodyschema::report

#endif  // BODYSCHEMA_SRC_REPORT_FINDINGS_HPP_
