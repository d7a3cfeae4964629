// The paper's pair statistics: eq. (7) on |dT| and on R, per ordered pair,
// and the bias-corrected, symmetrised averages as dissimilarities.
#include <cmath>

#include "core/measured_pairs.hpp"
#include "core/pair_statistics.hpp"

namespace bodyschema::internal {
namespace {

// 1 - (1 - lambda)^count: the weight an EMA started at zero has accumulated.
double AccumulatedWeight(double lambda, int64_t count) {
  if (count <= 0) return 0.0;
  if (lambda >= 1.0) return 1.0;
  return -std::expm1(static_cast<double>(count) * std::log1p(-lambda));
}

class PaperStatistics final : public PairStatistics {
 public:
  void Update(const MeasuredUpdate& update, EstimatorState* state) const override {
    // only where the pair was measured
    const double lambda = state->options.rate;
    ForEachMeasuredPair(update.lags, [&](size_t ij, int tdoa, double peak) {
      state->tdoa_average[ij] = (1.0 - lambda) * state->tdoa_average[ij] + lambda * std::abs(tdoa);
      state->correlation_average[ij] =
          (1.0 - lambda) * state->correlation_average[ij] + lambda * peak;
      ++state->valid_count[ij];
    });
  }

  Dissimilarities CurrentDissimilarities(const EstimatorState& state) const override {
    const int n = state.num_sensors;
    const double lambda = state.options.rate;
    Dissimilarities d = NoneKnown(n);
    // c of the last count seen: most pairs share one count (measured in every
    // update), and at thousands of sensors the n^2 expm1/log1p calls would
    // cost more than the mapping
    int64_t cached_count = -1;
    double cached_weight = 0.0;
    auto weight_of = [&](int64_t count) {
      if (count != cached_count) {
        cached_count = count;
        cached_weight = AccumulatedWeight(lambda, count);
      }
      return cached_weight;
    };
    // D_ij = (F_ij / c_ij + F_ji / c_ji) / 2 over the measured orders
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const size_t ij = static_cast<size_t>(i) * n + j, ji = static_cast<size_t>(j) * n + i;
        double sum = 0.0;
        int terms = 0;
        for (size_t e : {ij, ji}) {
          const double weight = weight_of(state.valid_count[e]);
          if (weight > 0.0) {
            sum += state.tdoa_average[e] / weight;
            ++terms;
          }
        }
        if (terms == 0) continue;
        d.values(i, j) = d.values(j, i) = sum / terms;
        d.weights[ij] = d.weights[ji] =
            static_cast<double>(state.valid_count[ij] + state.valid_count[ji]);
        d.known[ij] = d.known[ji] = 1;
      }
    }
    return d;
  }

  void SnapshotStatistics(const EstimatorState& state, Matrix* lag,
                          Matrix* correlation) const override {
    lag->rows = lag->cols = correlation->rows = correlation->cols = state.num_sensors;
    lag->data = state.tdoa_average;
    correlation->data = state.correlation_average;
  }

  void Check(const EstimatorState& s) const override {
    // |dT| <= T and |R| <= 1, so their averages are too (up to rounding)
    const size_t n = s.num_sensors;
    for (size_t ij = 0; ij < n * n; ++ij) {
      const bool diagonal = ij % (n + 1) == 0;
      const double f = s.tdoa_average[ij], r = s.correlation_average[ij];
      if (!(f >= 0.0 && f <= s.options.max_lag * (1.0 + 1e-9)) || (diagonal && f != 0.0)) {
        Inconsistent("tdoa_average out of range");
      }
      if (!(std::abs(r) <= 1.0 + 1e-9) || (diagonal && r != 0.0)) {
        Inconsistent("correlation_average out of range");
      }
    }
  }
};

}  // namespace

std::unique_ptr<PairStatistics> CreatePaperStatistics() {
  return std::make_unique<PaperStatistics>();
}

}  // namespace bodyschema::internal
