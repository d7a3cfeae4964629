// The float32 lag search: the direct backend's sliding dot products
// A_i . X_j[s .. s + w) in single precision, eight templates at a time against
// a run of lags held in registers, each lane's argmax updated as the run
// finishes (the correlations are never stored). The window statistics, the flat-window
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
#include <limits>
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

// One run of a block: the sums of eight templates against `lanes` lags from
// slide s0, then each lane's running argmax. `templates`: w rows of
// kTemplates floats (template b's sample k at [k * kTemplates + b]); `x`: the
// lagged channel from slide s0 on; `scale`: 1 / (sqrt(w) sd) of those slides,
// 0 for a flat one (or one past the last lag); best[b * lanes + v] and
// best_s[...]: the largest R of lane v of template b so far and its slide
// (strictly larger only, so the first in s order; -1 for none yet).
using Kernel = void (*)(const float* templates, const float* x, int w, const double* scale, int s0,
                        double* best, double* best_s);

// Lags per run of each kernel.
constexpr int kAvx512Lags = 32, kAvx2Lags = 8, kGenericLags = 8;

void GenericKernel(const float* templates, const float* x, int w, const double* scale, int s0,
                   double* best, double* best_s) {
  float sums[kTemplates][kGenericLags] = {};
  for (int k = 0; k < w; ++k) {
    const float* t = templates + static_cast<size_t>(k) * kTemplates;
    for (int b = 0; b < kTemplates; ++b) {
      for (int v = 0; v < kGenericLags; ++v) sums[b][v] = std::fma(t[b], x[k + v], sums[b][v]);
    }
  }
  for (int b = 0; b < kTemplates; ++b) {
    for (int v = 0; v < kGenericLags; ++v) {
      const double r = static_cast<double>(sums[b][v]) * scale[v];
      double& lane = best[b * kGenericLags + v];
      if (scale[v] != 0.0 && r > lane) {
        lane = r;
        best_s[b * kGenericLags + v] = s0 + v;
      }
    }
  }
}

#if BODYSCHEMA_X86_KERNELS
__attribute__((target("avx2,fma"))) void Avx2Kernel(const float* templates, const float* x, int w,
                                                    const double* scale, int s0, double* best,
                                                    double* best_s) {
  __m256 sums[kTemplates];
  for (__m256& s : sums) s = _mm256_setzero_ps();
  for (int k = 0; k < w; ++k) {
    const __m256 xv = _mm256_loadu_ps(x + k);
    const float* t = templates + static_cast<size_t>(k) * kTemplates;
    for (int b = 0; b < kTemplates; ++b) sums[b] = _mm256_fmadd_ps(_mm256_set1_ps(t[b]), xv, sums[b]);
  }
  const __m256d zero = _mm256_setzero_pd();
  const __m256d slide = _mm256_add_pd(_mm256_set1_pd(s0), _mm256_set_pd(3, 2, 1, 0));
  for (int b = 0; b < kTemplates; ++b) {
    for (int q = 0; q < 2; ++q) {  // two halves of four lanes in double
      const __m128 half = q ? _mm256_extractf128_ps(sums[b], 1) : _mm256_castps256_ps128(sums[b]);
      const __m256d sc = _mm256_loadu_pd(scale + 4 * q);
      const __m256d r = _mm256_mul_pd(_mm256_cvtps_pd(half), sc);
      double* lane = best + b * kAvx2Lags + 4 * q;
      double* lane_s = best_s + b * kAvx2Lags + 4 * q;
      const __m256d old = _mm256_loadu_pd(lane);
      const __m256d better = _mm256_and_pd(_mm256_cmp_pd(r, old, _CMP_GT_OQ),
                                           _mm256_cmp_pd(sc, zero, _CMP_NEQ_OQ));
      _mm256_storeu_pd(lane, _mm256_blendv_pd(old, r, better));
      const __m256d s = _mm256_add_pd(slide, _mm256_set1_pd(4 * q));
      _mm256_storeu_pd(lane_s, _mm256_blendv_pd(_mm256_loadu_pd(lane_s), s, better));
    }
  }
}

