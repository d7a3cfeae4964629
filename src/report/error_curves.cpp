// Means and spreads of error curves.
#include "report/error_curves.hpp"

#include <cmath>

namespace bodyschema::report {

MeanSd Summarise(const std::vector<double>& values) {
  MeanSd m;
  m.count = static_cast<int>(values.size());
  if (values.empty()) return m;
  for (double v : values) m.mean += v / m.count;
  if (m.count > 1) {
    double sum = 0.0;
    for (double v : values) sum += (v - m.mean) * (v - m.mean);
    m.sd = std::sqrt(sum / (m.count - 1));
  }
  return m;
}

int Curve::IndexAt(int64_t step) const {
  for (size_t k = 0; k < steps.size(); ++k) {
    if (steps[k] == step) return static_cast<int>(k);
  }
  return -1;
}

Curve CurveOfRun(const std::vector<ErrorAtStep>& points) {
  Curve curve;
  for (const ErrorAtStep& point : points) {
    curve.steps.push_back(point.step);
    const SchemaErrors& e = point.errors;
    curve.relative.push_back(e.valid ? MeanSd{e.relative, 0.0, 1} : MeanSd{});
    curve.procrustes.push_back(e.valid ? MeanSd{e.procrustes, 0.0, 1} : MeanSd{});
  }
  return curve;
}

}  // namespace bodyschema::report
