// The float32 lag search: the direct backend's sliding dot products
// A_i . X_j[s .. s + w) in single precision, eight templates at a time against
// a run of lags held in registers, the argmax taken as each run finishes (the
// correlations are never stored). The window statistics, the flat-window
// decisions and the peak at the chosen lag are the direct backend's, in
// float64 (window_statistics.hpp).
//
// Every kernel accumulates each lag's sum with one fused multiply-add per
// sample, in sample order: the AVX-512 and AVX2 kernels with FMA
// instructions, the portable one with std::fma. So the three give the same
// bits, whichever the CPU picks.
#include "core/float32_lag_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define BODYSCHEMA_X86_KERNELS 1
#endif

#include "core/channel_threads.hpp"
#include "core/window_statistics.hpp"

namespace bodyschema::internal {

namespace {

constexpr int kTemplates = 8;   // templates per block
constexpr int kLagPadding = 64;  // zero floats after each channel: room for a run's loads

// A block's sums: acc[b * lanes_total + v] for template b of the block and lag s0 + v.
// `templates`: w rows of kTemplates floats (template b's sample k at [k * kTemplates + b]);
// `x`: the lagged channel from slide s0 on.
using Kernel = void (*)(const float* templates, const float* x, int w, float* acc);

// Lags per run of each kernel.
constexpr int kAvx512Lags = 32, kAvx2Lags = 8, kGenericLags = 8;

void GenericKernel(const float* templates, const float* x, int w, float* acc) {
  float sums[kTemplates][kGenericLags] = {};
  for (int k = 0; k < w; ++k) {
    const float* t = templates + static_cast<size_t>(k) * kTemplates;
    for (int b = 0; b < kTemplates; ++b) {
      for (int v = 0; v < kGenericLags; ++v) sums[b][v] = std::fma(t[b], x[k + v], sums[b][v]);
    }
  }
  std::memcpy(acc, sums, sizeof(sums));
}

#if BODYSCHEMA_X86_KERNELS
__attribute__((target("avx2,fma"))) void Avx2Kernel(const float* templates, const float* x, int w,
                                                    float* acc) {
  __m256 sums[kTemplates];
  for (__m256& s : sums) s = _mm256_setzero_ps();
  for (int k = 0; k < w; ++k) {
    const __m256 xv = _mm256_loadu_ps(x + k);
    const float* t = templates + static_cast<size_t>(k) * kTemplates;
    for (int b = 0; b < kTemplates; ++b) sums[b] = _mm256_fmadd_ps(_mm256_set1_ps(t[b]), xv, sums[b]);
  }
  for (int b = 0; b < kTemplates; ++b) _mm256_storeu_ps(acc + b * kAvx2Lags, sums[b]);
}

__attribute__((target("avx512f"))) void Avx512Kernel(const float* templates, const float* x,
                                                     int w, float* acc) {
  __m512 low[kTemplates], high[kTemplates];
  for (int b = 0; b < kTemplates; ++b) low[b] = high[b] = _mm512_setzero_ps();
  for (int k = 0; k < w; ++k) {
    const __m512 x0 = _mm512_loadu_ps(x + k), x1 = _mm512_loadu_ps(x + k + 16);
    const float* t = templates + static_cast<size_t>(k) * kTemplates;
    for (int b = 0; b < kTemplates; ++b) {
      const __m512 tb = _mm512_set1_ps(t[b]);
      low[b] = _mm512_fmadd_ps(tb, x0, low[b]);
      high[b] = _mm512_fmadd_ps(tb, x1, high[b]);
    }
  }
  for (int b = 0; b < kTemplates; ++b) {
    _mm512_storeu_ps(acc + b * kAvx512Lags, low[b]);
    _mm512_storeu_ps(acc + b * kAvx512Lags + 16, high[b]);
  }
}
#endif

class Float32LagSearch final : public LagSearch {
 public:
  Float32LagSearch(int threads, Float32Kernel kernel) : threads_(std::max(1, threads)) {
    if (kernel == Float32Kernel::kBest) {
      kernel = Float32KernelSupported(Float32Kernel::kAvx512) ? Float32Kernel::kAvx512
               : Float32KernelSupported(Float32Kernel::kAvx2) ? Float32Kernel::kAvx2
                                                              : Float32Kernel::kGeneric;
    }
    kernel_ = &GenericKernel;
    lags_per_run_ = kGenericLags;
#if BODYSCHEMA_X86_KERNELS
    if (kernel == Float32Kernel::kAvx512) kernel_ = &Avx512Kernel, lags_per_run_ = kAvx512Lags;
    if (kernel == Float32Kernel::kAvx2) kernel_ = &Avx2Kernel, lags_per_run_ = kAvx2Lags;
#endif
  }
  LagSearchBackend backend() const override { return LagSearchBackend::kFloat32; }

