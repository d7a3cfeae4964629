// Steadiness per pair: pairs on one rigid part keep a steady lag and a
// steady correlation.
#include "core/part_statistics.hpp"

#include <algorithm>
#include <cmath>

#include "core/activation_statistics.hpp"
#include "core/flat_variance.hpp"
#include "core/measured_pairs.hpp"
#include "core/pair_statistics.hpp"

namespace bodyschema::internal {

namespace {

// The running mean of the first 1 / lambda, then eq. (7)'s rate, and the
// running mean absolute deviation about it.
void AddToRunningSpread(double x, double lambda, int64_t* count, double* mean, double* spread) {
  if (*count == 0) {
    *mean = x;
  } else {
    const double rate = std::max(1.0 / static_cast<double>(*count + 1), lambda);
    *spread += rate * (std::abs(x - *mean) - *spread);
    *mean += rate * (x - *mean);
  }
  ++*count;
}

// The mean over the measured orders of each pair of `spread`, the largest of
// those for a pair never measured.
Matrix SymmetricSpread(const std::vector<int64_t>& count, const std::vector<double>& spread,
                       int n) {
  Matrix result(n, n);
  if (count.empty()) return result;  // a method that measures none (no lags): zeros
  std::vector<char> measured(static_cast<size_t>(n) * n, 0);
  double largest = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j, ji = static_cast<size_t>(j) * n + i;
      double sum = 0.0;
      int orders = 0;
      for (size_t e : {ij, ji}) {
        if (count[e] > 0) sum += spread[e], ++orders;
      }
      if (orders == 0) continue;
      result(i, j) = result(j, i) = sum / orders;
      measured[ij] = measured[ji] = 1;
      largest = std::max(largest, sum / orders);
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j && !measured[static_cast<size_t>(i) * n + j]) result(i, j) = largest;
    }
  }
  return result;
}

}  // namespace

void UpdatePartStatistics(const MeasuredLags& lags, EstimatorState* state) {
  // every measured lag, whatever the method makes of it: the same statistic
  // for both methods (its running mean as the robust method's, unclipped)
  const double lambda = state->options.rate;
  ForEachMeasuredPair(lags, [&](size_t ij, int tdoa, double /*peak*/) {
    AddToRunningSpread(std::abs(static_cast<double>(tdoa)), lambda, &state->part_count[ij],
                       &state->part_lag_mean[ij], &state->part_lag_spread[ij]);
  });
}

void UpdatePartSimilarity(const SensorWindows& windows, std::span<const SensorPair> searched,
                          EstimatorState* state) {
  // each span centred and scaled to unit length: a pair's correlation is
  // then the dot product of its two; a span constant to rounding is flat
  const int n = windows.num_sensors;
  const size_t length = windows.samples.size() / static_cast<size_t>(n);
  std::vector<double> unit(windows.samples.size());
  std::vector<char> flat(static_cast<size_t>(n), 0);
  for (int c = 0; c < n; ++c) {
    const double* x = windows.samples.data() + static_cast<size_t>(c) * length;
    double* z = unit.data() + static_cast<size_t>(c) * length;
    double sum = 0.0, square = 0.0;
    for (size_t k = 0; k < length; ++k) sum += x[k], square += x[k] * x[k];
    const double mean = sum / static_cast<double>(length);
    double centred = 0.0;
    for (size_t k = 0; k < length; ++k) z[k] = x[k] - mean, centred += z[k] * z[k];
    flat[c] = !(centred > kFlatVarianceRounding * square);
    const double scale = flat[c] ? 0.0 : 1.0 / std::sqrt(centred);
    for (size_t k = 0; k < length; ++k) z[k] *= scale;
  }
  const double lambda = state->options.rate;
  auto correlation = [&](size_t i, size_t j) {
    // four sums, so that the compiler may vectorise; the same order for
    // every pair and path, so the bits do not depend on which lists a pair
    const double* a = unit.data() + i * length;
    const double* b = unit.data() + j * length;
    double sum[4] = {0.0, 0.0, 0.0, 0.0};
    size_t k = 0;
    for (; k + 4 <= length; k += 4) {
      for (size_t q = 0; q < 4; ++q) sum[q] += a[k + q] * b[k + q];
    }
    for (; k < length; ++k) sum[0] += a[k] * b[k];
    return std::clamp((sum[0] + sum[1]) + (sum[2] + sum[3]), -1.0, 1.0);  // rounding
  };
  auto add = [&](size_t ij, double r) {
    AddToRunningSpread(r, lambda, &state->part_similarity_count[ij],
                       &state->part_similarity_mean[ij], &state->part_similarity_spread[ij]);
  };
  const size_t count = static_cast<size_t>(n);
  if (!searched.empty()) {
    double r = 0.0;
    for (size_t k = 0; k < searched.size(); ++k) {
      const size_t i = static_cast<size_t>(searched[k].i), j = static_cast<size_t>(searched[k].j);
      if (flat[i] || flat[j]) continue;
      // (j, i) right after (i, j), as BothOrders lists them: the same r
      const bool reversed =
          k > 0 && searched[k - 1].i == searched[k].j && searched[k - 1].j == searched[k].i;
      if (!reversed) r = correlation(i, j);
      add(i * count + j, r);
    }
    return;
  }
  for (size_t i = 0; i < count; ++i) {
    for (size_t j = i + 1; j < count; ++j) {
      if (flat[i] || flat[j]) continue;
      const double r = correlation(i, j);  // the same for both orders
      add(i * count + j, r);
      add(j * count + i, r);
    }
  }
}

