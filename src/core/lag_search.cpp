// Lag-search backends (eqs. 1-3) and their factory.
#include "bodyschema/lag_search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/channel_threads.hpp"
#include "core/flat_variance.hpp"
#include "core/fft_lag_search.hpp"
#include "core/float32_lag_search.hpp"
#include "core/window_statistics.hpp"

namespace bodyschema {

void LagSearchResult::Resize(int n) {
  num_sensors = n;
  const size_t nn = static_cast<size_t>(n) * n;
  tdoa.assign(nn, 0);
  peak_correlation.assign(nn, 0.0);
  valid.assign(nn, 0);
}

void PairLagResult::Resize(size_t num_pairs) {
  tdoa.assign(num_pairs, 0);
  peak_correlation.assign(num_pairs, 0.0);
  valid.assign(num_pairs, 0);
}

bool ParseLagSearchBackend(const std::string& name, LagSearchBackend* backend) {
  const auto parsed = ParseEnum(kLagSearchBackendNames, name);
  if (parsed) *backend = *parsed;
  return parsed.has_value();
}

std::string LagSearchBackendName(LagSearchBackend backend) {
  return EnumNameOf(kLagSearchBackendNames, backend);
}

namespace {

// out[b][s] = sum_k templates[b][k] * x[s + k] for b < block (<= 4), s < num_lags.
// Four templates share each load of x; the loop over s vectorises. Built for
// AVX2 + FMA as well where the compiler can, chosen at run time.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("arch=haswell", "default")))
#endif
void SlidingDotProducts(const double* const templates[4], int block, const double* x, int w,
                        int num_lags, double* out) {
  std::fill(out, out + static_cast<size_t>(block) * num_lags, 0.0);
  if (block == 4) {
    double *c0 = out, *c1 = out + num_lags, *c2 = c1 + num_lags, *c3 = c2 + num_lags;
    for (int k = 0; k < w; ++k) {
      const double* xs = x + k;
      const double v0 = templates[0][k], v1 = templates[1][k], v2 = templates[2][k],
                   v3 = templates[3][k];
      for (int s = 0; s < num_lags; ++s) {
        const double value = xs[s];
        c0[s] += v0 * value;
        c1[s] += v1 * value;
        c2[s] += v2 * value;
        c3[s] += v3 * value;
      }
    }
    return;
  }
  for (int b = 0; b < block; ++b) {
    double* c = out + static_cast<size_t>(b) * num_lags;
    for (int k = 0; k < w; ++k) {
      const double* xs = x + k;
      const double v = templates[b][k];
      for (int s = 0; s < num_lags; ++s) c[s] += v * xs[s];
    }
  }
}

// Straight from the definition: for every ordered pair and lag, the Pearson
// correlation of sensor i's window with sensor j's lagged window, each
// computed with its own two-pass mean and variance. O(n^2 (2T+1) w).
class ReferenceLagSearch final : public LagSearch {
 public:
  LagSearchBackend backend() const override { return LagSearchBackend::kReference; }

  void Search(const SensorWindows& windows, LagSearchResult* result) override {
    const int n = windows.num_sensors;
    result->Resize(n);
    const std::vector<double> flat = FlatThresholds(windows);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const size_t ij = static_cast<size_t>(i) * n + j;
        int lag = 0;
        double peak = 0.0;
        if (PeakOf(windows, i, j, flat, &lag, &peak)) {
          result->tdoa[ij] = lag;
          result->peak_correlation[ij] = peak;
          result->valid[ij] = 1;
        }
      }
    }
  }

  void SearchPairs(const SensorWindows& windows, std::span<const SensorPair> pairs,
                   PairLagResult* result) override {
    internal::CheckPairsInRange(pairs, windows.num_sensors);
    result->Resize(pairs.size());
    const std::vector<double> flat = FlatThresholds(windows);
    for (size_t k = 0; k < pairs.size(); ++k) {
      int lag = 0;
      double peak = 0.0;
      if (PeakOf(windows, pairs[k].i, pairs[k].j, flat, &lag, &peak)) {
        result->tdoa[k] = lag;
        result->peak_correlation[k] = peak;
        result->valid[k] = 1;
      }
    }
  }

