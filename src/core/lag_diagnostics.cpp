#include "core/lag_diagnostics.hpp"

#include "core/measured_pairs.hpp"

namespace bodyschema::internal {

void CountLagDiagnostics(const LagSearchResult& lags, int max_lag, int64_t searched_pairs,
                         std::span<const SensorPair> searched, LagDiagnostics* counts) {
  ++counts->updates;
  counts->pair_updates += searched_pairs;
  ForEachMeasuredPair(lags, searched, [&](size_t ij) {
    ++counts->measured;
    switch (ClassifyPeak(lags.tdoa[ij], lags.peak_correlation[ij], max_lag)) {
      case PeakKind::kOnEdge:
        ++counts->on_edge;
        break;
      case PeakKind::kWeak:
        ++counts->weak;
        break;
      case PeakKind::kInRange:
        break;
    }
  });
}

}  // namespace bodyschema::internal
