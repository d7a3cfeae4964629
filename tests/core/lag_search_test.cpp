// The lag search: every backend against the definition, delayed copies,
// antisymmetry, flat windows.
#include "bodyschema/lag_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

class LagSearchBackendTest : public ::testing::TestWithParam<LagSearchBackend> {};

TEST_P(LagSearchBackendTest, MatchesReferenceOnRandomInputs) {
  struct Size { int n, w, T; };
  for (const Size size : {Size{3, 2, 0}, Size{4, 5, 3}, Size{5, 16, 6}, Size{8, 60, 90},
                          Size{6, 80, 200}, Size{9, 33, 17}}) {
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
                                           LagSearchBackend::kDirect),
                         [](const auto& info) { return LagSearchBackendName(info.param); });

TEST(LagSearchBackendNames, RoundTrip) {
  LagSearchBackend backend;
  for (auto b : {LagSearchBackend::kReference, LagSearchBackend::kDirect}) {
    ASSERT_TRUE(ParseLagSearchBackend(LagSearchBackendName(b), &backend));
    EXPECT_EQ(backend, b);
  }
  EXPECT_FALSE(ParseLagSearchBackend("fft", &backend));
}

// Threads change the speed, never a bit: a search large enough to be split
// gives exactly the one-thread result, dead channels included.
TEST(DirectLagSearch, AnyThreadCountGivesTheSameBits) {
  for (unsigned seed : {1u, 2u}) {
    SensorWindows windows = RandomWindows(24, 60, 90, seed);  // 6e6 multiply-adds: split
    for (int k = 0; k < windows.length(); ++k) windows.samples[5 * windows.length() + k] = 2.0;
    LagSearchResult one, many;
    CreateLagSearch(LagSearchBackend::kDirect, 1)->Search(windows, &one);
    for (int threads : {2, 3, 7}) {
      CreateLagSearch(LagSearchBackend::kDirect, threads)->Search(windows, &many);
      EXPECT_EQ(many.tdoa, one.tdoa) << threads;
      EXPECT_EQ(many.peak_correlation, one.peak_correlation) << threads;
      EXPECT_EQ(many.valid, one.valid) << threads;
    }
    EXPECT_EQ(one.valid[5 * 24 + 3], 0);  // the dead channel
  }
}

}  // namespace
}  // namespace bodyschema
