// The lag search: every backend against the definition, delayed copies,
// antisymmetry, flat windows.
#include "bodyschema/lag_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bodyschema/estimator.hpp"
#include "core/fft_lag_search.hpp"
#include "core/float32_lag_search.hpp"

namespace bodyschema {
namespace {

SensorWindows RandomWindows(int n, int w, int T, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> offset(-50.0, 50.0), scale(0.01, 100.0);
  SensorWindows windows{n, w, T, {}};
  windows.samples.resize(static_cast<size_t>(n) * windows.length());
  for (int c = 0; c < n; ++c) {
    const double o = offset(rng), s = scale(rng);
    for (int k = 0; k < windows.length(); ++k) {
      windows.samples[static_cast<size_t>(c) * windows.length() + k] = o + s * gauss(rng);
    }
  }
  return windows;
}

// Channel c is one white-noise base signal delayed by delays[c] samples:
// X_c(k) = base(k - delays[c]).
SensorWindows DelayedCopies(const std::vector<int>& delays, int w, int T, unsigned seed) {
  const int n = static_cast<int>(delays.size());
  SensorWindows windows{n, w, T, {}};
  const int L = windows.length(), pad = 4 * T + 8;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> base(L + 2 * pad);
  for (double& v : base) v = gauss(rng);
  windows.samples.resize(static_cast<size_t>(n) * L);
  for (int c = 0; c < n; ++c) {
    for (int k = 0; k < L; ++k) {
      windows.samples[static_cast<size_t>(c) * L + k] = base[pad + k - delays[c]];
    }
  }
  return windows;
}

// R_ij(dt) from the definition (eqs. 1, 2), two-pass, for the near-tie check.
double Pearson(const SensorWindows& windows, int i, int j, int dt) {
  const int w = windows.window, T = windows.max_lag;
  const double* a = windows.channel(i) + T;
  const double* b = windows.channel(j) + T - dt;
  double mean_a = 0.0, mean_b = 0.0;
  for (int k = 0; k < w; ++k) mean_a += a[k] / w, mean_b += b[k] / w;
  double cov = 0.0, var_a = 0.0, var_b = 0.0;
  for (int k = 0; k < w; ++k) {
    cov += (a[k] - mean_a) * (b[k] - mean_b);
    var_a += (a[k] - mean_a) * (a[k] - mean_a);
    var_b += (b[k] - mean_b) * (b[k] - mean_b);
  }
  return cov / std::sqrt(var_a * var_b);
}

// Sensor j's buffer and its lagged window at dt, from the definitions: the
// buffer's mean and sum of squares about it, the window's mean and variance.
struct WindowMoments {
  double buffer_mean = 0.0, buffer_sum2 = 0.0, mean = 0.0, var = 0.0;
};
WindowMoments MomentsOf(const SensorWindows& windows, int j, int dt) {
  const int w = windows.window, L = windows.length(), T = windows.max_lag;
  const double* x = windows.channel(j);
  WindowMoments m;
  for (int k = 0; k < L; ++k) m.buffer_mean += x[k] / L;
  for (int k = 0; k < L; ++k) m.buffer_sum2 += (x[k] - m.buffer_mean) * (x[k] - m.buffer_mean);
  const double* b = x + T - dt;
  for (int k = 0; k < w; ++k) m.mean += b[k] / w;
  for (int k = 0; k < w; ++k) m.var += (b[k] - m.mean) * (b[k] - m.mean) / w;
  return m;
}

// The float32 backend's near-tie bound for sensor j's lagged window at dt
// (lag_search.hpp): gamma_{w+2} sqrt(1 + m^2 / sd^2), m the window's mean
// about the whole buffer's mean.
double Float32Delta(const SensorWindows& windows, int j, int dt) {
  const WindowMoments m = MomentsOf(windows, j, dt);
  const int w = windows.window;
  const double u = std::ldexp(1.0, -24), gamma = (w + 2) * u / (1 - (w + 2) * u);
  const double offset = m.mean - m.buffer_mean;
  return gamma * std::sqrt(1.0 + offset * offset / m.var);
}

// The FFT backend's near-tie bound for sensor j's lagged window at dt
// (lag_search.hpp): 2 (|x_j| / sd) (g + e_N (1 + g)) + gamma_2.
double FftDelta(const SensorWindows& windows, int j, int dt) {
  const WindowMoments m = MomentsOf(windows, j, dt);
  const double u = std::ldexp(1.0, -24);
  auto gamma = [u](int k) { return k * u / (1 - k * u); };
  const double log2n = std::log2(internal::FftLength(windows.window, windows.max_lag)), mu = 2 * u;
  const double eta = mu + gamma(4) * (std::sqrt(2.0) + mu);
  const double e = log2n * eta / (1 - log2n * eta), g = std::sqrt(2.0) * gamma(3) + gamma(2);
  return 2 * std::sqrt(m.buffer_sum2 / m.var) * (g + e * (1 + g)) + gamma(2);
}

// The near-tie bound of a backend that computes in float32 (0 for the others).
double NearTieDelta(LagSearchBackend backend, const SensorWindows& windows, int j, int dt) {
  if (backend == LagSearchBackend::kFloat32) return Float32Delta(windows, j, dt);
  if (backend == LagSearchBackend::kFft) return FftDelta(windows, j, dt);
  return 0.0;
}

class LagSearchBackendTest : public ::testing::TestWithParam<LagSearchBackend> {};

TEST_P(LagSearchBackendTest, MatchesReferenceOnRandomInputs) {
  int near_ties = 0;
  struct Size { int n, w, T; };
  for (const Size size : {Size{3, 2, 0}, Size{4, 5, 3}, Size{5, 16, 6}, Size{8, 60, 90},
                          Size{6, 80, 200}, Size{9, 33, 17}, Size{19, 41, 37}}) {
    for (unsigned seed = 1; seed <= 4; ++seed) {
      SensorWindows windows = RandomWindows(size.n, size.w, size.T, seed * 7919 + size.n);
      auto reference = CreateLagSearch(LagSearchBackend::kReference);
      auto fast = CreateLagSearch(GetParam());
      LagSearchResult expected, actual;
      reference->Search(windows, &expected);
      fast->Search(windows, &actual);
      ASSERT_EQ(actual.num_sensors, size.n);
      for (size_t e = 0; e < expected.tdoa.size(); ++e) {
        ASSERT_EQ(actual.valid[e], expected.valid[e]) << "entry " << e;
        const int i = static_cast<int>(e) / size.n, j = static_cast<int>(e) % size.n;
        const bool float32 = GetParam() == LagSearchBackend::kFloat32 ||
                             GetParam() == LagSearchBackend::kFft;
        if (float32 && actual.valid[e] && actual.tdoa[e] != expected.tdoa[e]) {
          // a near-tie: float32's lag is within its bound of the best, and its
          // peak is the float64 correlation at that lag
          const double bound = NearTieDelta(GetParam(), windows, j, actual.tdoa[e]) +
                               NearTieDelta(GetParam(), windows, j, expected.tdoa[e]);
          const double at_its_lag = Pearson(windows, i, j, actual.tdoa[e]);
          EXPECT_GE(at_its_lag, expected.peak_correlation[e] - bound - 1e-12) << "entry " << e;
          EXPECT_NEAR(actual.peak_correlation[e], at_its_lag, 1e-9);
          ++near_ties;
          continue;
        }
        EXPECT_NEAR(actual.peak_correlation[e], expected.peak_correlation[e], 1e-9)
            << "n " << size.n << " w " << size.w << " T " << size.T << " entry " << e;
        // lags agree unless two lags tie to rounding
        if (actual.tdoa[e] != expected.tdoa[e]) {
          ADD_FAILURE() << "lag " << actual.tdoa[e] << " vs reference " << expected.tdoa[e]
                        << " (peaks " << actual.peak_correlation[e] << ", "
                        << expected.peak_correlation[e] << ")";
        }
      }
    }
  }
  RecordProperty("near_ties", near_ties);
}

TEST_P(LagSearchBackendTest, DelayedCopyGivesItsDelayWithTheDocumentedSign) {
  const int w = 60, T = 90;
  auto search = CreateLagSearch(GetParam());
  for (int k = -T; k <= T; ++k) {
    // channel 1 is channel 0 delayed by k samples
    const SensorWindows windows = DelayedCopies({0, k}, w, T, 100 + k + T);
    LagSearchResult result;
    search->Search(windows, &result);
    ASSERT_TRUE(result.valid[0 * 2 + 1] && result.valid[1 * 2 + 0]);
    // j = 1 sees the change k samples after i = 0: dT_01 = -k, dT_10 = +k
    EXPECT_EQ(result.tdoa[0 * 2 + 1], -k) << "k = " << k;
    EXPECT_EQ(result.tdoa[1 * 2 + 0], k) << "k = " << k;
    EXPECT_NEAR(result.peak_correlation[0 * 2 + 1], 1.0, 1e-12);
    EXPECT_EQ(result.tdoa[0], 0);
  }
}

TEST_P(LagSearchBackendTest, LagMatrixOfDelayedCopiesIsAntisymmetric) {
  const int w = 80, T = 200;
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> delay(-T / 2, T / 2);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<int> delays(10);
    for (int& d : delays) d = delay(rng);
    const SensorWindows windows = DelayedCopies(delays, w, T, 50 + trial);
    auto search = CreateLagSearch(GetParam());
    LagSearchResult result;
    search->Search(windows, &result);
    const int n = static_cast<int>(delays.size());
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        EXPECT_EQ(result.tdoa[i * n + j], -result.tdoa[j * n + i]);
        EXPECT_EQ(result.tdoa[i * n + j], delays[i] - delays[j]);
      }
    }
  }
}

