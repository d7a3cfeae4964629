// The robust method's window and lag range from the autocorrelation.
#include "core/time_scale.hpp"

#include <algorithm>
#include <cmath>

namespace bodyschema::internal {

bool AddAutocorrelation(const double* samples, int num_channels, int length, int step,
                        std::vector<double>* sum) {
  const int lags = static_cast<int>(sum->size());
  std::vector<double> mean_over_channels(lags, 0.0), centred(length);
  int counted = 0;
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
    ++counted;
    for (int k = 0; k < lags; ++k) {
      const int lag = k * step;
      if (lag >= length) break;
      double product = 0.0;
      for (int t = 0; t + lag < length; ++t) product += centred[t] * centred[t + lag];
      mean_over_channels[k] += product / (length - lag) / power;
    }
  }
  if (counted == 0) return false;
  for (int k = 0; k < lags; ++k) (*sum)[k] += mean_over_channels[k] / counted;
  return true;
}

TimeScale ChooseTimeScale(const std::vector<double>& a, int step, int window, int max_lag,
                          int window_limit, int max_lag_limit) {
  TimeScale scale;
  scale.window = window;
  scale.max_lag = max_lag;
  const int lags = static_cast<int>(a.size());
  if (lags < 3 || !(a[0] > 0.0)) return scale;
  const double signal_share = std::clamp(a[1] / a[0], 0.0, 1.0);
  if (signal_share > 0.0) {
    const double noise_ratio = (1.0 - signal_share) / signal_share;
    if (noise_ratio > 1.0) {
      scale.window =
          std::min(window_limit, static_cast<int>(std::lround(window * std::sqrt(noise_ratio))));
      scale.window = std::max(scale.window, window);
    }
  }
  int zero = -1;
  for (int k = 1; k < lags; ++k) {
    if (a[k] < 0.0) {
      zero = k;
      break;
    }
  }
  if (zero < 0) return scale;
  for (int k = zero + 1; k + 1 < lags; ++k) {
    if (a[k] > a[k - 1] && a[k] >= a[k + 1] && a[k] >= 0.8 * a[1]) {
      scale.period = static_cast<double>(k) * step;
      scale.max_lag =
          std::clamp(static_cast<int>(std::lround(0.43 * scale.period)), 1, max_lag_limit);
      break;
    }
  }
  return scale;
}

}  // namespace bodyschema::internal