 private:
  // The pair (i, j) from the definition; false when no lag has a correlation.
  static bool PeakOf(const SensorWindows& windows, int i, int j, const std::vector<double>& flat,
                     int* best_lag, double* best) {
    const int w = windows.window, T = windows.max_lag;
    const double* xi = windows.channel(i);
    const double* xj = windows.channel(j);
    bool found = false;
    // scan dt from +T down to -T so that ties keep the largest dt
    for (int dt = T; dt >= -T; --dt) {
      const double* a = xi + T;       // X_i(k), k = 0..w-1
      const double* b = xj + T - dt;  // X_j(k - dt)
      const double mean_a = Mean(a, w), mean_b = Mean(b, w);
      double cov = 0.0, var_a = 0.0, var_b = 0.0;
      for (int k = 0; k < w; ++k) {
        cov += (a[k] - mean_a) * (b[k] - mean_b);  // eq. (2)
        var_a += (a[k] - mean_a) * (a[k] - mean_a);
        var_b += (b[k] - mean_b) * (b[k] - mean_b);
      }
      cov /= w;
      var_a /= w;
      var_b /= w;
      if (var_a <= flat[i] || var_b <= flat[j]) continue;
      const double r = cov / std::sqrt(var_a * var_b);  // eq. (1)
      if (!found || r > *best) {                        // eq. (3), first maximum kept
        found = true;
        *best = r;
        *best_lag = dt;
      }
    }
    return found;
  }
  static std::vector<double> FlatThresholds(const SensorWindows& windows) {
    std::vector<double> flat(windows.num_sensors);
    for (int c = 0; c < windows.num_sensors; ++c) {
      flat[c] = FlatThreshold(windows.channel(c), windows.length());
    }
    return flat;
  }
  static double Mean(const double* x, int count) {
    double sum = 0.0;
    for (int k = 0; k < count; ++k) sum += x[k];
    return sum / count;
  }
  static double FlatThreshold(const double* x, int count) {
    const double mean = Mean(x, count);
    double var = 0.0, mean_square = 0.0;
    for (int k = 0; k < count; ++k) {
      var += (x[k] - mean) * (x[k] - mean);
      mean_square += x[k] * x[k];
    }
    return internal::FlatVarianceThreshold(var / count, mean_square / count);
  }
};

// Normalises each template and each lagged window once, then every R_ij(dt)
// is a plain sliding dot product A_i . X_j[s .. s + w) scaled by 1/sd_j(s).
// Same O(n^2 (2T+1) w) work as the reference, but in a loop that vectorises
// over lags and reuses each lagged channel for four templates at a time.
class DirectLagSearch final : public LagSearch {
 public:
  explicit DirectLagSearch(int threads) : threads_(std::max(1, threads)) {}
  LagSearchBackend backend() const override { return LagSearchBackend::kDirect; }

  void Search(const SensorWindows& windows, LagSearchResult* result) override {
    const int n = windows.num_sensors, T = windows.max_lag;
    const int num_lags = 2 * T + 1;
    result->Resize(n);
    stats_.Compute(windows);
    // threads over the lagged channels j: each writes its own column of the
    // result, so any thread count gives the same bits; small searches stay on
    // one thread (starting threads would cost more than they save)
    const double work = static_cast<double>(n) * n * num_lags * windows.window;
    const int threads = internal::ThreadsFor(work, threads_, n);
    scratch_.resize(threads);
    for (auto& correlation : scratch_) correlation.resize(static_cast<size_t>(4) * num_lags);
    internal::SplitOverChannels(threads, [&](int t, int first, int step) {
      SearchChannels(windows, first, n, step, scratch_[t].data(), result);
    });
  }

  void SearchPairs(const SensorWindows& windows, std::span<const SensorPair> pairs,
                   PairLagResult* result) override {
    const int n = windows.num_sensors, num_lags = 2 * windows.max_lag + 1;
    by_channel_.Build(pairs, n);
    result->Resize(pairs.size());
    stats_.Compute(windows);
    const double work = static_cast<double>(pairs.size()) * num_lags * windows.window;
    const int threads = internal::ThreadsFor(work, threads_, n);
    scratch_.resize(threads);
    for (auto& correlation : scratch_) correlation.resize(static_cast<size_t>(4) * num_lags);
    internal::SplitOverChannels(threads, [&](int t, int first, int step) {
      for (int j = first; j < n; j += step) {
        SearchChannelPairs(windows, j, pairs, scratch_[t].data(), result);
      }
    });
  }

 private:

