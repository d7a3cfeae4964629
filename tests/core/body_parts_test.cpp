// Body parts: average linkage against the greedy definition, the silhouette
// and the adjusted Rand index against theirs, and parts found on lags from
// a body of two parts turning at different rates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <set>

#include "bodyschema/body_parts.hpp"
#include "bodyschema/estimator.hpp"

namespace bodyschema {
namespace {

// A random symmetric dissimilarity: `groups` clusters of points in the
// plane, `spread` wide, plus noise (no two distances equal).
Matrix Clustered(int n, int groups, double spread, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> x(static_cast<size_t>(n)), y(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int g = i % groups;
    x[static_cast<size_t>(i)] = 3.0 * g + spread * uniform(random);
    y[static_cast<size_t>(i)] = spread * uniform(random);
  }
  Matrix d(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      d(i, j) = d(j, i) = std::hypot(x[i] - x[j], y[i] - y[j]) + 1e-3 * uniform(random);
    }
  }
  return d;
}

// Average linkage by its definition: merge the two clusters of least mean
// pairwise dissimilarity until k are left, recomputing every mean.
std::vector<int> GreedyAverageLinkage(const Matrix& d, int k) {
  std::vector<std::vector<int>> clusters;
  for (int i = 0; i < d.rows; ++i) clusters.push_back({i});
  while (static_cast<int>(clusters.size()) > k) {
    double best = INFINITY;
    size_t a = 0, b = 1;
    for (size_t p = 0; p < clusters.size(); ++p) {
      for (size_t q = p + 1; q < clusters.size(); ++q) {
        double sum = 0.0;
        for (int i : clusters[p]) for (int j : clusters[q]) sum += d(i, j);
        const double mean = sum / (clusters[p].size() * clusters[q].size());
        if (mean < best) best = mean, a = p, b = q;
      }
    }
    clusters[a].insert(clusters[a].end(), clusters[b].begin(), clusters[b].end());
    clusters.erase(clusters.begin() + static_cast<long>(b));
  }
  std::vector<int> labels(static_cast<size_t>(d.rows));
  for (size_t c = 0; c < clusters.size(); ++c) {
    for (int i : clusters[c]) labels[static_cast<size_t>(i)] = static_cast<int>(c);
  }
  return labels;
}

// The same partition, whatever the labels' names.
bool SamePartition(const std::vector<int>& a, const std::vector<int>& b) {
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < a.size(); ++j) {
      if ((a[i] == a[j]) != (b[i] == b[j])) return false;
    }
  }
  return true;
}

TEST(AverageLinkage, CutsTheGreedyHierarchyOnRandomInputs) {
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const int n = 3 + static_cast<int>(seed % 17);
    const Matrix d = Clustered(n, 1 + static_cast<int>(seed % 4), 0.2 + 0.1 * (seed % 20), seed);
    for (int k = 1; k <= n; ++k) {
      const std::vector<int> fast = AverageLinkageClusters(d, k);
      EXPECT_TRUE(SamePartition(fast, GreedyAverageLinkage(d, k))) << "seed " << seed << " k " << k;
      // labels in the order of their first member
      int next = 0;
      for (int v : fast) {
        EXPECT_LE(v, next);
        if (v == next) ++next;
      }
      EXPECT_EQ(next, k);
    }
  }
}

// The silhouette by its definition, point by point.
double DirectSilhouette(const Matrix& d, const std::vector<int>& labels) {
  const std::set<int> clusters(labels.begin(), labels.end());
  double total = 0.0;
  for (int i = 0; i < d.rows; ++i) {
    double a = 0.0;
    int same = 0;
    for (int j = 0; j < d.rows; ++j) {
      if (j != i && labels[j] == labels[i]) a += d(i, j), ++same;
    }
    if (same == 0) continue;
    a /= same;
    double b = INFINITY;
    for (int c : clusters) {
      if (c == labels[i]) continue;
      double sum = 0.0;
      int count = 0;
      for (int j = 0; j < d.rows; ++j) {
        if (labels[j] == c) sum += d(i, j), ++count;
      }
      b = std::min(b, sum / count);
    }
    total += (b - a) / std::max(a, b);
  }
  return total / d.rows;
}

