// Per-update window statistics shared by the fast lag-search backends.
#ifndef BODYSCHEMA_SRC_CORE_WINDOW_STATISTICS_HPP_
#define BODYSCHEMA_SRC_CORE_WINDOW_STATISTICS_HPP_

#include <algorithm>
#include <cmath>
#include <vector>

#include "bodyschema/lag_search.hpp"
#include "core/flat_variance.hpp"

namespace bodyschema {

// For every channel: the buffer centred on its mean; the template (sensor
// i's middle window) made zero-mean and scaled so that its dot product with a
// window of unit standard deviation is a Pearson correlation; and for every
// slide s = T - dt the factor 1 / (sqrt(w) * sd_j(s)), or 0 where that window
// is flat. Then R_ij(dt) = (A_i . X_j[s .. s + w)) * scale_j(s), exactly
// (A_i sums to zero, so X_j needs no per-window centring).
//
// Lagged-window variances come from running sums over the centred buffer,
// recomputed two-pass wherever they fall below 1e-3 of the buffer's variance,
// so a constant window is exactly flat and rounding stays ~1e-13 relative.
class WindowStatistics {
 public:
  void Compute(const SensorWindows& windows) {
    n_ = windows.num_sensors;
    w_ = windows.window;
    T_ = windows.max_lag;
    L_ = windows.length();
    num_lags_ = 2 * T_ + 1;
    centred_.resize(static_cast<size_t>(n_) * L_);
    template_.resize(static_cast<size_t>(n_) * w_);
    scale_.resize(static_cast<size_t>(n_) * num_lags_);
    centred_sum2_.resize(n_);
    template_unflat_.assign(n_, 0);
    any_lag_unflat_.assign(n_, 0);
    const double sqrt_w = std::sqrt(static_cast<double>(w_));

    for (int c = 0; c < n_; ++c) {
      const double* x = windows.channel(c);
      double* xc = centred_.data() + static_cast<size_t>(c) * L_;
      double mean = 0.0;
      for (int k = 0; k < L_; ++k) mean += x[k];
      mean /= L_;
      double buffer_var = 0.0, mean_square = 0.0;
      for (int k = 0; k < L_; ++k) {
        xc[k] = x[k] - mean;
        buffer_var += xc[k] * xc[k];
        mean_square += x[k] * x[k];
      }
      centred_sum2_[c] = buffer_var;
      const double flat = internal::FlatVarianceThreshold(buffer_var / L_, mean_square / L_);
      double* scale = scale_.data() + static_cast<size_t>(c) * num_lags_;
      double* a = template_.data() + static_cast<size_t>(c) * w_;
      // a channel constant over the buffer (a skin's untouched taxel): every
      // window is flat, as the loops below would find (its centred values
      // are one constant, so their variances are rounding far below the
      // threshold), at the cost of an exact two-pass variance per slide
      if (std::all_of(x, x + L_, [&](double v) { return v == x[0]; })) {
        std::fill(scale, scale + num_lags_, 0.0);
        std::fill(a, a + w_, 0.0);
        continue;
      }

      // lagged windows of this channel, slide s = 0..2T: running sums, and
      // an exact two-pass variance wherever the running one is small enough
      // for its rounding to matter (so flat windows are decided exactly)
      double sum = 0.0, sum2 = 0.0;
      const double recheck = 1e-3 * buffer_var / L_;
      for (int s = 0; s < num_lags_; ++s) {
        if (s % 64 == 0) {  // afresh now and then, so rounding does not pile up
          sum = sum2 = 0.0;
          for (int k = s; k < s + w_; ++k) {
            sum += xc[k];
            sum2 += xc[k] * xc[k];
          }
        } else {
          const double out = xc[s - 1], in = xc[s + w_ - 1];
          sum += in - out;
          sum2 += in * in - out * out;
        }
        const double mean = sum / w_;
        double var = sum2 / w_ - mean * mean;
        if (var <= recheck) var = WindowVariance(xc + s, nullptr);
        scale[s] = var > flat ? 1.0 / (sqrt_w * std::sqrt(var)) : 0.0;
        if (scale[s] != 0.0) any_lag_unflat_[c] = 1;
      }

      // the template: sensor c's own window in the middle of the buffer
      double window_mean = 0.0;
      const double var = WindowVariance(xc + T_, &window_mean);
      if (var > flat) {
        template_unflat_[c] = 1;
        const double inv = 1.0 / (sqrt_w * std::sqrt(var));
        for (int k = 0; k < w_; ++k) a[k] = (xc[T_ + k] - window_mean) * inv;
      } else {
        std::fill(a, a + w_, 0.0);
      }
    }
  }

  const double* centred(int c) const { return centred_.data() + static_cast<size_t>(c) * L_; }
  // the sum of squares of channel c's centred buffer
  double centred_sum_squares(int c) const { return centred_sum2_[c]; }
  const double* normalised_template(int c) const {
    return template_.data() + static_cast<size_t>(c) * w_;
  }
  const double* lag_scale(int c) const {
    return scale_.data() + static_cast<size_t>(c) * num_lags_;
  }
  bool template_unflat(int c) const { return template_unflat_[c] != 0; }
  // Records the pair (i, j) as measured at slide s (dt = T - s), its peak
  // R_ij in float64 clamped to [-1, 1]: the direct backend's sum, term for
  // term, so a float32 backend that picks the direct backend's lag reports its
  // peak bit for bit.
  void RecordPeak(int i, int j, int s, LagSearchResult* result) const {
    const size_t ij = static_cast<size_t>(i) * n_ + j;
    result->tdoa[ij] = T_ - s;
    result->peak_correlation[ij] = PeakAt(i, j, s);
    result->valid[ij] = 1;
  }
  // The same for entry k of a pair list.
  void RecordPairPeak(int i, int j, int s, size_t k, PairLagResult* result) const {
    result->tdoa[k] = T_ - s;
    result->peak_correlation[k] = PeakAt(i, j, s);
    result->valid[k] = 1;
  }
  double PeakAt(int i, int j, int s) const {
    const double* a = normalised_template(i);
    const double* xs = centred(j) + s;
    double dot = 0.0;
    for (int k = 0; k < w_; ++k) dot += a[k] * xs[k];
    return std::clamp(dot * lag_scale(j)[s], -1.0, 1.0);
  }
  bool any_lag_unflat(int c) const { return any_lag_unflat_[c] != 0; }

 private:
  double WindowVariance(const double* x, double* mean_out) const {
    double mean = 0.0;
    for (int k = 0; k < w_; ++k) mean += x[k];
    mean /= w_;
    double var = 0.0;
    for (int k = 0; k < w_; ++k) var += (x[k] - mean) * (x[k] - mean);
    if (mean_out) *mean_out = mean;
    return var / w_;
  }

  int n_ = 0, w_ = 0, T_ = 0, L_ = 0, num_lags_ = 0;
  std::vector<double> centred_, template_, scale_, centred_sum2_;
  std::vector<unsigned char> template_unflat_, any_lag_unflat_;
};

}  // namespace bodyschema

#endif  // BODYSCHEMA_SRC_CORE_WINDOW_STATISTICS_HPP_
