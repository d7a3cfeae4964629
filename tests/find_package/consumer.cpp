// Estimates a 4-sensor layout from delayed copies and prints the lag found.
#include <bodyschema/bodyschema.hpp>

#include <cmath>
#include <iostream>

int main() {
  bodyschema::EstimatorOptions options = bodyschema::EstimatorOptions::Khepera();
  bodyschema::TdoaEstimator estimator(4, options);
  const int delays[4] = {0, 5, 9, 14};
  for (int t = 0; t < 400; ++t) {
    double row[4];
    for (int i = 0; i < 4; ++i) row[i] = std::sin(0.05 * (t - delays[i])) + std::sin(0.17 * (t - delays[i]));
    estimator.AddSample(row);
  }
  const bodyschema::Snapshot snapshot = estimator.TakeSnapshot();
  std::cout << "updates " << snapshot.updates << " lag01 " << estimator.last_lag_search().tdoa[1]
            << "\n";
  return estimator.last_lag_search().tdoa[1] == -5 ? 0 : 1;
}