TEST_P(LagSearchBackendTest, FlatWindowGivesNoMeasurementAndNoNan) {
  const int n = 4, w = 20, T = 10;
  SensorWindows windows = RandomWindows(n, w, T, 3);
  const int L = windows.length();
  // channel 1 dead (constant, not zero), channel 2 constant in its own window only
  for (int k = 0; k < L; ++k) windows.samples[1 * L + k] = 0.3;
  for (int k = T; k < T + w; ++k) windows.samples[2 * L + k] = -7.25;
  auto search = CreateLagSearch(GetParam());
  LagSearchResult result;
  search->Search(windows, &result);
  for (int other = 0; other < n; ++other) {
    EXPECT_FALSE(result.valid[1 * n + other]) << other;
    EXPECT_FALSE(result.valid[other * n + 1]) << other;
    EXPECT_FALSE(result.valid[2 * n + other]) << other;  // its template is flat
  }
  // other channels still see channel 2's lagged windows that are not flat
  EXPECT_TRUE(result.valid[0 * n + 2]);
  EXPECT_TRUE(result.valid[0 * n + 3]);
  for (size_t e = 0; e < result.tdoa.size(); ++e) {
    EXPECT_TRUE(std::isfinite(result.peak_correlation[e]));
    if (!result.valid[e]) {
      EXPECT_EQ(result.tdoa[e], 0);
      EXPECT_EQ(result.peak_correlation[e], 0.0);
    }
  }
}

