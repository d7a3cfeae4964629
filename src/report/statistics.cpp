#include "report/statistics.hpp"

#include <cmath>

#include "report/document.hpp"

namespace bodyschema::report {

Curve MakeCurve(const std::vector<const experiment::RunResult*>& runs) {
  Curve curve;
  if (runs.empty()) return curve;
  for (size_t k = 0; k < runs[0]->error_rows.size(); ++k) {
    std::vector<double> relative, procrustes;
    for (const experiment::RunResult* r : runs) {
      const experiment::ErrorRow& row = r->error_rows[k];
      if (!row.errors.valid) continue;
      relative.push_back(row.errors.relative);
      procrustes.push_back(row.errors.procrustes);
    }
    curve.steps.push_back(runs[0]->error_rows[k].step);
    curve.relative.push_back(Summarise(relative));
    curve.procrustes.push_back(Summarise(procrustes));
  }
  return curve;
}

int64_t SettlingStep(const Curve& curve, double absolute_band, double relative_band) {
  if (curve.steps.empty()) return 0;
  const double final_value = curve.relative.back().mean;
  const double band = absolute_band + relative_band * std::abs(final_value);
  int64_t step = curve.steps.back();
  for (size_t k = curve.steps.size(); k-- > 0;) {
    if (curve.relative[k].count == 0 || std::abs(curve.relative[k].mean - final_value) > band) {
      break;
    }
    step = curve.steps[k];
  }
  return step;
}

std::vector<const experiment::RunResult*> RunsOf(const std::vector<experiment::RunResult>& runs,
                                                 const std::string& condition,
                                                 EstimatorMethod method) {
  std::vector<const experiment::RunResult*> out;
  for (const experiment::RunResult& r : runs) {
    if (r.condition == condition && r.method == method) out.push_back(&r);
  }
  return out;
}

const experiment::RunResult* ExperimentSummary::FirstRun(const std::string& condition) const {
  const auto runs = RunsOf(results->runs, condition, primary);
  return runs.empty() ? nullptr : runs.front();
}

ExperimentSummary SummariseExperiment(const experiment::ExperimentResults& results) {
  ExperimentSummary summary;
  summary.results = &results;
  summary.methods = results.options.methods;
  if (summary.methods.empty()) summary.methods = {EstimatorMethod::kPaper};
  summary.primary = summary.methods.front();
  for (const experiment::Condition& c : results.options.conditions) {
    for (EstimatorMethod method : summary.methods) {
      summary.method_curves[method][c.name] = MakeCurve(RunsOf(results.runs, c.name, method));
    }
    summary.conditions[c.name] = &c;
  }
  summary.curves = summary.method_curves[summary.primary];
  return summary;
}

std::string MeanSdText(const MeanSd& m) {
  if (m.count == 0) return "n/a";
  return Fixed(m.mean) + " ± " + Fixed(m.sd);
}

}  // namespace bodyschema::report
