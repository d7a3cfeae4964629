// The iterations weighted SMACOF and its sparse form share: Guttman
// transforms until the weighted stress stops falling. Internal.
#ifndef BODYSCHEMA_SRC_CORE_GUTTMAN_LOOP_HPP_
#define BODYSCHEMA_SRC_CORE_GUTTMAN_LOOP_HPP_

#include <Eigen/Dense>
#include <algorithm>

#include "bodyschema/mapping.hpp"
#include "bodyschema/smacof.hpp"

namespace bodyschema::internal {

// `transform(x)`: the next positions, X <- V^+ B(X) X; `stress_of(x)`: sigma.
// Stops when an iteration lowers sigma by less than the options' relative
// tolerance, or after max_iterations; keeps the best positions (majorisation
// never increases sigma; rounding may, by a hair). False, with `result`
// kFailed, on a value that is not finite.
template <typename Transform, typename StressOf>
bool GuttmanLoop(const SmacofOptions& options, const Transform& transform,
                 const StressOf& stress_of, Eigen::MatrixXd* x, SmacofReport* report,
                 MappingResult* result) {
  double stress = stress_of(*x);
  if (report) report->stress.push_back(stress);
  int iteration = 0;
  bool converged = stress == 0.0;
  while (!converged && iteration < options.max_iterations) {
    const Eigen::MatrixXd next = transform(*x);
    if (!next.allFinite()) {
      result->status = MappingStatus::kFailed;
      result->message = "SMACOF: an iteration gave a value that is not finite";
      return false;
    }
    const double next_stress = stress_of(next);
    ++iteration;
    if (report) report->stress.push_back(next_stress);
    if (next_stress <= stress) *x = next;
    converged = !(stress - next_stress > options.relative_tolerance * stress);
    stress = std::min(stress, next_stress);
  }
  if (report) {
    report->iterations = iteration;
    report->converged = converged;
  }
  return true;
}

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_GUTTMAN_LOOP_HPP_
