// The FFT lag search: every template's correlation with every lagged channel
// as an inverse FFT of the product of their spectra, in float32, with the
// argmax over slides kept per lane (the correlations are never stored). The
// window statistics, the flat-window decisions and the peak at the chosen lag
// are the direct backend's, in float64 (window_statistics.hpp).
//
// Work per pair: one inverse complex FFT of length N shared by two templates
// (template p in the real part, q in the imaginary part: both correlations are
// real), so ~2.5 N log2 N flops against the direct form's 2 w (2T + 1). Pairs
// run in lanes of a vector (V couples of templates against one channel), so
// every butterfly is one vector operation and needs no shuffles.
//
// The spectra of the templates and channels come from a float64 FFT, rounded
// to float32. The file is compiled with -ffp-contract=off, and the kernels use
// only +, -, * on the compiler's vector types: each lane of each kernel runs
// the same IEEE operations, so every kernel gives the same bits.
#include "core/fft_lag_search.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <numbers>
#include <vector>

#include "core/aligned_buffer.hpp"
#include "core/channel_threads.hpp"
#include "core/fft_kernels.hpp"
#include "core/window_statistics.hpp"

namespace bodyschema::internal {

namespace {

class FftLagSearch final : public LagSearch {
 public:
  FftLagSearch(int threads, FftKernel kernel) : threads_(std::max(1, threads)) {
    if (kernel == FftKernel::kBest) {
      kernel = FftKernelSupported(FftKernel::kAvx512) ? FftKernel::kAvx512
               : FftKernelSupported(FftKernel::kAvx2) ? FftKernel::kAvx2
                                                      : FftKernel::kGeneric;
    }
    kernels_ = {&GenericSpectra, &GenericBlock};
#if BODYSCHEMA_X86_KERNELS
    if (kernel == FftKernel::kAvx512) kernels_ = {&Avx512Spectra, &Avx512Block};
    if (kernel == FftKernel::kAvx2) kernels_ = {&Avx2Spectra, &Avx2Block};
#endif
  }
  LagSearchBackend backend() const override { return LagSearchBackend::kFft; }

  void Search(const SensorWindows& windows, LagSearchResult* result) override {
    const int n = windows.num_sensors, num_lags = 2 * windows.max_lag + 1;
    result->Resize(n);
    const double work =
        static_cast<double>(n) * n * num_lags * windows.window;  // the direct form's
    const int threads = Prepare(windows, work);
    SplitOverChannels(threads, [&](int t, int first, int step) {
      block_scratch_[t].Assign(2 * static_cast<size_t>(tables_.n) * sizeof(Lanes));
      std::vector<float> scale(num_lags);
      for (int j = first; j < n; j += step) {
        SearchChannel(windows, j, scale, block_scratch_[t], result);
      }
    });
  }

  void SearchPairs(const SensorWindows& windows, std::span<const SensorPair> pairs,
                   PairLagResult* result) override {
    const int n = windows.num_sensors, num_lags = 2 * windows.max_lag + 1;
    by_channel_.Build(pairs, n);
    result->Resize(pairs.size());
    const double work = static_cast<double>(pairs.size()) * num_lags * windows.window;
    const int threads = Prepare(windows, work);
    gather_scratch_.resize(threads);
    SplitOverChannels(threads, [&](int t, int first, int step) {
      block_scratch_[t].Assign(2 * static_cast<size_t>(tables_.n) * sizeof(Lanes));
      gather_scratch_[t].Assign((static_cast<size_t>(tables_.n) / 2 + 1) * 4 * sizeof(Lanes));
      std::vector<float> scale(num_lags);
      for (int j = first; j < n; j += step) {
        SearchChannelPairs(windows, j, pairs, scale, t, result);
      }
    });
  }

