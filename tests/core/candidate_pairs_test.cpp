// Lag searches over a list of pairs against the all-pairs search (the same
// bits on every pair kept, any order, any thread count), and candidate pairs
// against a brute-force ranking of every pair's correlation.
#include "bodyschema/candidate_pairs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "bodyschema/lag_search.hpp"

namespace bodyschema {
namespace {

// Sensors at random positions under smooth waves sweeping across them: near
// sensors correlate; channel 3 dead, channel 7 flat in its own window.
SensorWindows SweptWindows(int n, int w, int T, unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.05);
  SensorWindows windows{n, w, T, {}};
  const int L = windows.length();
  windows.samples.resize(static_cast<size_t>(n) * L);
  std::vector<double> x(n), y(n);
  for (int i = 0; i < n; ++i) x[i] = unit(random), y[i] = unit(random);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < L; ++k) {
      const double along = 0.7 * x[i] + 0.3 * y[i], across = 0.3 * x[i] - 0.7 * y[i];
      windows.samples[static_cast<size_t>(i) * L + k] = std::sin(0.11 * k - 4.0 * along) +
                                                        0.6 * std::sin(0.05 * k - 3.0 * across) +
                                                        noise(random);
    }
  }
  for (int k = 0; k < L; ++k) windows.samples[3 * L + k] = 0.25;
  for (int k = T; k < T + w; ++k) windows.samples[7 * L + k] = -1.5;
  return windows;
}

class PairSearchTest : public ::testing::TestWithParam<LagSearchBackend> {};

TEST_P(PairSearchTest, EveryPairKeptHasTheAllPairsBits) {
  for (unsigned seed : {1u, 2u}) {
    const int n = 70, w = 40, T = 30;  // 70: past the blocks of 8 and of 32 templates
    const SensorWindows windows = SweptWindows(n, w, T, seed);
    LagSearchResult all;
    CreateLagSearch(GetParam(), 1)->Search(windows, &all);
    // a random list: repeats, i == j, the dead and flat channels, any order
    std::mt19937_64 random(seed);
    std::vector<SensorPair> pairs;
    for (int k = 0; k < 2500; ++k) {
      pairs.push_back({static_cast<int>(random() % n), static_cast<int>(random() % n)});
    }
    pairs.push_back({3, 5});
    pairs.push_back({7, 7});
    for (int threads : {1, 2, 3}) {
      PairLagResult listed;
      CreateLagSearch(GetParam(), threads)->SearchPairs(windows, pairs, &listed);
      ASSERT_EQ(listed.tdoa.size(), pairs.size());
      int valid = 0;
      for (size_t k = 0; k < pairs.size(); ++k) {
        const size_t ij = static_cast<size_t>(pairs[k].i) * n + pairs[k].j;
        ASSERT_EQ(listed.valid[k], all.valid[ij]) << k << " threads " << threads;
        ASSERT_EQ(listed.tdoa[k], all.tdoa[ij]) << k << " threads " << threads;
        ASSERT_EQ(listed.peak_correlation[k], all.peak_correlation[ij]) << k;
        valid += listed.valid[k];
      }
      EXPECT_GT(valid, 2000);  // most pairs measured: the test compares numbers
      EXPECT_EQ(listed.valid[pairs.size() - 2], 0);  // the dead channel
    }
  }
}

