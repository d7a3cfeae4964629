// Sparse weighted SMACOF against the dense one on the same known pairs (the
// reference: a dense factorisation of V), from the same start, on random
// layouts and pair lists; its own start recovering a large layout; and what
// it does with groups, gaps and bad pairs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/smacof.hpp"

namespace bodyschema {
namespace {

// n sensors at random in the unit square (cube); each linked to its K nearest
// and to `far` random others, delta the true distance with relative noise.
struct PairedLayout {
  Matrix truth;
  SparseDissimilarities sparse;
};

PairedLayout RandomPairedLayout(int n, int dim, int nearest, int far, double noise,
                                std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  PairedLayout layout;
  layout.truth = Matrix(n, dim);
  for (double& v : layout.truth.data) v = unit(random);
  auto distance = [&](int i, int j) {
    double s = 0.0;
    for (int c = 0; c < dim; ++c) s += std::pow(layout.truth(i, c) - layout.truth(j, c), 2);
    return std::sqrt(s);
  };
  std::set<std::pair<int, int>> pairs;
  for (int i = 0; i < n; ++i) {
    std::vector<int> others;
    for (int j = 0; j < n; ++j) {
      if (j != i) others.push_back(j);
    }
    std::sort(others.begin(), others.end(),
              [&](int a, int b) { return distance(i, a) < distance(i, b); });
    for (int k = 0; k < nearest; ++k) pairs.insert(std::minmax(i, others[k]));
    for (int k = 0; k < far; ++k) {
      pairs.insert(std::minmax(i, others[random() % others.size()]));
    }
  }
  layout.sparse.num_sensors = n;
  for (const auto& [i, j] : pairs) {
    const double delta = distance(i, j) * std::max(0.0, 1.0 + noise * gauss(random));
    layout.sparse.pairs.push_back({i, j, delta, 1.0 + 9.0 * unit(random)});
  }
  return layout;
}

// The same pairs as the dense input: known, weights and values symmetric.
Dissimilarities Dense(const SparseDissimilarities& sparse) {
  const int n = sparse.num_sensors;
  Dissimilarities d;
  d.num_sensors = n;
  d.values = Matrix(n, n);
  d.weights.assign(static_cast<size_t>(n) * n, 0.0);
  d.known.assign(static_cast<size_t>(n) * n, 0);
  for (const SparsePair& p : sparse.pairs) {
    for (const auto& [a, b] : {std::pair(p.i, p.j), std::pair(p.j, p.i)}) {
      d.values(a, b) = p.dissimilarity;
      d.weights[static_cast<size_t>(a) * n + b] = p.weight;
      d.known[static_cast<size_t>(a) * n + b] = 1;
    }
  }
  return d;
}

double LargestDifference(const Matrix& a, const Matrix& b) {
  double largest = 0.0;
  for (size_t k = 0; k < a.data.size(); ++k) {
    largest = std::max(largest, std::abs(a.data[k] - b.data[k]));
  }
  return largest;
}

TEST(SparseSmacof, FromOneStartItsIteratesAreTheDenseOnes) {
  std::mt19937_64 random(11);
  for (int trial = 0; trial < 12; ++trial) {
    const int dim = trial % 2 == 0 ? 2 : 3;
    const int n = 30 + static_cast<int>(random() % 50);
    const PairedLayout layout = RandomPairedLayout(n, dim, 5, 2, 0.05, random);
    // a start the fit must work from: the truth, shuffled a little
    Matrix start = layout.truth;
    std::normal_distribution<double> gauss(0.0, 0.2);
    for (double& v : start.data) v += gauss(random);
    SmacofOptions dense_options;
    dense_options.start = &start;
    dense_options.max_iterations = 40;
    SparseSmacofOptions sparse_options;
    sparse_options.start = &start;
    sparse_options.max_iterations = 40;
    sparse_options.relative_tolerance = dense_options.relative_tolerance;  // one stopping rule
    sparse_options.solve_tolerance = 1e-10;  // each transform solved as a factorisation does
    SmacofReport dense_report, sparse_report;
    const MappingResult dense =
        WeightedSmacof(Dense(layout.sparse), dim, dense_options, &dense_report);
    const MappingResult sparse =
        SparseWeightedSmacof(layout.sparse, dim, sparse_options, &sparse_report);
    ASSERT_EQ(dense.status, MappingStatus::kOk);
    ASSERT_EQ(sparse.status, MappingStatus::kOk) << sparse.message;
    ASSERT_EQ(dense_report.stress.size(), sparse_report.stress.size()) << "trial " << trial;
    for (size_t k = 0; k < dense_report.stress.size(); ++k) {
      EXPECT_NEAR(sparse_report.stress[k], dense_report.stress[k], 1e-9 * dense_report.stress[0])
          << "trial " << trial << ", iteration " << k;
    }
    EXPECT_LT(LargestDifference(sparse.positions, dense.positions), 1e-7) << "trial " << trial;
    EXPECT_TRUE(sparse.unmeasured_sensors.empty());
  }
}

TEST(SparseSmacof, TheStressIsTheDenseStressOfTheSamePairs) {
  std::mt19937_64 random(5);
  for (int trial = 0; trial < 10; ++trial) {
    const PairedLayout layout = RandomPairedLayout(40, 2, 4, 3, 0.1, random);
    Matrix guess(40, 2);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (double& v : guess.data) v = unit(random);
    const double dense = WeightedStress(Dense(layout.sparse), guess);
    EXPECT_NEAR(SparseWeightedStress(layout.sparse, guess), dense, 1e-12 * dense);
  }
}

// The landmark start along shortest paths, then the iterations: the layout
// back from its near pairs only, with no start given.
TEST(SparseSmacof, ItsOwnStartRecoversALargeLayoutFromNearPairsOnly) {
  std::mt19937_64 random(3);
  for (int dim : {2, 3}) {
    const PairedLayout layout = RandomPairedLayout(600, dim, 8, 1, 0.0, random);
    SmacofReport report;
    const MappingResult map = SparseWeightedSmacof(layout.sparse, dim, {}, &report);
    ASSERT_EQ(map.status, MappingStatus::kOk) << map.message;
    EXPECT_LT(ProcrustesError(layout.truth, map.positions), 0.01) << dim << "D";
    EXPECT_LT(report.stress.back(), 1e-5) << dim << "D";
    EXPECT_LE(report.stress.back(), report.stress.front());
  }
}

TEST(SparseSmacof, TheSameInputGivesTheSameBits) {
  std::mt19937_64 random(8);
  const PairedLayout layout = RandomPairedLayout(200, 2, 6, 1, 0.05, random);
  const MappingResult a = SparseWeightedSmacof(layout.sparse, 2);
  const MappingResult b = SparseWeightedSmacof(layout.sparse, 2);
  EXPECT_EQ(a.positions, b.positions);
}

// Two groups no pair joins: each fitted as it is alone (the tie holds them in
// one frame and moves neither), both finite; a sensor in no usable pair at
// the origin and listed.
TEST(SparseSmacof, GroupsAreFittedEachAsAloneAndGapsAreListed) {
  std::mt19937_64 random(2);
  const PairedLayout one = RandomPairedLayout(30, 2, 7, 1, 0.0, random);
  const PairedLayout two = RandomPairedLayout(40, 2, 7, 1, 0.0, random);
  SparseDissimilarities both;
  both.num_sensors = 71;  // sensor 70 has one pair, of weight 0
  both.pairs = one.sparse.pairs;
  for (SparsePair p : two.sparse.pairs) {
    p.i += 30, p.j += 30;
    both.pairs.push_back(p);
  }
  both.pairs.push_back({69, 70, 1.0, 0.0});
  const MappingResult map = SparseWeightedSmacof(both, 2);
  ASSERT_EQ(map.status, MappingStatus::kOk) << map.message;
  EXPECT_EQ(map.unmeasured_sensors, std::vector<int>{70});
  EXPECT_EQ(map.positions(70, 0), 0.0);
  for (double v : map.positions.data) ASSERT_TRUE(std::isfinite(v));
  int first = 0;
  for (const PairedLayout* group : {&one, &two}) {
    const int size = group->truth.rows;
    Matrix estimate(size, 2);
    for (int a = 0; a < size; ++a) {
      for (int c = 0; c < 2; ++c) estimate(a, c) = map.positions(first + a, c);
    }
    const MappingResult alone = SparseWeightedSmacof(group->sparse, 2);
    EXPECT_LT(ProcrustesError(alone.positions, estimate), 1e-4) << "group at " << first;
    EXPECT_LT(ProcrustesError(group->truth, estimate), 0.01) << "group at " << first;
    first += size;
  }
}

TEST(SparseSmacof, BadPairsAreRefusedAndTooFewAreNotEnough) {
  SparseDissimilarities d;
  d.num_sensors = 3;
  d.pairs = {{1, 0, 1.0, 1.0}};
  EXPECT_THROW(SparseWeightedSmacof(d, 2), std::invalid_argument);  // i >= j
  d.pairs = {{0, 3, 1.0, 1.0}};
  EXPECT_THROW(SparseWeightedSmacof(d, 2), std::invalid_argument);  // out of range
  d.pairs = {{0, 1, 1.0, 1.0}, {0, 1, 2.0, 1.0}};
  EXPECT_THROW(SparseWeightedSmacof(d, 2), std::invalid_argument);  // twice
  d.pairs = {{0, 1, std::nan(""), 1.0}, {1, 2, 1.0, 1.0}};
  const MappingResult failed = SparseWeightedSmacof(d, 2);
  EXPECT_EQ(failed.status, MappingStatus::kFailed);
  EXPECT_NE(failed.message.find("(0, 1)"), std::string::npos);
  for (double v : failed.positions.data) EXPECT_EQ(v, 0.0);
  d.pairs = {{0, 1, 1.0, -1.0}, {1, 2, 1.0, std::nan("")}};
  EXPECT_EQ(SparseWeightedSmacof(d, 2).status, MappingStatus::kNotEnoughData);
  d.pairs = {{0, 2, 1.5, 1.0}};
  const MappingResult two = SparseWeightedSmacof(d, 1);
  ASSERT_EQ(two.status, MappingStatus::kOk);
  EXPECT_NEAR(std::abs(two.positions(0, 0) - two.positions(2, 0)), 1.5, 1e-9);
  EXPECT_EQ(two.unmeasured_sensors, std::vector<int>{1});
}

}  // namespace
}  // namespace bodyschema
