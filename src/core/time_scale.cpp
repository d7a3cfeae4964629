// The robust method's window and lag range from the autocorrelation, and
// the stage that keeps them.
#include "core/time_scale.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "core/pair_statistics.hpp"
#include "core/sample_ring.hpp"

namespace bodyschema::internal {

namespace {

// Lags a pass over the samples serves: independent sums, so the adds overlap
// (one lag's sum is a chain of dependent adds, a few cycles each).
constexpr int kLagBlock = 8;

// Adds the normalised products at lags first, first + step, ... (`block` of
// them, each below `length`) to sum[0 .. block). Each lag's products are
// added in the order of t, as one lag at a time would: the same bits.
void LagBlockProducts(const double* centred, int length, int first, int step, int block,
                      double* sum, double power) {
  double product[kLagBlock] = {};
  const int last = first + (block - 1) * step;
  // every lag of the block has the t below length - last
  if (block == kLagBlock) {
    for (int t = 0; t + last < length; ++t) {
      const double* later = centred + t + first;
      for (int j = 0; j < kLagBlock; ++j) product[j] += centred[t] * later[j * step];
    }
  } else {
    for (int t = 0; t + last < length; ++t) {
      for (int j = 0; j < block; ++j) product[j] += centred[t] * centred[t + first + j * step];
    }
  }
  for (int j = 0; j < block; ++j) {
    const int lag = first + j * step;
    for (int t = std::max(0, length - last); t + lag < length; ++t) {
      product[j] += centred[t] * centred[t + lag];
    }
    sum[j] += product[j] / (length - lag) / power;
  }
}

}  // namespace

bool AddAutocorrelation(const double* samples, int num_channels, int length, int step,
                        std::vector<double>* sums) {
  const int lags = static_cast<int>(sums->size()) / std::max(1, num_channels);
  std::vector<double> centred(length);
  bool counted = false;
  for (int c = 0; c < num_channels; ++c) {
    const double* x = samples + static_cast<size_t>(c) * length;
    double mean = 0.0;
    for (int t = 0; t < length; ++t) mean += x[t];
    mean /= length;
    double power = 0.0;
    for (int t = 0; t < length; ++t) {
      centred[t] = x[t] - mean;
      power += centred[t] * centred[t];
    }
    power /= length;
    // flat: no variance beyond rounding of the mean
    if (!(power > 1e-24 * (mean * mean + 1e-300))) continue;
    counted = true;
    double* sum = sums->data() + static_cast<size_t>(c) * lags;
    const int used = std::min(lags, (length - 1) / step + 1);  // lags below the length
    for (int k = 0; k < used; k += kLagBlock) {
      const int block = std::min(kLagBlock, used - k);
      LagBlockProducts(centred.data(), length, k * step, step, block, sum + k, power);
    }
  }
  return counted;
}

double ChannelPeriod(const double* a, int lags, int step) {
  // white noise at least 9 times the signal's variance: its bumps are
  // noise, not a period (a[1] can even be below zero, and the bar with it)
  if (lags < 3 || !(a[0] > 0.0) || !(a[1] > 0.1 * a[0])) return 0.0;
  int zero = -1;
  for (int k = 1; k < lags; ++k) {
    if (a[k] < 0.0) {
      zero = k;
      break;
    }
  }
  if (zero < 0) return 0.0;
  for (int k = zero + 1; k + 1 < lags; ++k) {
    if (a[k] > a[k - 1] && a[k] >= a[k + 1] && a[k] >= 0.8 * a[1]) {
      return static_cast<double>(k) * step;
    }
  }
  return 0.0;
}

TimeScale ChooseTimeScale(const std::vector<double>& sums, int num_channels, int step,
                          int window, int max_lag, int window_limit, int max_lag_limit) {
  TimeScale scale;
  scale.window = window;
  scale.max_lag = max_lag;
  if (num_channels < 1) return scale;
  const int lags = static_cast<int>(sums.size()) / num_channels;
  if (lags < 3) return scale;
  std::vector<double> a(static_cast<size_t>(lags));
  // a channel without a period sorts after every period
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::vector<double> periods;
  double signal_share = 0.0;
  for (int c = 0; c < num_channels; ++c) {
    const double* sum = sums.data() + static_cast<size_t>(c) * lags;
    if (!(sum[0] > 0.0)) continue;  // flat in every buffer
    for (int k = 0; k < lags; ++k) a[k] = sum[k] / sum[0];
    signal_share += a[1];
    const double period = ChannelPeriod(a.data(), lags, step);
    periods.push_back(period > 0.0 ? period : kNone);
  }
  if (periods.empty()) return scale;
  signal_share = std::clamp(signal_share / static_cast<double>(periods.size()), 0.0, 1.0);
  if (signal_share > 0.0) {
    const double noise_ratio = (1.0 - signal_share) / signal_share;
    if (noise_ratio > 1.0) {
      scale.window =
          std::min(window_limit, static_cast<int>(std::lround(window * std::sqrt(noise_ratio))));
      scale.window = std::max(scale.window, window);
    }
  }
  const auto median = periods.begin() + static_cast<std::ptrdiff_t>((periods.size() - 1) / 2);
  std::nth_element(periods.begin(), median, periods.end());
  if (*median == kNone) return scale;
  // a motion's period is shared: half of the channels or more within 10% of
  // it (a rotation's are within 3%); periods scattered by an irregular
  // motion, or by a short average early in a run, are no period
  const double period = *median;
  const auto agreeing = std::count_if(periods.begin(), periods.end(), [&](double p) {
    return std::abs(p - period) <= 0.1 * period;
  });
  if (2 * static_cast<size_t>(agreeing) < periods.size()) return scale;
  scale.period = period;
  scale.max_lag = std::clamp(static_cast<int>(std::lround(0.43 * scale.period)), 1, max_lag_limit);
  return scale;
}

}  // namespace bodyschema::internal