TEST_P(PairSearchTest, AnEmptyListIsNoWorkAndASensorOutOfRangeIsRefused) {
  const SensorWindows windows = SweptWindows(10, 20, 10, 4);
  PairLagResult result;
  auto search = CreateLagSearch(GetParam());
  search->SearchPairs(windows, {}, &result);
  EXPECT_TRUE(result.tdoa.empty());
  const std::vector<SensorPair> outside = {{0, 10}};
  EXPECT_THROW(search->SearchPairs(windows, outside, &result), std::invalid_argument);
  const std::vector<SensorPair> negative = {{-1, 2}};
  EXPECT_THROW(search->SearchPairs(windows, negative, &result), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(AllBackends, PairSearchTest,
                         ::testing::Values(LagSearchBackend::kReference, LagSearchBackend::kDirect,
                                           LagSearchBackend::kFloat32, LagSearchBackend::kFft),
                         [](const auto& info) { return LagSearchBackendName(info.param); });

// Pearson's r of two whole buffers, two-pass; 0 for a flat one.
double Pearson(const SensorWindows& windows, int i, int j) {
  const int L = windows.length();
  const double *a = windows.channel(i), *b = windows.channel(j);
  double mean_a = 0.0, mean_b = 0.0;
  for (int k = 0; k < L; ++k) mean_a += a[k] / L, mean_b += b[k] / L;
  double cov = 0.0, var_a = 0.0, var_b = 0.0;
  for (int k = 0; k < L; ++k) {
    cov += (a[k] - mean_a) * (b[k] - mean_b);
    var_a += (a[k] - mean_a) * (a[k] - mean_a);
    var_b += (b[k] - mean_b) * (b[k] - mean_b);
  }
  return var_a > 1e-20 && var_b > 1e-20 ? cov / std::sqrt(var_a * var_b) : 0.0;
}

TEST(CandidatePairs, EachSensorKeepsItsMostCorrelatedPartnersAndSomeFarOnes) {
  const int n = 300, K = 6;  // 300: more than one block of rows
  const SensorWindows windows = SweptWindows(n, 60, 90, 9);
  CandidatePairOptions options;
  options.nearest = K;
  options.far = 0;
  const std::vector<SensorPair> nearest = CandidatePairs(windows, options);
  std::set<std::pair<int, int>> kept;
  for (const SensorPair& p : nearest) {
    ASSERT_LT(p.i, p.j);
    kept.insert({p.i, p.j});
  }
  EXPECT_EQ(kept.size(), nearest.size());  // each once
  EXPECT_TRUE(std::is_sorted(nearest.begin(), nearest.end(), [](auto a, auto b) {
    return a.i < b.i || (a.i == b.i && a.j < b.j);
  }));
  for (int i = 0; i < n; ++i) {
    if (i == 3) continue;  // dead: all its correlations are 0, any K will do
    // the brute-force ranking: every partner i chose beats every one it did
    // not (up to rounding), and it chose K of them
    std::vector<std::pair<double, int>> ranked;
    for (int j = 0; j < n; ++j) {
      if (j != i) ranked.push_back({-Pearson(windows, i, j), j});
    }
    std::sort(ranked.begin(), ranked.end());
    int found = 0;
    for (int k = 0; k < K; ++k) {
      const int j = ranked[k].second;
      if (kept.count({std::min(i, j), std::max(i, j)})) ++found;
    }
    // a miss only at a near-tie with the K-th
    const bool tie = std::abs(ranked[K - 1].first - ranked[K].first) < 1e-9;
    EXPECT_TRUE(found == K || tie) << "sensor " << i << ": " << found << " of " << K;
  }
  EXPECT_LE(nearest.size(), static_cast<size_t>(n) * K);
  EXPECT_GE(nearest.size(), static_cast<size_t>(n) * K / 2);

  options.far = 2;
  const std::vector<SensorPair> with_far = CandidatePairs(windows, options);
  EXPECT_GT(with_far.size(), nearest.size() + n);  // mostly new pairs
  EXPECT_LE(with_far.size(), nearest.size() + 2 * n);
  EXPECT_EQ(CandidatePairs(windows, options), with_far);  // the same seed, the same pairs
  options.seed = 2;
  EXPECT_NE(CandidatePairs(windows, options), with_far);
}

TEST(CandidatePairs, KMustLeaveSomeoneOutAndFarMustBeAPartnerCount) {
  const SensorWindows windows = SweptWindows(10, 20, 10, 4);
  for (int k : {0, -1, 10, 11}) {
    CandidatePairOptions options;
    options.nearest = k;
    EXPECT_THROW(CandidatePairs(windows, options), std::invalid_argument) << k;
  }
  CandidatePairOptions options;
  options.nearest = 9;  // everyone: all 45 pairs
  EXPECT_EQ(CandidatePairs(windows, options).size(), 45u);
  options.far = -1;
  EXPECT_THROW(CandidatePairs(windows, options), std::invalid_argument);
  const std::vector<SensorPair> both = BothOrders({{1, 4}, {2, 3}});
  EXPECT_EQ(both, (std::vector<SensorPair>{{1, 4}, {4, 1}, {2, 3}, {3, 2}}));
}

}  // namespace
}  // namespace bodyschema
