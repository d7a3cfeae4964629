// The FFT lag search's kernels: the transforms, the spectra and the block
// kernel, each compiled per instruction set. Included by fft_lag_search.cpp
// only (and so with its -ffp-contract=off): its header comment says why every
// kernel gives the same bits. Internal.
#ifndef BODYSCHEMA_SRC_CORE_FFT_KERNELS_HPP_
#define BODYSCHEMA_SRC_CORE_FFT_KERNELS_HPP_

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define BODYSCHEMA_X86_KERNELS 1
#endif

namespace bodyschema::internal {

namespace {

constexpr int kLanes = 16;  // couples of templates per block: 2 kLanes templates
typedef float Lanes __attribute__((vector_size(kLanes * sizeof(float)), aligned(64)));
typedef int LaneMask __attribute__((vector_size(kLanes * sizeof(int))));
constexpr int kDoubleLanes = 8;  // sequences per float64 forward transform
static_assert(kLanes % kDoubleLanes == 0);
typedef double DoubleLanes __attribute__((vector_size(kDoubleLanes * sizeof(double)), aligned(64)));

int Log2(int n) {
  int log = 0;
  while ((1 << log) < n) ++log;
  return log;
}

// One radix-2 butterfly: (u, x) -> (u + w x, u - w x).
template <typename Vector, typename Scalar>
__attribute__((always_inline)) inline void Butterfly(Vector& r0, Vector& i0, Vector& r1, Vector& i1,
                                                     Scalar wr, Scalar wi) {
  const Vector vr = r1 * wr - i1 * wi;
  const Vector vi = r1 * wi + i1 * wr;
  const Vector ur = r0, ui = i0;
  r0 = ur + vr, i0 = ui + vi;
  r1 = ur - vr, i1 = ui - vi;
}

// A radix-2 decimation-in-time FFT of length n on split real and imaginary
// parts already in bit-reversed order, each element a vector of independent
// transforms. The stage of half h uses the twiddles at [h - 1, 2h - 1) of the
// tables (exp(-i pi k / h) forward, exp(+i pi k / h) inverse); the first
// stage's twiddle is 1. Stages h and 2h run in one pass over memory (each
// element's operations as in two passes, in the same order: the same bits),
// so the transform passes over its data half as often.
template <typename Vector, typename Scalar>
__attribute__((always_inline)) inline void RadixTwoStages(Vector* re, Vector* im, int n,
                                                          const Scalar* twiddle_re,
                                                          const Scalar* twiddle_im) {
  int half = 1;
  for (; 2 * half < n; half *= 4) {  // stages half and 2 half
    const Scalar* wr = twiddle_re + (half - 1);
    const Scalar* wi = twiddle_im + (half - 1);
    const Scalar* wr2 = twiddle_re + (2 * half - 1);
    const Scalar* wi2 = twiddle_im + (2 * half - 1);
    for (int start = 0; start < n; start += 4 * half) {
      Vector* r = re + start;
      Vector* i = im + start;
      for (int k = 0; k < half; ++k) {
        Vector r0 = r[k], i0 = i[k], r1 = r[k + half], i1 = i[k + half];
        Vector r2 = r[k + 2 * half], i2 = i[k + 2 * half], r3 = r[k + 3 * half],
               i3 = i[k + 3 * half];
        if (half == 1) {  // twiddle 1
          Vector ur = r0, ui = i0;
          r0 = ur + r1, i0 = ui + i1, r1 = ur - r1, i1 = ui - i1;
          ur = r2, ui = i2;
          r2 = ur + r3, i2 = ui + i3, r3 = ur - r3, i3 = ui - i3;
        } else {
          Butterfly(r0, i0, r1, i1, wr[k], wi[k]);
          Butterfly(r2, i2, r3, i3, wr[k], wi[k]);
        }
        Butterfly(r0, i0, r2, i2, wr2[k], wi2[k]);
        Butterfly(r1, i1, r3, i3, wr2[k + half], wi2[k + half]);
        r[k] = r0, i[k] = i0, r[k + half] = r1, i[k + half] = i1;
        r[k + 2 * half] = r2, i[k + 2 * half] = i2;
        r[k + 3 * half] = r3, i[k + 3 * half] = i3;
      }
    }
  }
  if (half < n) {  // an odd number of stages: the last alone
    if (half == 1) {
      for (int start = 0; start < n; start += 2) {
        const Vector ur = re[start], ui = im[start], vr = re[start + 1], vi = im[start + 1];
        re[start] = ur + vr, im[start] = ui + vi;
        re[start + 1] = ur - vr, im[start + 1] = ui - vi;
      }
      return;
    }
    const Scalar* wr = twiddle_re + (half - 1);
    const Scalar* wi = twiddle_im + (half - 1);
    for (int k = 0; k < half; ++k)
      Butterfly(re[k], im[k], re[k + half], im[k + half], wr[k], wi[k]);
  }
}

// The transform's tables, made once per length.
struct Tables {
  int n = 0;
  std::vector<int> bitrev;
  std::vector<double> forward_re, forward_im;  // exp(-i pi k / h), float64
  std::vector<float> inverse_re, inverse_im;   // exp(+i pi k / h), rounded to float32

