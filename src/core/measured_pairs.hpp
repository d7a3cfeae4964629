// The ordered pairs an update measured, walked once: over the candidate
// pairs' list when the update searched one (EstimatorOptions::nearest_pairs),
// so that the statistics' work per update goes with n K, not n^2. Internal.
#ifndef BODYSCHEMA_SRC_CORE_MEASURED_PAIRS_HPP_
#define BODYSCHEMA_SRC_CORE_MEASURED_PAIRS_HPP_

#include <cstddef>
#include <span>

#include "bodyschema/lag_search.hpp"

namespace bodyschema::internal {

// One update's lags: every pair's (n x n, `all`) or a list's, entry k of
// `listed` the lag of ordered pair `pairs[k]` (candidate pairs: no n x n
// result is kept, at thousands of sensors it was 218 MB).
struct MeasuredLags {
  int num_sensors = 0;
  const LagSearchResult* all = nullptr;
  std::span<const SensorPair> pairs;
  const PairLagResult* listed = nullptr;

  static MeasuredLags Every(const LagSearchResult& lags) {
    return {lags.num_sensors, &lags, {}, nullptr};
  }
  static MeasuredLags Listed(int n, std::span<const SensorPair> pairs, const PairLagResult& lags) {
    return {n, nullptr, pairs, &lags};
  }
};

// Calls visit(ij, tdoa, peak_correlation) for each ordered pair ij = i * n +
// j, i != j, that `lags` holds as measured, with its dT (samples) and R
// (eqs. 3-6). Each pair's statistics are its own, so the order of the walk
// leaves the bits alone.
template <typename Visit>
void ForEachMeasuredPair(const MeasuredLags& lags, Visit visit) {
  const size_t n = static_cast<size_t>(lags.num_sensors);
  if (lags.listed) {
    for (size_t k = 0; k < lags.pairs.size(); ++k) {
      if (!lags.listed->valid[k]) continue;
      const SensorPair& p = lags.pairs[k];
      visit(static_cast<size_t>(p.i) * n + static_cast<size_t>(p.j), lags.listed->tdoa[k],
            lags.listed->peak_correlation[k]);
    }
    return;
  }
  const LagSearchResult& m = *lags.all;
  for (size_t ij = 0; ij < n * n; ++ij) {
    if (m.valid[ij] && ij % (n + 1) != 0) visit(ij, m.tdoa[ij], m.peak_correlation[ij]);
  }
}

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_MEASURED_PAIRS_HPP_