 private:
  // The statistics, the tables and every sensor's spectra; the threads the
  // search of `work` multiply-adds uses.
  int Prepare(const SensorWindows& windows, double work) {
    const int n = windows.num_sensors, w = windows.window, T = windows.max_lag;
    stats_.Compute(windows);
    const int n_fft = FftLength(w, T);
    if (tables_.n != n_fft) tables_.Make(n_fft);
    const int h = n_fft / 2;
    const int blocks = (n + 2 * kLanes - 1) / (2 * kLanes);
    templates_.Assign(static_cast<size_t>(blocks) * (h + 1) * 4 * sizeof(Lanes));
    channel_re_.resize(static_cast<size_t>(n) * (h + 1));
    channel_im_.resize(static_cast<size_t>(n) * (h + 1));
    channel_rms_.resize(n);
    const int threads = ThreadsFor(work, threads_, n);
    spectra_scratch_.resize(threads);
    block_scratch_.resize(threads);
    // A thread takes the spectra of kLanes sensors at a time (two groups of
    // eight): the templates that share a vector of the blocks, so that no two
    // threads write into one vector.
    const int groups = (n + kDoubleLanes - 1) / kDoubleLanes;
    constexpr int kGroupsPerVector = kLanes / kDoubleLanes;
    SplitOverChannels(threads, [&](int t, int first, int step) {
      spectra_scratch_[t].Assign(2 * static_cast<size_t>(n_fft) * sizeof(DoubleLanes));
      for (int u = first; u * kGroupsPerVector < groups; u += step) {
        for (int g = u * kGroupsPerVector; g < std::min(groups, (u + 1) * kGroupsPerVector); ++g) {
          Spectra(windows, g, spectra_scratch_[t]);
        }
      }
    });
    return threads;
  }

  // Sensors 8g .. 8g + 7: their templates' spectra into the blocks (couple v
  // of block b: templates 2Vb + v and 2Vb + V + v), their channels' spectra
  // divided by the channels' root mean square.
  void Spectra(const SensorWindows& windows, int g, const AlignedBuffer& scratch) {
    const int n = windows.num_sensors, h = tables_.n / 2;
    DoubleLanes* re = static_cast<DoubleLanes*>(scratch.data());
    DoubleLanes* im = re + tables_.n;
    const double* sequences[kDoubleLanes] = {};
    for (int v = 0; v < kDoubleLanes && g * kDoubleLanes + v < n; ++v) {
      sequences[v] = stats_.normalised_template(g * kDoubleLanes + v);
    }
    kernels_.spectra(tables_, sequences, windows.window, re, im);
    for (int v = 0; v < kDoubleLanes && g * kDoubleLanes + v < n; ++v) {
      const int c = g * kDoubleLanes + v;
      const int block = c / (2 * kLanes), lane = c % kLanes, part = (c % (2 * kLanes)) / kLanes;
      Lanes* base = static_cast<Lanes*>(templates_.data()) + static_cast<size_t>(block) * (h + 1) * 4;
      for (int k = 0; k <= h; ++k) {
        base[4 * k + 2 * part][lane] = static_cast<float>(re[k][v]);
        base[4 * k + 2 * part + 1][lane] = static_cast<float>(im[k][v]);
      }
    }
    for (int v = 0; v < kDoubleLanes && g * kDoubleLanes + v < n; ++v) {
      sequences[v] = stats_.centred(g * kDoubleLanes + v);
    }
    kernels_.spectra(tables_, sequences, windows.length(), re, im);
    for (int v = 0; v < kDoubleLanes && g * kDoubleLanes + v < n; ++v) {
      const int c = g * kDoubleLanes + v, L = windows.length();
      const double sum2 = stats_.centred_sum_squares(c);
      const double rms = sum2 > 0.0 ? std::sqrt(sum2 / L) : 1.0;
      channel_rms_[c] = rms;
      float* out_re = channel_re_.data() + static_cast<size_t>(c) * (h + 1);
      float* out_im = channel_im_.data() + static_cast<size_t>(c) * (h + 1);
      for (int k = 0; k <= h; ++k) {
        out_re[k] = static_cast<float>(re[k][v] / rms);
        out_im[k] = static_cast<float>(im[k][v] / rms);
      }
    }
  }

  // What a block against channel j reads but its templates; `scale` filled.
  BlockInput ChannelInput(int j, int num_lags, std::vector<float>& scale) const {
    const int h = tables_.n / 2;
    const double* lag_scale = stats_.lag_scale(j);
    const double factor = channel_rms_[j] / tables_.n;
    for (int s = 0; s < num_lags; ++s) scale[s] = static_cast<float>(lag_scale[s] * factor);
    BlockInput in;
    in.num_lags = num_lags;
    in.tables = &tables_;
    in.channel_re = channel_re_.data() + static_cast<size_t>(j) * (h + 1);
    in.channel_im = channel_im_.data() + static_cast<size_t>(j) * (h + 1);
    in.scale = scale.data();
    return in;
  }