TEST(MeanSilhouette, IsItsDefinitionOnRandomInputs) {
  std::mt19937 random(4);
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const int n = 4 + static_cast<int>(seed % 9);
    const Matrix d = Clustered(n, 2, 1.0, seed);
    std::vector<int> labels(static_cast<size_t>(n));
    for (int& v : labels) v = static_cast<int>(random() % 3);
    labels[0] = 0, labels[1] = 1;  // two clusters at least
    EXPECT_NEAR(MeanSilhouette(d, labels), DirectSilhouette(d, labels), 1e-12) << seed;
  }
  EXPECT_THROW(MeanSilhouette(Clustered(4, 2, 1.0, 1), {0, 0, 0, 0}), std::invalid_argument);
}

// The adjusted Rand index by its definition over all pairs of points.
double DirectAdjustedRand(const std::vector<int>& a, const std::vector<int>& b) {
  const size_t n = a.size();
  double both = 0, in_a = 0, in_b = 0, pairs = 0;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const bool sa = a[i] == a[j], sb = b[i] == b[j];
      both += sa && sb;
      in_a += sa;
      in_b += sb;
      ++pairs;
    }
  }
  const double expected = in_a * in_b / pairs;
  return (both - expected) / (0.5 * (in_a + in_b) - expected);
}

TEST(AdjustedRandIndex, IsItsDefinitionAndOneForTheSamePartition) {
  std::mt19937 random(9);
  for (int trial = 0; trial < 50; ++trial) {
    const size_t n = 5 + random() % 20;
    std::vector<int> a(n), b(n);
    for (size_t i = 0; i < n; ++i) a[i] = static_cast<int>(random() % 3), b[i] = static_cast<int>(random() % 4);
    EXPECT_NEAR(AdjustedRandIndex(a, b), DirectAdjustedRand(a, b), 1e-12) << trial;
    std::vector<int> renamed(a);
    for (int& v : renamed) v = 7 - v;
    EXPECT_DOUBLE_EQ(AdjustedRandIndex(a, renamed), 1.0);
  }
  EXPECT_EQ(AdjustedRandIndex({0, 0, 0}, {5, 5, 5}), 1.0);
  EXPECT_THROW(AdjustedRandIndex({0, 1}, {0}), std::invalid_argument);
}

TEST(NumberedLabels, NumbersInTheOrderOfFirstAppearance) {
  EXPECT_EQ(NumberedLabels({"head", "torso", "head", "arm"}), (std::vector<int>{1, 2, 1, 3}));
  EXPECT_TRUE(NumberedLabels({}).empty());
}

