// The dense Levenberg-Marquardt loop the test references share: every
// unknown at once, the normal equations formed whole, Marquardt's damping.
#ifndef BODYSCHEMA_TESTS_SUPPORT_DENSE_LEVENBERG_MARQUARDT_HPP_
#define BODYSCHEMA_TESTS_SUPPORT_DENSE_LEVENBERG_MARQUARDT_HPP_

#include <Eigen/Dense>

namespace bodyschema::testing {

// Minimises cost(x) from `x`. Each iteration, linearise(x, &jacobian,
// &residual) gives the residuals' (weighted) Jacobian and the residuals
// (a row per cell); the step solves (J^T J + lambda diag(J^T J)) s = J^T r,
// and moved(x, s) is the trial point. A trial that lowers the cost is taken
// (lambda / 3), else lambda x 4; it stops when a taken step lowers the cost
// by less than 1e-13 of it, when lambda passes 1e12, or after
// max_iterations.
template <typename Parameters, typename Cost, typename Linearise, typename Moved>
Parameters DenseLevenbergMarquardt(Parameters x, int max_iterations, Cost cost, Linearise linearise,
                                   Moved moved) {
  double current = cost(x), lambda = 1e-3;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    Eigen::MatrixXd jacobian;
    Eigen::VectorXd residual;
    linearise(x, &jacobian, &residual);
    const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
    const Eigen::VectorXd gradient = jacobian.transpose() * residual;
    bool improved = false;
    while (lambda < 1e12 && !improved) {
      Eigen::MatrixXd damped = normal;
      damped.diagonal() *= 1.0 + lambda;
      damped.diagonal().array() += 1e-30;
      const Parameters trial = moved(x, damped.ldlt().solve(gradient));
      const double trial_cost = cost(trial);
      if (trial_cost < current) {
        improved = (current - trial_cost) > 1e-13 * current;
        x = trial;
        current = trial_cost;
        lambda /= 3.0;
        if (!improved) return x;
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) break;
  }
  return x;
}

}  // namespace bodyschema::testing

#endif  // BODYSCHEMA_TESTS_SUPPORT_DENSE_LEVENBERG_MARQUARDT_HPP_