Matrix PartLagSpread(const EstimatorState& state) {
  // a pair never measured is no evidence of a rigid link: the largest spread
  return SymmetricSpread(state.part_count, state.part_lag_spread, state.num_sensors);
}

Matrix PartSimilaritySpread(const EstimatorState& state) {
  return SymmetricSpread(state.part_similarity_count, state.part_similarity_spread,
                         state.num_sensors);
}

void AddPartSignalSample(std::span<const double> values, EstimatorState* state,
                         std::vector<double>* shifted, std::vector<int>* nonzero) {
  if (state->part_signal_shift.empty()) return;
  shifted->assign(values.begin(), values.end());
  AddShiftedSample(*shifted, state->part_signal_count == 0, state->part_signal_shift.data(),
                   state->part_signal_sum.data(), state->part_signal_products.data(), nonzero);
  ++state->part_signal_count;
}

Matrix PartSignalCorrelations(const EstimatorState& state) {
  if (state.part_signal_shift.empty() || state.part_signal_count < 2) return {};
  std::vector<char> flat;
  return CorrelationsFromSums(state.num_sensors, static_cast<double>(state.part_signal_count),
                              state.part_signal_sum, state.part_signal_products, &flat);
}

void CheckPairCounts(const EstimatorState& s) {
  const size_t n = s.num_sensors;
  const double limit = s.options.searched_lag() * (1.0 + 1e-9);
  // a running spread (AddToRunningSpread) of values in [low, high]: none on
  // the diagonal, zeros until its first value
  auto spread_in_range = [&](int64_t count, double mean, double spread, bool diagonal, double low,
                             double high) {
    return count >= 0 && count <= s.updates && !(diagonal && count != 0) && mean >= low &&
           mean <= high && spread >= 0.0 && spread <= high - low &&
           !(count == 0 && (mean != 0.0 || spread != 0.0));
  };
  // (the similarity method searches no lags: it keeps no counts nor lag spreads)
  const bool lags = !s.valid_count.empty();
  for (size_t ij = 0; ij < n * n; ++ij) {
    const bool diagonal = ij % (n + 1) == 0;
    const int64_t count = lags ? s.valid_count[ij] : 0;
    if (count < 0 || count > s.updates || (diagonal && count != 0)) {
      Inconsistent("valid_count out of range");
    }
    if (lags && !spread_in_range(s.part_count[ij], s.part_lag_mean[ij], s.part_lag_spread[ij],
                                 diagonal, 0.0, limit)) {
      Inconsistent("part statistics out of range");
    }
    if (!spread_in_range(s.part_similarity_count[ij], s.part_similarity_mean[ij],
                         s.part_similarity_spread[ij], diagonal, -1.0, 1.0)) {
      Inconsistent("part similarity statistics out of range");
    }
  }
  if (s.part_signal_shift.empty()) return;
  bool sane = s.part_signal_count >= 0 && s.part_signal_count <= s.samples_seen;
  for (size_t c = 0; c < n && sane; ++c) {
    sane = std::isfinite(s.part_signal_shift[c]) && std::isfinite(s.part_signal_sum[c]);
  }
  for (size_t i = 0; i < n && sane; ++i) {
    for (size_t j = 0; j < n && sane; ++j) {
      const double p = s.part_signal_products[i * n + j];
      sane = std::isfinite(p) && (j >= i || p == 0.0) && (j != i || p >= 0.0) &&
             (s.part_signal_count > 0 || p == 0.0);
    }
  }
  if (!sane) Inconsistent("part signal sums out of range");
}

}  // namespace bodyschema::internal