  // the lagged channels j = first, first + step, ... against every template
  void SearchChannels(const SensorWindows& windows, int first, int n, int step,
                      double* correlation, LagSearchResult* result) const {
    const int T = windows.max_lag, num_lags = 2 * T + 1;
    for (int j = first; j < n; j += step) {
      const double* xj = stats_.centred(j);
      const double* scale_j = stats_.lag_scale(j);
      if (!stats_.any_lag_unflat(j)) continue;
      for (int i0 = 0; i0 < n; i0 += 4) {
        const int block = std::min(4, n - i0);
        const double* templates[4] = {};
        for (int b = 0; b < block; ++b) templates[b] = stats_.normalised_template(i0 + b);
        SlidingDotProducts(templates, block, xj, windows.window, num_lags, correlation);
        for (int b = 0; b < block; ++b) {
          const int i = i0 + b;
          if (!stats_.template_unflat(i)) continue;
          double best = 0.0;
          const int best_s =
              BestSlide(correlation + static_cast<size_t>(b) * num_lags, scale_j, num_lags, &best);
          if (best_s < 0) continue;
          const size_t ij = static_cast<size_t>(i) * n + j;
          result->tdoa[ij] = T - best_s;
          result->peak_correlation[ij] = std::clamp(best, -1.0, 1.0);
          result->valid[ij] = 1;
        }
      }
    }
  }

  // Channel j's pairs, their templates four at a time.
  void SearchChannelPairs(const SensorWindows& windows, int j, std::span<const SensorPair> pairs,
                          double* correlation, PairLagResult* result) const {
    const int T = windows.max_lag, num_lags = 2 * T + 1;
    if (!stats_.any_lag_unflat(j)) return;
    const int* listed = by_channel_.of(j);
    const int count = by_channel_.count(j);
    for (int k0 = 0; k0 < count; k0 += 4) {
      const int block = std::min(4, count - k0);
      const double* templates[4] = {};
      for (int b = 0; b < block; ++b) {
        templates[b] = stats_.normalised_template(pairs[listed[k0 + b]].i);
      }
      SlidingDotProducts(templates, block, stats_.centred(j), windows.window, num_lags,
                         correlation);
      for (int b = 0; b < block; ++b) {
        const int k = listed[k0 + b];
        if (!stats_.template_unflat(pairs[k].i)) continue;
        double best = 0.0;
        const int best_s = BestSlide(correlation + static_cast<size_t>(b) * num_lags,
                                     stats_.lag_scale(j), num_lags, &best);
        if (best_s < 0) continue;
        result->tdoa[k] = T - best_s;
        result->peak_correlation[k] = std::clamp(best, -1.0, 1.0);
        result->valid[k] = 1;
      }
    }
  }

  // eq. (3) over one template's sliding dot products: the first maximum in s
  // order (s = T - dt) of c[s] scale[s] over the unflat slides; -1 if none.
  static int BestSlide(const double* c, const double* scale, int num_lags, double* best) {
    int best_s = -1;
    for (int s = 0; s < num_lags; ++s) {
      if (scale[s] == 0.0) continue;
      const double r = c[s] * scale[s];
      if (best_s < 0 || r > *best) {
        best_s = s;
        *best = r;
      }
    }
    return best_s;
  }

  int threads_;
  WindowStatistics stats_;
  internal::PairsByChannel by_channel_;
  std::vector<std::vector<double>> scratch_;  // one correlation buffer per thread
};

}  // namespace

LagSearchBackend ChooseLagSearchBackend(LagSearchBackend backend, int num_sensors) {
  if (backend != LagSearchBackend::kAuto) return backend;
  if (num_sensors >= kFftFromSensors) return LagSearchBackend::kFft;
  using internal::Float32Kernel;
  const bool vectorised = internal::Float32KernelSupported(Float32Kernel::kAvx512) ||
                          internal::Float32KernelSupported(Float32Kernel::kAvx2);
  return vectorised ? LagSearchBackend::kFloat32 : LagSearchBackend::kDirect;
}

std::unique_ptr<LagSearch> CreateLagSearch(LagSearchBackend backend, int threads,
                                           int num_sensors) {
  switch (ChooseLagSearchBackend(backend, num_sensors)) {
    case LagSearchBackend::kReference:
      return std::make_unique<ReferenceLagSearch>();
    case LagSearchBackend::kDirect:
      return std::make_unique<DirectLagSearch>(threads);
    case LagSearchBackend::kFloat32:
      return internal::CreateFloat32LagSearch(threads, internal::Float32Kernel::kBest);
    case LagSearchBackend::kFft:
      return internal::CreateFftLagSearch(threads, internal::FftKernel::kBest);
    case LagSearchBackend::kAuto:
      break;
  }
  throw std::invalid_argument("unknown lag-search backend");
}

}  // namespace bodyschema