  void Search(const SensorWindows& windows, LagSearchResult* result) override {
    const int n = windows.num_sensors, w = windows.window, L = windows.length();
    const int num_lags = 2 * windows.max_lag + 1;
    result->Resize(n);
    stats_.Compute(windows);
    // the operands in float32: channels padded with zeros, templates in
    // blocks of eight transposed so that one sample's eight values are adjacent
    stride_ = L + kLagPadding;
    channels_.resize(static_cast<size_t>(n) * stride_);
    for (int j = 0; j < n; ++j) {
      const double* xj = stats_.centred(j);
      float* out = channels_.data() + static_cast<size_t>(j) * stride_;
      for (int k = 0; k < L; ++k) out[k] = static_cast<float>(xj[k]);
      std::fill(out + L, out + stride_, 0.0f);
    }
    const int blocks = (n + kTemplates - 1) / kTemplates;
    templates_.resize(static_cast<size_t>(blocks) * w * kTemplates);
    if (n % kTemplates) {  // the last block's missing templates are zeros
      float* last = templates_.data() + static_cast<size_t>(blocks - 1) * w * kTemplates;
      std::fill(last, last + static_cast<size_t>(w) * kTemplates, 0.0f);
    }
    for (int i = 0; i < n; ++i) {
      const double* a = stats_.normalised_template(i);
      float* block = templates_.data() + static_cast<size_t>(i / kTemplates) * w * kTemplates;
      for (int k = 0; k < w; ++k) block[k * kTemplates + i % kTemplates] = static_cast<float>(a[k]);
    }
    const double work = static_cast<double>(n) * n * num_lags * w;
    const int threads = ThreadsFor(work, threads_, n);
    SplitOverChannels(threads, [&](int, int first, int step) {
      for (int j = first; j < n; j += step) SearchChannel(windows, j, result);
    });
  }

 private:
  void SearchChannel(const SensorWindows& windows, int j, LagSearchResult* result) const {
    if (!stats_.any_lag_unflat(j)) return;
    const int n = windows.num_sensors, w = windows.window, T = windows.max_lag;
    const int num_lags = 2 * T + 1;
    const double* scale = stats_.lag_scale(j);
    const float* x = channels_.data() + static_cast<size_t>(j) * stride_;
    float acc[kTemplates * kAvx512Lags];
    for (int i0 = 0; i0 < n; i0 += kTemplates) {
      const float* block = templates_.data() + static_cast<size_t>(i0 / kTemplates) * w * kTemplates;
      double best[kTemplates];
      int best_s[kTemplates];
      std::fill(best_s, best_s + kTemplates, -1);
      for (int s0 = 0; s0 < num_lags; s0 += lags_per_run_) {
        kernel_(block, x + s0, w, acc);
        const int run = std::min(lags_per_run_, num_lags - s0);
        for (int b = 0; b < kTemplates; ++b) {
          // eq. (3): the first maximum in s order (s = T - dt), as the direct backend
          for (int v = 0; v < run; ++v) {
            const int s = s0 + v;
            if (scale[s] == 0.0) continue;
            const double r = static_cast<double>(acc[b * lags_per_run_ + v]) * scale[s];
            if (best_s[b] < 0 || r > best[b]) {
              best_s[b] = s;
              best[b] = r;
            }
          }
        }
      }
      for (int b = 0; b < kTemplates && i0 + b < n; ++b) {
        const int i = i0 + b;
        if (!stats_.template_unflat(i) || best_s[b] < 0) continue;
        // the peak in float64 at the chosen lag: the direct backend's sum, term for term
        const double* a = stats_.normalised_template(i);
        const double* xs = stats_.centred(j) + best_s[b];
        double dot = 0.0;
        for (int k = 0; k < w; ++k) dot += a[k] * xs[k];
        const size_t ij = static_cast<size_t>(i) * n + j;
        result->tdoa[ij] = T - best_s[b];
        result->peak_correlation[ij] = std::clamp(dot * scale[best_s[b]], -1.0, 1.0);
        result->valid[ij] = 1;
      }
    }
  }

  int threads_;
  Kernel kernel_;
  int lags_per_run_;
  WindowStatistics stats_;
  size_t stride_ = 0;
  std::vector<float> channels_, templates_;
};

}  // namespace

bool Float32KernelSupported(Float32Kernel kernel) {
  switch (kernel) {
    case Float32Kernel::kBest:
    case Float32Kernel::kGeneric:
      return true;
    case Float32Kernel::kAvx512:
#if BODYSCHEMA_X86_KERNELS
      return __builtin_cpu_supports("avx512f");
#else
      return false;
#endif
    case Float32Kernel::kAvx2:
#if BODYSCHEMA_X86_KERNELS
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
      return false;
#endif
  }
  return false;
}

std::unique_ptr<LagSearch> CreateFloat32LagSearch(int threads, Float32Kernel kernel) {
  return std::make_unique<Float32LagSearch>(threads, kernel);
}

}  // namespace bodyschema::internal
