#include "core/lag_diagnostics.hpp"

namespace bodyschema::internal {

void CountLagDiagnostics(const LagSearchResult& lags, int max_lag, int64_t searched_pairs,
                         LagDiagnostics* counts) {
  const int n = lags.num_sensors;
  ++counts->updates;
  counts->pair_updates += searched_pairs;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j;
      if (i == j || !lags.valid[ij]) continue;
      ++counts->measured;
      switch (ClassifyPeak(lags.tdoa[ij], lags.peak_correlation[ij], max_lag)) {
        case PeakKind::kOnEdge: ++counts->on_edge; break;
        case PeakKind::kWeak: ++counts->weak; break;
        case PeakKind::kInRange: break;
      }
    }
  }
}

}  // namespace bodyschema::internal