  void Make(int length) {
    n = length;
    const int log = Log2(n);
    bitrev.resize(n);
    for (int k = 0; k < n; ++k) {
      int r = 0;
      for (int b = 0; b < log; ++b) r |= ((k >> b) & 1) << (log - 1 - b);
      bitrev[k] = r;
    }
    forward_re.assign(n, 0.0), forward_im.assign(n, 0.0);
    inverse_re.assign(n, 0.0f), inverse_im.assign(n, 0.0f);
    for (int half = 1; half < n; half <<= 1) {
      for (int k = 0; k < half; ++k) {
        const double angle = std::numbers::pi * k / half;
        const double c = std::cos(angle), s = std::sin(angle);
        forward_re[half - 1 + k] = c, forward_im[half - 1 + k] = -s;
        // |error| <= u each: the mu of the bound in lag_search.hpp
        inverse_re[half - 1 + k] = static_cast<float>(c);
        inverse_im[half - 1 + k] = static_cast<float>(s);
      }
    }
  }
};

// Eight real sequences' spectra at once, in float64: sequence v of length
// `length` (zero-padded to N) in lane v; a null sequence is zeros.
// `re`, `im`: N vectors each of scratch; on return bins 0 .. N/2 hold the spectra.
__attribute__((always_inline)) inline void ForwardSpectra(const Tables& tables,
                                                          const double* const* sequences,
                                                          int length, DoubleLanes* re,
                                                          DoubleLanes* im) {
  const int n = tables.n;
  for (int k = 0; k < n; ++k) re[k] = im[k] = DoubleLanes{};
  for (int v = 0; v < kDoubleLanes; ++v) {
    if (!sequences[v]) continue;
    for (int k = 0; k < length; ++k) re[tables.bitrev[k]][v] = sequences[v][k];
  }
  RadixTwoStages(re, im, n, tables.forward_re.data(), tables.forward_im.data());
}

// What one block (kLanes couples of templates against channel j) reads.
struct BlockInput {
  int num_lags = 0;
  const Tables* tables = nullptr;
  const Lanes* templates = nullptr;   // (N/2 + 1) x {p re, p im, q re, q im}
  const float* channel_re = nullptr;  // channel j's spectrum, N/2 + 1 bins
  const float* channel_im = nullptr;
  // per slide: rms_j / (N sqrt(w) sd_j(s)), 0 if flat (the channel's
  // spectrum is divided by rms_j, its buffer's root mean square, so that
  // float32 holds it whatever the data's scale)
  const float* scale = nullptr;
};

// The block's output: each lane's first maximum over the slides (in s order)
// of template p (the real part) and q (the imaginary part), and its slide.
struct BlockOutput {
  Lanes* re = nullptr;  // scratch, N each
  Lanes* im = nullptr;
  Lanes best_p, best_q;
  Lanes slide_p, slide_q;  // -1: no unflat slide
};

// The kernel: Z = conj(A_p) X + i conj(A_q) X over the whole spectrum (the
// upper half from the lower by symmetry), written in bit-reversed order;
// an inverse radix-2 FFT; the argmax of Re and Im times each slide's scale.
__attribute__((always_inline)) inline void BlockKernel(const BlockInput& in, BlockOutput* out) {
  const Tables& tables = *in.tables;
  const int n = tables.n, h = n / 2;
  const int* bitrev = tables.bitrev.data();
  Lanes* re = out->re;
  Lanes* im = out->im;
  for (int k = 0; k <= h; ++k) {
    const Lanes* a = in.templates + 4 * static_cast<size_t>(k);
    const float xr = in.channel_re[k], xi = in.channel_im[k];
    const Lanes p = a[0] * xr + a[1] * xi;   // Re conj(A_p) X
    const Lanes q = a[0] * xi - a[1] * xr;   // Im conj(A_p) X
    const Lanes p2 = a[2] * xr + a[3] * xi;  // Re conj(A_q) X
    const Lanes q2 = a[2] * xi - a[3] * xr;  // Im conj(A_q) X
    re[bitrev[k]] = p - q2;
    im[bitrev[k]] = q + p2;
    if (k > 0 && k < h) {  // Z[N - k] = A_p conj(X) + i A_q conj(X)
      re[bitrev[n - k]] = p + q2;
      im[bitrev[n - k]] = p2 - q;
    }
  }
  RadixTwoStages(re, im, n, tables.inverse_re.data(), tables.inverse_im.data());
  Lanes best_p, best_q, slide_p, slide_q;
  for (int v = 0; v < kLanes; ++v) {
    best_p[v] = best_q[v] = -std::numeric_limits<float>::infinity();
    slide_p[v] = slide_q[v] = -1.0f;
  }
  for (int s = 0; s < in.num_lags; ++s) {
    const float scale = in.scale[s];
    if (scale == 0.0f) continue;  // a flat lagged window: no correlation
    const Lanes rp = re[s] * scale, rq = im[s] * scale;
    const Lanes slide = Lanes{} + static_cast<float>(s);
    const LaneMask up = rp > best_p, uq = rq > best_q;
    best_p = up ? rp : best_p;
    slide_p = up ? slide : slide_p;
    best_q = uq ? rq : best_q;
    slide_q = uq ? slide : slide_q;
  }
  out->best_p = best_p, out->best_q = best_q;
  out->slide_p = slide_p, out->slide_q = slide_q;
}

// One kernel's two entry points, compiled for one instruction set.
struct Kernels {
  void (*spectra)(const Tables&, const double* const*, int, DoubleLanes*, DoubleLanes*);
  void (*block)(const BlockInput&, BlockOutput*);
};

void GenericSpectra(const Tables& t, const double* const* x, int length, DoubleLanes* re,
                    DoubleLanes* im) {
  ForwardSpectra(t, x, length, re, im);
}
void GenericBlock(const BlockInput& in, BlockOutput* out) { BlockKernel(in, out); }
#if BODYSCHEMA_X86_KERNELS
__attribute__((target("avx2"))) void Avx2Spectra(const Tables& t, const double* const* x,
                                                 int length, DoubleLanes* re, DoubleLanes* im) {
  ForwardSpectra(t, x, length, re, im);
}
__attribute__((target("avx2"))) void Avx2Block(const BlockInput& in, BlockOutput* out) {
  BlockKernel(in, out);
}
__attribute__((target("avx512f"))) void Avx512Spectra(const Tables& t, const double* const* x,
                                                      int length, DoubleLanes* re,
                                                      DoubleLanes* im) {
  ForwardSpectra(t, x, length, re, im);
}
__attribute__((target("avx512f"))) void Avx512Block(const BlockInput& in, BlockOutput* out) {
  BlockKernel(in, out);
}
#endif

}  // namespace
}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_FFT_KERNELS_HPP_
