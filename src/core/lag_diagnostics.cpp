#include "core/lag_diagnostics.hpp"

#include <cstdlib>

namespace bodyschema::internal {

void CountLagDiagnostics(const LagSearchResult& lags, int max_lag, LagDiagnostics* counts) {
  const int n = lags.num_sensors;
  ++counts->updates;
  counts->pair_updates += static_cast<int64_t>(n) * (n - 1);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j;
      if (i == j || !lags.valid[ij]) continue;
      ++counts->measured;
      if (max_lag > 0 && std::abs(lags.tdoa[ij]) == max_lag) {
        ++counts->on_edge;
      } else if (lags.peak_correlation[ij] < 0.0) {  // anti-correlated at every lag
        ++counts->weak;
      }
    }
  }
}

}  // namespace bodyschema::internal