// GCC 12's avx512fintrin.h trips -Wuninitialized on its own _mm512_undefined
// inside the conversions below: a false positive of the header.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
__attribute__((target("avx512f"))) void Avx512Kernel(const float* templates, const float* x,
                                                     int w, const double* scale, int s0,
                                                     double* best, double* best_s) {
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
  const __m512d zero = _mm512_setzero_pd();
  const __m512d lanes = _mm512_set_pd(7, 6, 5, 4, 3, 2, 1, 0);
  for (int b = 0; b < kTemplates; ++b) {
    // four quarters of eight lanes, each widened to double (the extract's
    // index must be a constant)
    const __m256 quarters[4] = {
        _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(low[b]), 0)),
        _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(low[b]), 1)),
        _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(high[b]), 0)),
        _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(high[b]), 1))};
    for (int q = 0; q < 4; ++q) {
      const __m256 part = quarters[q];
      const __m512d sc = _mm512_loadu_pd(scale + 8 * q);
      const __m512d r = _mm512_mul_pd(_mm512_cvtps_pd(part), sc);
      double* lane = best + b * kAvx512Lags + 8 * q;
      double* lane_s = best_s + b * kAvx512Lags + 8 * q;
      const __m512d old = _mm512_loadu_pd(lane);
      const __mmask8 better = _mm512_cmp_pd_mask(r, old, _CMP_GT_OQ) &
                              _mm512_cmp_pd_mask(sc, zero, _CMP_NEQ_OQ);
      _mm512_storeu_pd(lane, _mm512_mask_mov_pd(old, better, r));
      const __m512d s = _mm512_add_pd(lanes, _mm512_set1_pd(s0 + 8 * q));
      _mm512_storeu_pd(lane_s, _mm512_mask_mov_pd(_mm512_loadu_pd(lane_s), better, s));
    }
  }
}
#pragma GCC diagnostic pop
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
    const int n = windows.num_sensors, w = windows.window;
    const int num_lags = 2 * windows.max_lag + 1;
    result->Resize(n);
    Prepare(windows);
    const double work = static_cast<double>(n) * n * num_lags * w;
    const int threads = ThreadsFor(work, threads_, n);
    SplitOverChannels(threads, [&](int, int first, int step) {
      for (int j = first; j < n; j += step) SearchChannel(windows, j, result);
    });
  }

  void SearchPairs(const SensorWindows& windows, std::span<const SensorPair> pairs,
                   PairLagResult* result) override {
    const int n = windows.num_sensors;
    by_channel_.Build(pairs, n);
    result->Resize(pairs.size());
    Prepare(windows);
    const double work =
        static_cast<double>(pairs.size()) * (2 * windows.max_lag + 1) * windows.window;
    const int threads = ThreadsFor(work, threads_, n);
    SplitOverChannels(threads, [&](int, int first, int step) {
      for (int j = first; j < n; j += step) SearchChannelPairs(windows, j, pairs, result);
    });
  }

 private:
  // The operands in float32: channels padded with zeros, templates in blocks
  // of eight transposed so that one sample's eight values are adjacent.
  void Prepare(const SensorWindows& windows) {
    const int n = windows.num_sensors, w = windows.window, L = windows.length();
    stats_.Compute(windows);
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
  }

  // The slides' scales of channel j, 0 past the last lag so those lanes never win.
  std::vector<double> ChannelScale(int j, int num_lags) const {
    std::vector<double> scale(static_cast<size_t>(num_lags) + lags_per_run_, 0.0);
    std::copy(stats_.lag_scale(j), stats_.lag_scale(j) + num_lags, scale.begin());
    return scale;
  }

  // One block of eight templates against channel j: chosen[b], the slide of
  // template b's peak (-1: none). eq. (3) across the lanes: the largest R,
  // and of equal ones the smallest slide, which is the first maximum in s
  // order (s = T - dt).
  void BlockPeaks(const float* block, int j, int w, int num_lags, const std::vector<double>& scale,
                  int chosen[kTemplates]) const {
    const int lanes = lags_per_run_;
    const float* x = channels_.data() + static_cast<size_t>(j) * stride_;
    double best[kTemplates * kAvx512Lags], best_s[kTemplates * kAvx512Lags];
    std::fill(best, best + kTemplates * lanes, -std::numeric_limits<double>::infinity());
    std::fill(best_s, best_s + kTemplates * lanes, -1.0);
    for (int s0 = 0; s0 < num_lags; s0 += lanes) {
      kernel_(block, x + s0, w, scale.data() + s0, s0, best, best_s);
    }
    for (int b = 0; b < kTemplates; ++b) {
      chosen[b] = -1;
      double peak = 0.0;
      for (int v = 0; v < lanes; ++v) {
        const int s = static_cast<int>(best_s[b * lanes + v]);
        if (s < 0) continue;
        const double r = best[b * lanes + v];
        if (chosen[b] < 0 || r > peak || (r == peak && s < chosen[b])) chosen[b] = s, peak = r;
      }
    }
  }

  void SearchChannel(const SensorWindows& windows, int j, LagSearchResult* result) const {
    if (!stats_.any_lag_unflat(j)) return;
    const int n = windows.num_sensors, w = windows.window, num_lags = 2 * windows.max_lag + 1;
    const std::vector<double> scale = ChannelScale(j, num_lags);
    int chosen[kTemplates];
    for (int i0 = 0; i0 < n; i0 += kTemplates) {
      BlockPeaks(templates_.data() + static_cast<size_t>(i0 / kTemplates) * w * kTemplates, j, w,
                 num_lags, scale, chosen);
      for (int b = 0; b < kTemplates && i0 + b < n; ++b) {
        const int i = i0 + b;
        if (!stats_.template_unflat(i) || chosen[b] < 0) continue;
        stats_.RecordPeak(i, j, chosen[b], result);  // the peak in float64
      }
    }
  }

  // Channel j's pairs, their templates gathered eight at a time into a block
  // (each lane computes alone: a template's lane does not change its bits).
  void SearchChannelPairs(const SensorWindows& windows, int j, std::span<const SensorPair> pairs,
                          PairLagResult* result) const {
    if (!stats_.any_lag_unflat(j)) return;
    const int w = windows.window, num_lags = 2 * windows.max_lag + 1;
    const std::vector<double> scale = ChannelScale(j, num_lags);
    const int* listed = by_channel_.of(j);
    const int count = by_channel_.count(j);
    std::vector<float> block(static_cast<size_t>(w) * kTemplates, 0.0f);
    int chosen[kTemplates];
    for (int k0 = 0; k0 < count; k0 += kTemplates) {
      const int size = std::min(kTemplates, count - k0);
      for (int b = 0; b < size; ++b) {
        const int i = pairs[listed[k0 + b]].i;
        const float* source =
            templates_.data() + static_cast<size_t>(i / kTemplates) * w * kTemplates;
        for (int k = 0; k < w; ++k) {
          block[k * kTemplates + b] = source[k * kTemplates + i % kTemplates];
        }
      }
      BlockPeaks(block.data(), j, w, num_lags, scale, chosen);
      for (int b = 0; b < size; ++b) {
        const int k = listed[k0 + b], i = pairs[k].i;
        if (!stats_.template_unflat(i) || chosen[b] < 0) continue;
        stats_.RecordPairPeak(i, j, chosen[b], k, result);
      }
    }
  }

  int threads_;
  Kernel kernel_;
  int lags_per_run_;
  WindowStatistics stats_;
  PairsByChannel by_channel_;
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