TEST(FindBodyParts, ChoosesTheGroupsOrOnePartAndRefusesBadInput) {
  // well separated groups: found, with their count
  for (int groups : {2, 3}) {
    const Matrix d = Clustered(12, groups, 0.3, 5);
    const BodyParts parts = FindBodyParts(d);
    EXPECT_EQ(parts.num_parts, groups);
    std::vector<int> truth;
    for (int i = 0; i < 12; ++i) truth.push_back(i % groups);
    EXPECT_EQ(AdjustedRandIndex(parts.part, truth), 1.0);
    EXPECT_GE(parts.silhouette, kPartSilhouette);
    EXPECT_EQ(parts.part[0], 1);
  }
  // one rigid body: every pair's spread about the same (10 +- 20%), every
  // split tried scores below the bar
  std::mt19937 random(6);
  std::uniform_real_distribution<double> jitter(8.0, 12.0);
  Matrix steady(12, 12);
  for (int i = 0; i < 12; ++i) {
    for (int j = i + 1; j < 12; ++j) steady(i, j) = steady(j, i) = jitter(random);
  }
  const BodyParts one = FindBodyParts(steady);
  EXPECT_EQ(one.num_parts, 1);
  EXPECT_EQ(one.part, std::vector<int>(12, 1));
  EXPECT_EQ(one.silhouette, 0.0);
  EXPECT_EQ(one.silhouettes.size(), 5u);  // k = 2..6
  for (const std::optional<double>& s : one.silhouettes) {
    if (s) {
      EXPECT_LT(*s, kPartSilhouette);
    }
  }
  // a split that leaves one sensor alone has no silhouette
  Matrix lone(5, 5);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) lone(i, j) = i == j ? 0.0 : (i == 4 || j == 4) ? 10.0 : 1.0;
  }
  const BodyParts with_lone = FindBodyParts(lone);
  EXPECT_EQ(with_lone.num_parts, 1);
  EXPECT_EQ(with_lone.silhouettes, std::vector<std::optional<double>>{std::nullopt});
  // a part whose sensors pair off a little (a scanning turret's opposite
  // sensors: 0.05 apart, 0.1 from the other pair; the chassis' 0.03, 0.14
  // across) stays whole: three parts score higher, but by less than the gain
  Matrix paired(10, 10);
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      if (i == j) continue;
      const bool chassis_i = i < 6, chassis_j = j < 6;
      paired(i, j) = chassis_i && chassis_j   ? 0.03 + 0.001 * (i + j)
                     : chassis_i != chassis_j ? 0.14 + 0.001 * (i + j)
                     : (i - j) % 2 == 0       ? 0.05
                                              : 0.10;
    }
  }
  const BodyParts turret = FindBodyParts(paired);
  EXPECT_EQ(turret.part, (std::vector<int>{1, 1, 1, 1, 1, 1, 2, 2, 2, 2}));
  ASSERT_TRUE(turret.silhouettes[1].has_value());
  EXPECT_GT(*turret.silhouettes[1], *turret.silhouettes[0]);
  EXPECT_LT(*turret.silhouettes[1], *turret.silhouettes[0] + kPartSilhouetteGain);
  EXPECT_EQ(FindBodyParts(paired, 0, 0.99).num_parts, 1);  // a higher bar: none
  EXPECT_THROW(FindBodyParts(paired, 0, 1.5), std::invalid_argument);
  // a fixed count is obeyed
  EXPECT_EQ(FindBodyParts(steady, 3).num_parts, 3);
  EXPECT_THROW(FindBodyParts(Clustered(4, 1, 1.0, 6), 5), std::invalid_argument);
  EXPECT_THROW(FindBodyParts(Clustered(4, 1, 1.0, 6), -1), std::invalid_argument);
  Matrix asymmetric = Clustered(4, 1, 1.0, 6);
  asymmetric(0, 1) += 1.0;
  EXPECT_THROW(FindBodyParts(asymmetric), std::invalid_argument);
  Matrix with_nan = Clustered(4, 1, 1.0, 6);
  with_nan(1, 2) = with_nan(2, 1) = std::nan("");
  EXPECT_THROW(FindBodyParts(with_nan), std::invalid_argument);
}

// Six sensors on a chassis turning at one rate, four on a turret turning at
// another (or, `scanning`, turning with the chassis and scanning +-1.2 rad on
// it every 300 samples): each reads a bump of the angle it faces.
std::vector<double> TwoPartRecording(int num_samples, unsigned seed, bool scanning = false) {
  const double base[6] = {0.0, 0.6, 1.2, 2.5, 3.6, 4.9};
  const double turret[4] = {0.0, 1.57, 3.14, 4.71};
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<double> rows;
  for (int t = 0; t < num_samples; ++t) {
    const double chassis = 2.0 * std::numbers::pi * t / 210.0;
    const double head = scanning ? chassis + 1.2 * std::sin(2.0 * std::numbers::pi * t / 300.0)
                                 : 2.0 * std::numbers::pi * t / 130.0;
    for (double a : base) rows.push_back(std::exp(2.0 * (std::cos(chassis + a) - 1.0)) + noise(random));
    for (double a : turret) rows.push_back(std::exp(2.0 * (std::cos(head + a) - 1.0)) + noise(random));
  }
  return rows;
}