  // Channel j's pairs, their templates' spectra gathered 32 at a time into a
  // block (each lane computes alone: a template's lane does not change its bits).
  void SearchChannelPairs(const SensorWindows& windows, int j, std::span<const SensorPair> pairs,
                          std::vector<float>& scale, int thread, PairLagResult* result) const {
    if (!stats_.any_lag_unflat(j)) return;
    const int h = tables_.n / 2, per_block = 2 * kLanes;
    BlockInput in = ChannelInput(j, 2 * windows.max_lag + 1, scale);
    BlockOutput out;
    out.re = static_cast<Lanes*>(block_scratch_[thread].data());
    out.im = out.re + tables_.n;
    Lanes* gathered = static_cast<Lanes*>(gather_scratch_[thread].data());
    const Lanes* templates = static_cast<const Lanes*>(templates_.data());
    const int* listed = by_channel_.of(j);
    const int count = by_channel_.count(j);
    for (int k0 = 0; k0 < count; k0 += per_block) {
      const int size = std::min(per_block, count - k0);
      for (int c = 0; c < size; ++c) {
        const int i = pairs[listed[k0 + c]].i;
        const Lanes* source = templates + static_cast<size_t>(i / per_block) * (h + 1) * 4;
        const int from_lane = i % kLanes, from_part = (i % per_block) / kLanes;
        const int lane = c % kLanes, part = c / kLanes;
        for (int k = 0; k <= h; ++k) {
          gathered[4 * k + 2 * part][lane] = source[4 * k + 2 * from_part][from_lane];
          gathered[4 * k + 2 * part + 1][lane] = source[4 * k + 2 * from_part + 1][from_lane];
        }
      }
      in.templates = gathered;
      kernels_.block(in, &out);
      for (int c = 0; c < size; ++c) {
        const int k = listed[k0 + c], i = pairs[k].i, lane = c % kLanes;
        if (!stats_.template_unflat(i)) continue;
        const float slide = c < kLanes ? out.slide_p[lane] : out.slide_q[lane];
        if (slide < 0.0f) continue;
        stats_.RecordPairPeak(i, j, static_cast<int>(slide), k, result);
      }
    }
  }

  void SearchChannel(const SensorWindows& windows, int j, std::vector<float>& scale,
                     const AlignedBuffer& scratch, LagSearchResult* result) const {
    if (!stats_.any_lag_unflat(j)) return;
    const int n = windows.num_sensors, T = windows.max_lag, num_lags = 2 * T + 1;
    const int h = tables_.n / 2, per_block = 2 * kLanes;
    BlockInput in = ChannelInput(j, num_lags, scale);
    BlockOutput out;
    out.re = static_cast<Lanes*>(scratch.data());
    out.im = out.re + tables_.n;
    const Lanes* templates = static_cast<const Lanes*>(templates_.data());
    for (int i0 = 0, block = 0; i0 < n; i0 += per_block, ++block) {
      in.templates = templates + static_cast<size_t>(block) * (h + 1) * 4;
      kernels_.block(in, &out);
      for (int c = 0; c < per_block && i0 + c < n; ++c) {
        const int i = i0 + c, lane = c % kLanes;
        if (!stats_.template_unflat(i)) continue;
        const float slide = c < kLanes ? out.slide_p[lane] : out.slide_q[lane];
        if (slide < 0.0f) continue;
        stats_.RecordPeak(i, j, static_cast<int>(slide), result);
      }
    }
  }

  int threads_;
  Kernels kernels_;
  Tables tables_;
  WindowStatistics stats_;
  AlignedBuffer templates_;  // Lanes
  std::vector<float> channel_re_, channel_im_;
  std::vector<double> channel_rms_;
  // one transform buffer per thread
  std::vector<AlignedBuffer> spectra_scratch_;  // DoubleLanes
  std::vector<AlignedBuffer> block_scratch_;    // Lanes
  std::vector<AlignedBuffer> gather_scratch_;   // Lanes: a block of a channel's pairs
  PairsByChannel by_channel_;
};

}  // namespace

bool FftKernelSupported(FftKernel kernel) {
  switch (kernel) {
    case FftKernel::kBest:
    case FftKernel::kGeneric:
      return true;
    case FftKernel::kAvx512:
#if BODYSCHEMA_X86_KERNELS
      return __builtin_cpu_supports("avx512f");
#else
      return false;
#endif
    case FftKernel::kAvx2:
#if BODYSCHEMA_X86_KERNELS
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
  }
  return false;
}

int FftLength(int window, int max_lag) {
  int n = 2;
  while (n < window + 2 * max_lag) n *= 2;
  return n;
}

std::unique_ptr<LagSearch> CreateFftLagSearch(int threads, FftKernel kernel) {
  return std::make_unique<FftLagSearch>(threads, kernel);
}

}  // namespace bodyschema::internal