TEST_P(LagSearchBackendTest, PeakIsACorrelation) {
  const SensorWindows windows = RandomWindows(6, 30, 12, 11);
  auto search = CreateLagSearch(GetParam());
  LagSearchResult result;
  search->Search(windows, &result);
  for (size_t e = 0; e < result.tdoa.size(); ++e) {
    EXPECT_LE(std::abs(result.peak_correlation[e]), 1.0);
    EXPECT_LE(std::abs(result.tdoa[e]), 12);
  }
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(result.tdoa[i * 6 + i], 0);
    EXPECT_NEAR(result.peak_correlation[i * 6 + i], 1.0, 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(AllBackends, LagSearchBackendTest,
                         ::testing::Values(LagSearchBackend::kReference,
                                           LagSearchBackend::kDirect, LagSearchBackend::kFloat32,
                                           LagSearchBackend::kFft),
                         [](const auto& info) { return LagSearchBackendName(info.param); });

TEST(LagSearchBackendNames, RoundTrip) {
  LagSearchBackend backend;
  for (auto b : {LagSearchBackend::kReference, LagSearchBackend::kDirect,
                 LagSearchBackend::kFloat32, LagSearchBackend::kFft, LagSearchBackend::kAuto}) {
    ASSERT_TRUE(ParseLagSearchBackend(LagSearchBackendName(b), &backend));
    EXPECT_EQ(backend, b);
  }
  EXPECT_FALSE(ParseLagSearchBackend("fftw", &backend));
}

// Threads change the speed, never a bit: a search large enough to be split
// gives exactly the one-thread result, dead channels included.
TEST_P(LagSearchBackendTest, AnyThreadCountGivesTheSameBits) {
  for (unsigned seed : {1u, 2u}) {
    SensorWindows windows = RandomWindows(24, 60, 90, seed);  // 6e6 multiply-adds: split
    for (int k = 0; k < windows.length(); ++k) windows.samples[5 * windows.length() + k] = 2.0;
    LagSearchResult one, many;
    CreateLagSearch(GetParam(), 1)->Search(windows, &one);
    for (int threads : {2, 3, 7}) {
      CreateLagSearch(GetParam(), threads)->Search(windows, &many);
      EXPECT_EQ(many.tdoa, one.tdoa) << threads;
      EXPECT_EQ(many.peak_correlation, one.peak_correlation) << threads;
      EXPECT_EQ(many.valid, one.valid) << threads;
    }
    EXPECT_EQ(one.valid[5 * 24 + 3], 0);  // the dead channel
  }
}

// auto is fft from kFftFromSensors sensors on; below, float32 where a vector
// kernel runs, else direct; and it says which.
TEST(LagSearchBackendNames, AutoChoosesByTheNumberOfSensors) {
  using internal::Float32Kernel;
  const bool vectorised = internal::Float32KernelSupported(Float32Kernel::kAvx512) ||
                          internal::Float32KernelSupported(Float32Kernel::kAvx2);
  const LagSearchBackend small = vectorised ? LagSearchBackend::kFloat32 : LagSearchBackend::kDirect;
  EXPECT_EQ(CreateLagSearch(LagSearchBackend::kAuto)->backend(), small);
  EXPECT_EQ(CreateLagSearch(LagSearchBackend::kAuto, 1, 8)->backend(), small);
  EXPECT_EQ(CreateLagSearch(LagSearchBackend::kAuto, 1, kFftFromSensors - 1)->backend(), small);
  EXPECT_EQ(CreateLagSearch(LagSearchBackend::kAuto, 1, kFftFromSensors)->backend(),
            LagSearchBackend::kFft);
  EXPECT_EQ(CreateLagSearch(LagSearchBackend::kAuto, 2, 1024)->backend(), LagSearchBackend::kFft);
  // a backend named is the backend used, whatever the size
  EXPECT_EQ(CreateLagSearch(LagSearchBackend::kDirect, 1, 1024)->backend(),
            LagSearchBackend::kDirect);
  EXPECT_EQ(CreateLagSearch(LagSearchBackend::kFft, 1, 8)->backend(), LagSearchBackend::kFft);
  EXPECT_EQ(EstimatorOptions().backend, LagSearchBackend::kAuto);  // the default
}

// Every kernel of a backend that this CPU supports gives its portable
// kernel's bits, on n sensors with a dead channel.
template <typename Kernel, typename Create, typename Supported>
void ExpectEveryKernelGivesTheSameBits(int n, Create create, Supported supported) {
  for (unsigned seed : {3u, 4u}) {
    SensorWindows windows = RandomWindows(n, 47, 45, seed);
    for (int k = 0; k < windows.length(); ++k) windows.samples[2 * windows.length() + k] = -1.5;
    LagSearchResult generic;
    create(Kernel::kGeneric)->Search(windows, &generic);
    for (Kernel kernel : {Kernel::kAvx2, Kernel::kAvx512, Kernel::kBest}) {
      if (!supported(kernel)) continue;
      LagSearchResult fast;
      create(kernel)->Search(windows, &fast);
      EXPECT_EQ(fast.tdoa, generic.tdoa);
      EXPECT_EQ(fast.peak_correlation, generic.peak_correlation);
      EXPECT_EQ(fast.valid, generic.valid);
    }
  }
}

// The float32 kernels: one fused multiply-add per sample, in sample order,
// in each. 13 sensors: a partial block of templates.
TEST(Float32LagSearch, EveryKernelGivesTheSameBits) {
  using internal::Float32Kernel;
  ExpectEveryKernelGivesTheSameBits<Float32Kernel>(
      13, [](Float32Kernel k) { return internal::CreateFloat32LagSearch(1, k); },
      internal::Float32KernelSupported);
}

// The backends that search in float32.
class Float32BackendTest : public ::testing::TestWithParam<LagSearchBackend> {};

// Periodic channels tie exactly in exact arithmetic (R(dt) = R(dt + period)),
// so float64 and float32 break the ties by rounding and may part: float32's
// lag must then be within the documented bound of the best, its peak the
// float64 correlation at its lag.
TEST_P(Float32BackendTest, NearTiesStayWithinTheDocumentedBound) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> gauss(0.0, 1.0);
  int ties = 0, parted = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 6, w = 70, T = 60, period = 5 + trial % 7;
    SensorWindows windows{n, w, T, {}};
    const int L = windows.length();
    windows.samples.resize(static_cast<size_t>(n) * L);
    for (int c = 0; c < n; ++c) {
      std::vector<double> cycle(period);
      for (double& v : cycle) v = gauss(rng);
      const double offset = 10.0 * gauss(rng);
      for (int k = 0; k < L; ++k) windows.samples[c * L + k] = offset + cycle[(k + c) % period];
    }
    LagSearchResult single, reference;
    CreateLagSearch(GetParam())->Search(windows, &single);
    CreateLagSearch(LagSearchBackend::kReference)->Search(windows, &reference);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const size_t e = static_cast<size_t>(i) * n + j;
        ASSERT_EQ(single.valid[e], reference.valid[e]);
        const int mine = single.tdoa[e], best = reference.tdoa[e];
        // the tie partner of the best lag, one period away, is within the bound
        const int partner = best - period >= -T ? best - period : best + period;
        const double gap = reference.peak_correlation[e] - Pearson(windows, i, j, partner);
        if (gap <= NearTieDelta(GetParam(), windows, j, best) +
                       NearTieDelta(GetParam(), windows, j, partner)) {
          ++ties;
        }
        if (mine == best) continue;
        ++parted;
        const double at_mine = Pearson(windows, i, j, mine);
        EXPECT_GE(at_mine, reference.peak_correlation[e] - NearTieDelta(GetParam(), windows, j, mine) -
                               NearTieDelta(GetParam(), windows, j, best) - 1e-12);
        EXPECT_NEAR(single.peak_correlation[e], at_mine, 1e-9);
      }
    }
  }
  EXPECT_GT(ties, 100);  // the test is where the bound matters
  RecordProperty("parted", parted);
}