// The chassis' six sensors alone, of a TwoPartRecording's rows.
std::vector<double> ChassisOnly(const std::vector<double>& rows) {
  std::vector<double> six;
  for (size_t t = 0; t < rows.size() / 10; ++t) {
    six.insert(six.end(), rows.begin() + 10 * t, rows.begin() + 10 * t + 6);
  }
  return six;
}

TEST(FindBodyParts, SeparatesAChassisFromATurretThatTurnsOnIt) {
  // the paper's lag range, and the robust method's own: the median of the

  // first where both turns come round again, some 640 samples, and a lag
  // range for that period aliases)
  const std::vector<int> truth = {1, 1, 1, 1, 1, 1, 2, 2, 2, 2};
  EstimatorOptions robust = EstimatorOptions::Khepera();
  robust.method = EstimatorMethod::kRobust;
  robust.mapper = MapperKind::kWeightedSmacof;
  for (const EstimatorOptions& options : {EstimatorOptions::Khepera(), robust}) {
    for (unsigned seed : {3u, 5u}) {
      TdoaEstimator estimator(10, options);
      estimator.AddBlock(TwoPartRecording(8000, seed));
      const Matrix spread = estimator.LagSpread();
      const BodyParts parts = FindBodyParts(spread);
      EXPECT_EQ(parts.part, truth) << "silhouette " << parts.silhouette;
      EXPECT_GE(parts.silhouette, kPartSilhouette);
      // within a part the lags hold, across parts they wander
      EXPECT_LT(spread(0, 1), 0.7 * spread(0, 6));
      if (options.method == EstimatorMethod::kRobust) {
        EXPECT_NEAR(estimator.TakeSnapshot().period, 210.0, 0.03 * 210.0);
      }
    }
  }
  // a dead channel is never measured: no evidence of a rigid link with anyone
  std::vector<double> dead = TwoPartRecording(3000, 6);
  for (size_t t = 0; t < dead.size() / 10; ++t) dead[10 * t + 3] = 0.5;
  TdoaEstimator with_dead(10, EstimatorOptions::Khepera());
  with_dead.AddBlock(dead);
  const Matrix spread = with_dead.LagSpread();
  double largest = 0.0;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      if (i != 3 && j != 3) largest = std::max(largest, spread(i, j));
    }
  }
  EXPECT_GT(largest, 0.0);
  for (int j = 0; j < 10; ++j) EXPECT_EQ(spread(3, j), j == 3 ? 0.0 : largest) << j;
  // a one-part body: the chassis' six alone
  EstimatorOptions options = EstimatorOptions::Khepera();
  TdoaEstimator chassis(6, options);
  chassis.AddBlock(ChassisOnly(TwoPartRecording(8000, 4)));
  EXPECT_EQ(FindBodyParts(chassis.LagSpread()).num_parts, 1);
}

// Every method splits on the pairs' correlation spreads: a turret that scans
// on a turning chassis is found (its lags swing with its speed, so their
// spread within it is as large as across), and the chassis alone stays one
// part.
TEST(FindBodyParts, TheCorrelationSpreadsFindAScanningTurret) {
  const std::vector<int> truth = {1, 1, 1, 1, 1, 1, 2, 2, 2, 2};
  for (EstimatorMethod method : {EstimatorMethod::kPaper, EstimatorMethod::kRobust,
                                 EstimatorMethod::kSimilarity, EstimatorMethod::kFused}) {
    EstimatorOptions options = EstimatorOptions::Khepera();
    options.method = method;
    for (unsigned seed : {3u, 5u}) {
      TdoaEstimator estimator(10, options);
      const std::vector<double> rows = TwoPartRecording(8000, seed, true);
      estimator.AddBlock(rows);
      const PartEvidence evidence = estimator.PartSpread();
      EXPECT_EQ(evidence.silhouette_needed, kPartSilhouetteCorrelation);
      const BodyParts parts = FindBodyParts(evidence);
      EXPECT_EQ(parts.part, truth) << EstimatorMethodName(method) << " " << parts.silhouette;
      EXPECT_LT(evidence.spread(0, 1), 0.5 * evidence.spread(0, 6));
      TdoaEstimator chassis(6, options);
      chassis.AddBlock(ChassisOnly(rows));
      EXPECT_EQ(FindBodyParts(chassis.PartSpread()).num_parts, 1)
          << EstimatorMethodName(method) << " " << seed;
    }
  }
}

