// Lag steadiness per pair: pairs on one rigid part keep a steady lag.
#include "core/part_statistics.hpp"

#include <algorithm>
#include <cmath>

#include "core/measured_pairs.hpp"
#include "core/pair_statistics.hpp"

namespace bodyschema::internal {

void UpdatePartStatistics(const LagSearchResult& lags, std::span<const SensorPair> searched,
                          EstimatorState* state) {
  // every measured lag, whatever the method makes of it: the same statistic
  // for both methods (its running mean as the robust method's, unclipped)
  const double lambda = state->options.rate;
  ForEachMeasuredPair(lags, searched, [&](size_t ij) {
    const double x = std::abs(static_cast<double>(lags.tdoa[ij]));
    int64_t& count = state->part_count[ij];
    double& mean = state->part_lag_mean[ij];
    double& spread = state->part_lag_spread[ij];
    if (count == 0) {
      mean = x;
    } else {
      const double rate = std::max(1.0 / static_cast<double>(count + 1), lambda);
      spread += rate * (std::abs(x - mean) - spread);
      mean += rate * (x - mean);
    }
    ++count;
  });
}

Matrix PartLagSpread(const EstimatorState& state) {
  // a pair never measured is no evidence of a rigid link: the largest spread
  const int n = state.num_sensors;
  Matrix spread(n, n);
  std::vector<char> measured(static_cast<size_t>(n) * n, 0);
  double largest = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j, ji = static_cast<size_t>(j) * n + i;
      double sum = 0.0;
      int orders = 0;
      for (size_t e : {ij, ji}) {
        if (state.part_count[e] > 0) sum += state.part_lag_spread[e], ++orders;
      }
      if (orders == 0) continue;
      spread(i, j) = spread(j, i) = sum / orders;
      measured[ij] = measured[ji] = 1;
      largest = std::max(largest, sum / orders);
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j && !measured[static_cast<size_t>(i) * n + j]) spread(i, j) = largest;
    }
  }
  return spread;
}

void CheckPairCounts(const EstimatorState& s) {
  const size_t n = s.num_sensors;
  const double limit = s.options.searched_lag() * (1.0 + 1e-9);
  for (size_t ij = 0; ij < n * n; ++ij) {
    const bool diagonal = ij % (n + 1) == 0;
    const int64_t count = s.valid_count[ij];
    if (count < 0 || count > s.updates || (diagonal && count != 0)) {
      Inconsistent("valid_count out of range");
    }
    const int64_t parts = s.part_count[ij];
    const double mean = s.part_lag_mean[ij], spread = s.part_lag_spread[ij];
    if (parts < 0 || parts > s.updates || (diagonal && parts != 0) ||
        !(mean >= 0.0 && mean <= limit) || !(spread >= 0.0 && spread <= limit) ||
        (parts == 0 && (mean != 0.0 || spread != 0.0))) {
      Inconsistent("part statistics out of range");
    }
  }
}

}  // namespace bodyschema::internal
