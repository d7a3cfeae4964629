// The estimator's lag diagnostics stage (LagDiagnostics, estimator.hpp):
// how each update's lag search went, counted over the run.
#ifndef BODYSCHEMA_SRC_CORE_LAG_DIAGNOSTICS_HPP_
#define BODYSCHEMA_SRC_CORE_LAG_DIAGNOSTICS_HPP_


#include "bodyschema/estimator.hpp"
#include "bodyschema/lag_search.hpp"
#include "core/measured_pairs.hpp"

namespace bodyschema::internal {

// A measured pair's peak: inside the lag range; on its edge (|dT| = T > 0:
// the lag is T or more, its size unknown); or weak (its correlation below 0:
// anti-correlated at every lag). The robust method leaves the last two out
// of its averages; the diagnostics count them.
enum class PeakKind { kInRange, kOnEdge, kWeak };
inline PeakKind ClassifyPeak(int tdoa, double peak_correlation, int max_lag) {
  if (max_lag > 0 && (tdoa == max_lag || tdoa == -max_lag)) return PeakKind::kOnEdge;
  if (peak_correlation < 0.0) return PeakKind::kWeak;
  return PeakKind::kInRange;
}

// Adds one update's lags (every pair's, or the candidates': MeasuredLags),
// searched over [-max_lag, max_lag], to `counts`; searched_pairs: the ordered
// pairs searched (n (n - 1), or the candidates').
void CountLagDiagnostics(const MeasuredLags& lags, int max_lag, int64_t searched_pairs,
                         LagDiagnostics* counts);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_LAG_DIAGNOSTICS_HPP_