// The correlation spreads against their definition, update by update: each
// pair's Pearson correlation over the newest w + 2T samples (two passes), a
// pair with a constant channel not measured, then the running mean (of the
// first 1 / lambda, then at lambda) and mean absolute deviation about it.
TEST(PartStatistics, TheCorrelationSpreadIsItsDefinition) {
  constexpr int n = 5;
  EstimatorOptions options = EstimatorOptions::Khepera();
  options.method = EstimatorMethod::kSimilarity;
  options.window = 10;
  options.max_lag = 5;
  options.stride = 3;
  options.rate = 0.05;  // the rate takes over after 20 updates
  TdoaEstimator estimator(n, options);
  const size_t span = static_cast<size_t>(options.window + 2 * options.max_lag);
  std::mt19937 random(8);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<std::vector<double>> kept;  // the newest rows
  std::vector<int64_t> count(n * n, 0);
  std::vector<double> mean(n * n, 0.0), spread(n * n, 0.0);
  for (int t = 0; t < 400; ++t) {
    // 3 constant throughout; 4 constant for the first 200 samples
    std::vector<double> row = {normal(random), normal(random), 0.3 * normal(random) + 5.0, 2.0,
                               t < 200 ? 1.0 : normal(random)};
    row[1] += 0.5 * row[0];
    kept.push_back(row);
    if (kept.size() > span) kept.erase(kept.begin());
    if (!estimator.AddSample(row)) continue;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        double mi = 0.0, mj = 0.0;
        for (const auto& r : kept) mi += r[i] / span, mj += r[j] / span;
        double sij = 0.0, sii = 0.0, sjj = 0.0;
        for (const auto& r : kept) {
          sij += (r[i] - mi) * (r[j] - mj);
          sii += (r[i] - mi) * (r[i] - mi);
          sjj += (r[j] - mj) * (r[j] - mj);
        }
        if (i == j || sii < 1e-20 || sjj < 1e-20) continue;
        const double x = sij / std::sqrt(sii * sjj);
        const size_t ij = static_cast<size_t>(i) * n + j;
        if (count[ij] == 0) {
          mean[ij] = x;
        } else {
          const double rate = std::max(1.0 / (count[ij] + 1), options.rate);
          spread[ij] += rate * (std::abs(x - mean[ij]) - spread[ij]);
          mean[ij] += rate * (x - mean[ij]);
        }
        ++count[ij];
      }
    }
  }
  const EstimatorState& state = estimator.state();
  ASSERT_GT(state.updates, 100);
  EXPECT_EQ(state.part_similarity_count, count);
  for (size_t ij = 0; ij < count.size(); ++ij) {
    EXPECT_NEAR(state.part_similarity_mean[ij], mean[ij], 1e-12) << ij;
    EXPECT_NEAR(state.part_similarity_spread[ij], spread[ij], 1e-12) << ij;
  }
  EXPECT_EQ(count[0 * n + 3], 0);                 // never measured
  EXPECT_GT(count[0 * n + 4], 0);                 // from the 200th sample on
  EXPECT_LT(count[0 * n + 4], count[0 * n + 1]);  // not before
  EXPECT_GT(mean[0 * n + 1], 0.2);
  // the symmetric spread: the mean of the two orders, the largest for the
  // pairs never measured
  const Matrix part = estimator.PartSpread().spread;
  double largest = 0.0;
  for (size_t ij = 0; ij < count.size(); ++ij) largest = std::max(largest, spread[ij]);
  EXPECT_NEAR(part(0, 1), spread[0 * n + 1], 1e-12);  // both orders alike
  EXPECT_NEAR(part(0, 3), largest, 1e-12);
  EXPECT_EQ(part(3, 3), 0.0);
}

}  // namespace
}  // namespace bodyschema
