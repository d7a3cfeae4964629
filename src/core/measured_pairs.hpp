// The ordered pairs an update measured, walked once: over the candidate
// pairs' list when the update searched one (EstimatorOptions::nearest_pairs),
// so that the statistics' work per update goes with n K, not n^2. Internal.
#ifndef BODYSCHEMA_SRC_CORE_MEASURED_PAIRS_HPP_
#define BODYSCHEMA_SRC_CORE_MEASURED_PAIRS_HPP_

#include <cstddef>
#include <span>

#include "bodyschema/lag_search.hpp"

namespace bodyschema::internal {

// Calls visit(ij) for each entry ij = i * n + j, i != j, that `lags` holds
// as measured: among `searched` (the pairs the update searched; every other
// entry is unmeasured) or, with none listed, among all n^2. Each pair's
// statistics are its own, so the order of the walk leaves the bits alone.
template <typename Visit>
void ForEachMeasuredPair(const LagSearchResult& lags, std::span<const SensorPair> searched,
                         Visit visit) {
  const size_t n = static_cast<size_t>(lags.num_sensors);
  if (!searched.empty()) {
    for (const SensorPair& p : searched) {
      const size_t ij = static_cast<size_t>(p.i) * n + static_cast<size_t>(p.j);
      if (lags.valid[ij]) visit(ij);
    }
    return;
  }
  for (size_t ij = 0; ij < n * n; ++ij) {
    if (lags.valid[ij] && ij % (n + 1) != 0) visit(ij);
  }
}

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_MEASURED_PAIRS_HPP_