// Where float32 and float64 pick the same lag, the float32 backend's peak is
// the direct backend's, bit for bit (it is recomputed in float64 the same way).
TEST_P(Float32BackendTest, PeaksAreTheDirectBackendsBits) {
  const SensorWindows windows = RandomWindows(10, 60, 90, 9);
  LagSearchResult direct, single;
  CreateLagSearch(LagSearchBackend::kDirect)->Search(windows, &direct);
  CreateLagSearch(GetParam())->Search(windows, &single);
  int same = 0;
  for (size_t e = 0; e < direct.tdoa.size(); ++e) {
    if (direct.tdoa[e] != single.tdoa[e]) continue;
    EXPECT_EQ(direct.peak_correlation[e], single.peak_correlation[e]) << e;
    ++same;
  }
  EXPECT_GE(same, 95);
}

INSTANTIATE_TEST_SUITE_P(Float32Backends, Float32BackendTest,
                         ::testing::Values(LagSearchBackend::kFloat32, LagSearchBackend::kFft),
                         [](const auto& info) { return LagSearchBackendName(info.param); });

// The FFT kernels: the same float32 operations in the same order in each
// lane, no fused multiply-adds. 37 sensors: a partial block of templates.
TEST(FftLagSearch, EveryKernelGivesTheSameBits) {
  using internal::FftKernel;
  ExpectEveryKernelGivesTheSameBits<FftKernel>(
      37, [](FftKernel k) { return internal::CreateFftLagSearch(1, k); },
      internal::FftKernelSupported);
}

// The transform is the smallest power of two that holds the buffer.
TEST(FftLagSearch, TransformLengthHoldsTheBuffer) {
  EXPECT_EQ(internal::FftLength(60, 90), 256);   // 240
  EXPECT_EQ(internal::FftLength(80, 200), 512);  // 480
  EXPECT_EQ(internal::FftLength(64, 32), 128);   // exactly 128
  EXPECT_EQ(internal::FftLength(2, 0), 2);
  EXPECT_EQ(internal::FftLength(1, 0), 2);
}

}  // namespace
}  // namespace bodyschema
