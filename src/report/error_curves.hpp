// The report's error curves: per step the mean and spread of both errors
// over runs, and what a figure calls each curve. Plain data, for the
// experiment's report and an estimate's alike.
#ifndef BODYSCHEMA_SRC_REPORT_ERROR_CURVES_HPP_
#define BODYSCHEMA_SRC_REPORT_ERROR_CURVES_HPP_

#include <cstdint>
#include <string>
#include <vector>

#include "bodyschema/error_measures.hpp"

namespace bodyschema::report {

// Mean and sample standard deviation (n - 1) of `count` values; sd 0 for
// fewer than two, mean 0 for none.
struct MeanSd {
  double mean = 0.0, sd = 0.0;
  int count = 0;
};
MeanSd Summarise(const std::vector<double>& values);

// Mean and s.d. over runs at each step of an error curve (one run: its
// values, s.d. 0); runs without an estimate at a step (before the first
// update) are left out of that step's statistics.
struct Curve {
  std::vector<int64_t> steps;
  std::vector<MeanSd> relative, procrustes;
  // the index of the step equal to `step`, or -1
  int IndexAt(int64_t step) const;
};
// One run's error curve (an estimate's history).
Curve CurveOfRun(const std::vector<ErrorAtStep>& points);

// A curve's name in data files ("rotation") and its label in a key
// ("(a) rotation").
struct CurveLabel {
  std::string name;
  std::string label;
};

}  // namespace bodyschema::report

#endif  // BODYSCHEMA_SRC_REPORT_ERROR_CURVES_HPP_
