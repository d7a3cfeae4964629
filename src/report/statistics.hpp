// Statistics over the runs of the experiment: means and spreads per step,
// when a curve settles. Plain functions of the results, unit-tested.
#ifndef BODYSCHEMA_SRC_REPORT_STATISTICS_HPP_
#define BODYSCHEMA_SRC_REPORT_STATISTICS_HPP_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "experiment/results.hpp"
#include "report/error_curves.hpp"

namespace bodyschema::report {

Curve MakeCurve(const std::vector<const experiment::RunResult*>& runs);

// The first step from which the mean e_r stays within
// absolute_band + relative_band * |final value| of its final value; the last
// step when it never settles, 0 for an empty curve.
int64_t SettlingStep(const Curve& curve, double absolute_band, double relative_band);

// "0.123 ± 0.045" (Fixed), "n/a" for no values.
std::string MeanSdText(const MeanSd& m);

// The runs of one condition with one method, in run order.
std::vector<const experiment::RunResult*> RunsOf(const std::vector<experiment::RunResult>& runs,
                                                 const std::string& condition,
                                                 EstimatorMethod method = EstimatorMethod::kPaper);

// The results with their curves, by condition name. The primary method is
// the first that ran (the paper's, unless only the robust one did): the
// paper's figures and statements are about it.
struct ExperimentSummary {
  const experiment::ExperimentResults* results = nullptr;
  std::vector<EstimatorMethod> methods;
  EstimatorMethod primary = EstimatorMethod::kPaper;
  std::map<std::string, Curve> curves;  // the primary method's
  std::map<EstimatorMethod, std::map<std::string, Curve>> method_curves;
  std::map<std::string, const experiment::Condition*> conditions;
  bool has(const std::string& condition) const { return conditions.count(condition) > 0; }
  // the primary method's first run of a condition, or nullptr
  const experiment::RunResult* FirstRun(const std::string& condition) const;
};
ExperimentSummary SummariseExperiment(const experiment::ExperimentResults& results);

}  // namespace bodyschema::report

#endif  // BODYSCHEMA_SRC_REPORT_STATISTICS_HPP_
