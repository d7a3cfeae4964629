#include "core/lag_diagnostics.hpp"

#include "core/measured_pairs.hpp"

namespace bodyschema::internal {

void CountLagDiagnostics(const MeasuredLags& lags, int max_lag, int64_t searched_pairs,
                         LagDiagnostics* counts) {
  ++counts->updates;
  counts->pair_updates += searched_pairs;
  ForEachMeasuredPair(lags, [&](size_t /*ij*/, int tdoa, double peak) {
    ++counts->measured;
    switch (ClassifyPeak(tdoa, peak, max_lag)) {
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