namespace bodyschema::internal {

void TimeScaleTracker::Choose(const EstimatorState& state) {
  const EstimatorOptions& options = state.options;
  scale_ = TimeScale{options.window, options.max_lag, 0.0};
  if (!options.robust_lags() || state.autocorrelation_count == 0) return;
  scale_ = ChooseTimeScale(state.autocorrelation, state.num_sensors, AutocorrelationStep(options),
                           options.window, options.max_lag, options.largest_window(),
                           options.searched_lag());
}

void TimeScaleTracker::BeforeUpdate(EstimatorState* state) {
  if (!state->options.robust_lags() || state->updates % kAutocorrelationEvery != 0) {
    return;
  }
  UnrollRing(*state, &history_);
  if (AddAutocorrelation(history_.data(), state->num_sensors, state->options.buffer_length(),
                         AutocorrelationStep(state->options), &state->autocorrelation)) {
    ++state->autocorrelation_count;
  }
  Choose(*state);
}

void CheckAutocorrelation(const EstimatorState& s) {
  const bool robust = s.options.robust_lags();
  const int64_t refreshes = (s.updates + kAutocorrelationEvery - 1) / kAutocorrelationEvery;
  if (s.autocorrelation_count < 0 || s.autocorrelation_count > refreshes ||
      (!robust && s.autocorrelation_count != 0)) {
    Inconsistent("autocorrelation_count disagrees with updates");
  }
  // each refresh adds to each channel not flat in it a normalised
  // autocorrelation: 1 at lag 0, and at most L / (L - lag) in size
  // (Cauchy-Schwarz over the L - lag products)
  const size_t n = s.num_sensors;
  const size_t lags = robust ? static_cast<size_t>(AutocorrelationLags(s.options)) : 0;
  const int L = s.options.buffer_length();
  for (size_t c = 0; lags > 0 && c < n; ++c) {
    const double* a = s.autocorrelation.data() + c * lags;
    const double counted = a[0];  // the refreshes it was not flat in, to rounding
    if (!(counted >= -1e-9 &&
          counted <= static_cast<double>(s.autocorrelation_count) * (1.0 + 1e-9) + 1e-9 &&
          std::abs(counted - std::round(counted)) <= 1e-9 * (counted + 1.0))) {
      Inconsistent("autocorrelation out of range");
    }
    for (size_t k = 0; k < lags; ++k) {
      const double overlap =
          static_cast<double>(L) - static_cast<double>(k) * AutocorrelationStep(s.options);
      const double limit = counted * (static_cast<double>(L) / overlap) * (1.0 + 1e-9);
      if (!(std::abs(a[k]) <= limit)) Inconsistent("autocorrelation out of range");
    }
  }
}

}  // namespace bodyschema::internal
