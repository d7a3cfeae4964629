// Body parts from the signals' partial correlations: the partial
// correlations against the Schur complement's, the spectral cut against
// every split, and light sensors on rigid parts of random bodies.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "bodyschema/body_parts.hpp"
#include "bodyschema/estimator.hpp"

namespace bodyschema {
namespace {

using Rotation = std::array<std::array<double, 3>, 3>;

Rotation Multiply(const Rotation& a, const Rotation& b) {
  Rotation c{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
    }
  }
  return c;
}

// Rodrigues' turn by the vector w (its length the angle, radians).
Rotation Turn(const std::array<double, 3>& w) {
  const double angle = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  Rotation r{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  if (angle == 0.0) return r;
  const double x = w[0] / angle, y = w[1] / angle, z = w[2] / angle;
  const double k[3][3] = {{0, -z, y}, {z, 0, -x}, {-y, x, 0}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double kk = 0.0;
      for (int m = 0; m < 3; ++m) kk += k[i][m] * k[m][j];
      r[i][j] += std::sin(angle) * k[i][j] + (1 - std::cos(angle)) * kk;
    }
  }
  return r;
}

// A smooth random turning: per axis an angular velocity that forgets
// itself over about 50 samples (a first-order autoregression), `rate`
// radians a sample its standard deviation: a body tumbling at random.
struct Spin {
  std::mt19937* random;
  double rate;
  std::array<double, 3> w{};
  Rotation Step() {
    const double keep = std::exp(-1.0 / 50.0);
    std::normal_distribution<double> normal(0.0, rate * std::sqrt(1.0 - keep * keep));
    for (double& v : w) v = keep * v + normal(*random);
    return Turn(w);
  }
};

// Light sensors (normals on the upper half sphere) on rigid parts of
// `sizes` sensors: part 0 turns on its own, each other part turns on it.
// Reading max(0, n . l) + noise, l the light above, seen from the part.
// Rows samples x sensors; `labels` gets each sensor's part.
std::vector<double> LightSensorBody(const std::vector<int>& sizes, int samples, unsigned seed,
                                    std::vector<int>* labels) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<std::array<double, 3>> normals;
  labels->clear();
  for (size_t p = 0; p < sizes.size(); ++p) {
    for (int s = 0; s < sizes[p]; ++s) {
      std::array<double, 3> n = {normal(random), normal(random), std::abs(normal(random))};
      const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (double& v : n) v /= length;
      normals.push_back(n);
      labels->push_back(static_cast<int>(p) + 1);
    }
  }
  std::vector<Spin> spins(sizes.size(), Spin{&random, 0.04});
  std::vector<Rotation> pose(sizes.size(), Turn({0, 0, 0}));
  const int n = static_cast<int>(normals.size());
  std::vector<double> rows;
  for (int t = 0; t < samples; ++t) {
    for (size_t p = 0; p < sizes.size(); ++p) pose[p] = Multiply(pose[p], spins[p].Step());
    for (int s = 0; s < n; ++s) {
      const size_t p = static_cast<size_t>((*labels)[s] - 1);
      const Rotation whole = p == 0 ? pose[0] : Multiply(pose[0], pose[p]);
      // the light (0, 0, 1) in the part's frame: the transpose's third column
      double reading = 0.0;
      for (int a = 0; a < 3; ++a) reading += normals[s][a] * whole[2][a];
      rows.push_back(std::max(0.0, reading) + 0.05 * normal(random));
    }
  }
  return rows;
}

// Pearson's r of every pair of columns, two passes.
Matrix Correlations(const std::vector<double>& rows, int n) {
  const int samples = static_cast<int>(rows.size()) / n;
  std::vector<double> mean(n, 0.0);
  for (int t = 0; t < samples; ++t) {
    for (int i = 0; i < n; ++i) mean[i] += rows[t * n + i] / samples;
  }
  Matrix c(n, n);
  for (int t = 0; t < samples; ++t) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        c(i, j) += (rows[t * n + i] - mean[i]) * (rows[t * n + j] - mean[j]);
      }
    }
  }
  Matrix r(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) r(i, j) = i == j ? 1.0 : c(i, j) / std::sqrt(c(i, i) * c(j, j));
  }
  return r;
}

// The partial correlation of i and j given the others from its definition:
// the covariance of (i, j) given the rest, the Schur complement of the rest.
double PartialByConditioning(const Eigen::MatrixXd& sigma, int i, int j) {
  const int n = static_cast<int>(sigma.rows());
  std::vector<int> rest;
  for (int k = 0; k < n; ++k) {
    if (k != i && k != j) rest.push_back(k);
  }
  const int m = static_cast<int>(rest.size());
  Eigen::MatrixXd ss(m, m), sp(m, 2), pp(2, 2);
  const int pair[2] = {i, j};
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) ss(a, b) = sigma(rest[a], rest[b]);
    for (int b = 0; b < 2; ++b) sp(a, b) = sigma(rest[a], pair[b]);
  }
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) pp(a, b) = sigma(pair[a], pair[b]);
  }
  const Eigen::MatrixXd given = pp - sp.transpose() * ss.llt().solve(sp);
  return given(0, 1) / std::sqrt(given(0, 0) * given(1, 1));
}

TEST(PartialCorrelations, AreTheCovarianceGivenTheRest) {
  std::mt19937 random(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int n : {3, 5, 9}) {
    // a correlation matrix of random signals sharing a few sources
    std::vector<double> rows;
    for (int t = 0; t < 200; ++t) {
      const double a = normal(random), b = normal(random);
      for (int i = 0; i < n; ++i) rows.push_back((i % 3) * a + (i % 2) * b + normal(random));
    }
    const Matrix r = Correlations(rows, n);
    const Matrix p = PartialCorrelations(r, 0.05);
    Eigen::MatrixXd sigma(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) sigma(i, j) = r(i, j) + (i == j ? 0.05 : 0.0);
    }
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(p(i, i), 0.0);
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        EXPECT_NEAR(p(i, j), PartialByConditioning(sigma, i, j), 1e-10) << n << " " << i << j;
        EXPECT_EQ(p(i, j), p(j, i));
      }
    }
  }
  // a sensor that never changed (its row 0) is linked to nothing
  Matrix dead(3, 3);
  dead(0, 0) = dead(1, 1) = 1.0;
  dead(0, 1) = dead(1, 0) = 0.5;
  const Matrix p = PartialCorrelations(dead);
  EXPECT_GT(p(0, 1), 0.4);
  EXPECT_EQ(p(0, 2), 0.0);
  EXPECT_EQ(p(1, 2), 0.0);
}

// Every split of at least `min_side` nodes a side, by its definition.
double BestCutOfEverySplit(const Matrix& w, int min_side, std::vector<int>* best_side) {
  const int n = w.rows;
  double best = std::numeric_limits<double>::infinity();
  for (unsigned mask = 0; mask < (1u << (n - 1)); ++mask) {
    std::vector<int> side(n, 0);
    int ones = 0;
    for (int k = 1; k < n; ++k) ones += side[k] = (mask >> (k - 1)) & 1;
    if (ones < min_side || n - ones < min_side) continue;
    const double value = NormalizedCutValue(w, side);
    if (value < best) best = value, *best_side = side;
  }
  return best;
}

TEST(NormalizedCut, TheValueIsItsDefinition) {
  // two triangles joined by one link of 0.5: cut 0.5, volumes 6.5 each
  Matrix w(6, 6);
  for (int base : {0, 3}) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) w(base + i, base + j) = i == j ? 0.0 : 1.0;
    }
  }
  w(2, 3) = w(3, 2) = 0.5;
  EXPECT_DOUBLE_EQ(NormalizedCutValue(w, {0, 0, 0, 1, 1, 1}), 0.5 / 6.5 + 0.5 / 6.5);
  const NormalizedCut cut = BestNormalizedCut(w);
  EXPECT_EQ(cut.side, (std::vector<int>{0, 0, 0, 1, 1, 1}));
  EXPECT_DOUBLE_EQ(cut.value, 0.5 / 6.5 + 0.5 / 6.5);
  EXPECT_TRUE(std::isinf(BestNormalizedCut(w, 4).value)) << "no split of 4 and 4 in 6";
}

// On planted partitions (two groups, dense within, sparse and weak across,
// noise everywhere) the spectral sweep finds the best of every split.
TEST(NormalizedCut, TheSpectralSweepFindsThePlantedSplit) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 8 + trial % 7, first = 3 + trial % (n - 5);
    Matrix w(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const bool within = (i < first) == (j < first);
        w(i, j) = w(j, i) = within ? 0.3 + uniform(random) : 0.1 * uniform(random);
      }
    }
    std::vector<int> truth;
    const double best = BestCutOfEverySplit(w, 3, &truth);
    const NormalizedCut cut = BestNormalizedCut(w, 3);
    EXPECT_NEAR(cut.value, best, 1e-12) << trial;
    EXPECT_EQ(cut.side, truth) << trial;
    for (int i = 0; i < n; ++i) EXPECT_EQ(truth[i], i < first ? 0 : 1) << trial;
  }
}

TEST(CutBodyParts, FindTheRigidPartsOfRandomLightSensorBodies) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    for (const std::vector<int>& sizes : {std::vector<int>{8}, {6, 4}, {8, 8}, {5, 5, 5}, {16}}) {
      std::vector<int> labels;
      const int n = std::accumulate(sizes.begin(), sizes.end(), 0);
      const Matrix r = Correlations(LightSensorBody(sizes, 6000, seed, &labels), n);
      const BodyParts parts = CutBodyParts(r);
      EXPECT_TRUE(parts.by_cuts) << seed << " " << n << " share " << parts.link_share;
      if (getenv("CUTS_DEBUG")) {
        std::string c;
        for (double v : parts.cuts) c += std::to_string(v) + " ";
        printf("seed %u n %d share %.3f parts %d cuts %s refused %.3f\n", seed, n, parts.link_share,
               parts.num_parts, c.c_str(), parts.refused_cut.value_or(-1));
      }
      EXPECT_EQ(parts.num_parts, static_cast<int>(sizes.size())) << seed << " " << n;
      EXPECT_EQ(AdjustedRandIndex(parts.part, labels), 1.0) << seed << " " << n;
      EXPECT_EQ(parts.cuts.size(), sizes.size() - 1);
      for (double cut : parts.cuts) EXPECT_LT(cut, kPartCutNeeded);
      if (sizes.size() == 1) {
        ASSERT_TRUE(parts.refused_cut.has_value());
        EXPECT_GE(*parts.refused_cut, kPartCutNeeded);
      }
    }
  }
}

// A skin's taxels correlate with their neighbours only: the links are
// local, the cuts do not decide, and the spreads do.
TEST(CutBodyParts, LocalLinksAreNoEvidence) {
  const int side = 10, n = side * side;
  Matrix r(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double dx = i % side - j % side, dy = i / side - j / side;
      r(i, j) = std::exp(-(dx * dx + dy * dy) / 2.0);
    }
  }
  const BodyParts parts = CutBodyParts(r);
  EXPECT_FALSE(parts.by_cuts);
  EXPECT_LT(parts.link_share, kPartLinkShare);
  EXPECT_EQ(parts.num_parts, 1);
  // the estimator's evidence then splits on the spreads: one part here
  PartEvidence evidence{Matrix(n, n), kPartSilhouetteCorrelation, r};
  const BodyParts found = FindBodyParts(evidence);
  EXPECT_TRUE(found.cut_tried);
  EXPECT_FALSE(found.by_cuts);
  EXPECT_EQ(found.num_parts, 1);
  // five sensors that changed (of six) are too few to cut into three and three
  Matrix five(6, 6, 0.3);
  for (int i = 0; i < 6; ++i) five(i, i) = 1.0;
  for (int j = 0; j < 6; ++j) five(5, j) = five(j, 5) = 0.0;
  const BodyParts few = CutBodyParts(five);
  EXPECT_FALSE(few.cut_tried);
  EXPECT_FALSE(few.by_cuts);
  EXPECT_EQ(few.part, std::vector<int>(6, 1));
}

TEST(CutBodyParts, AFixedCountIsCutTooAndDeadSensorsJoinPartOne) {
  std::vector<int> labels;
  const std::vector<double> rows = LightSensorBody({6, 6}, 6000, 4, &labels);
  // a 13th sensor that never changes, first
  std::vector<double> with_dead;
  for (size_t t = 0; t < rows.size() / 12; ++t) {
    with_dead.push_back(0.25);
    with_dead.insert(with_dead.end(), rows.begin() + t * 12, rows.begin() + (t + 1) * 12);
  }
  Matrix r = Correlations(with_dead, 13);
  for (int j = 0; j < 13; ++j) r(0, j) = r(j, 0) = 0.0;  // as the sums give it
  const BodyParts two = CutBodyParts(r);
  ASSERT_EQ(two.num_parts, 2);
  std::vector<int> truth = {1};
  truth.insert(truth.end(), labels.begin(), labels.end());
  EXPECT_EQ(two.part, truth);
  // three asked: the lowest further cut is made, whatever its value
  const BodyParts three = CutBodyParts(r, 3);
  EXPECT_TRUE(three.by_cuts);
  EXPECT_EQ(three.num_parts, 3);
  EXPECT_EQ(three.cuts.size(), 2u);
  // five cannot be made of parts of three or more: no decision by the cuts
  EXPECT_FALSE(CutBodyParts(r, 5).by_cuts);
}

TEST(CutBodyParts, BadInputIsRefused) {
  Matrix r(4, 4, 0.2);
  for (int i = 0; i < 4; ++i) r(i, i) = 1.0;
  Matrix asymmetric = r, diagonal = r, nan = r;
  asymmetric(0, 1) = 0.3;
  diagonal(2, 2) = 0.5;
  nan(1, 2) = nan(2, 1) = std::nan("");
  for (const Matrix& bad : {asymmetric, diagonal, nan, Matrix()}) {
    EXPECT_THROW(CutBodyParts(bad), std::invalid_argument);
    EXPECT_THROW(PartialCorrelations(bad), std::invalid_argument);
  }
  EXPECT_THROW(CutBodyParts(r, 5), std::invalid_argument);
  EXPECT_THROW(CutBodyParts(r, -1), std::invalid_argument);
  EXPECT_THROW(PartialCorrelations(r, 0.0), std::invalid_argument);
  Matrix unlinked(4, 4, 1.0);
  for (int i = 0; i < 4; ++i) unlinked(i, i) = 0.0;
  unlinked(0, 1) = unlinked(1, 0) = unlinked(0, 2) = unlinked(2, 0) = unlinked(0, 3) =
      unlinked(3, 0) = 0.0;
  EXPECT_THROW(BestNormalizedCut(unlinked), std::invalid_argument) << "node 0 has no link";
  PartEvidence mismatched{Matrix(3, 3), kPartSilhouetteCorrelation, r};
  EXPECT_THROW(FindBodyParts(mismatched), std::invalid_argument);
}

// The estimator's sums give the readings' Pearson r over every sample, for
// every method; a constant sensor's row is 0; past kPartSignalSensors
// sensors none are kept.
TEST(PartSignalSums, GiveTheReadingsCorrelations) {
  std::mt19937 random(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  constexpr int n = 6;
  std::vector<double> rows;
  for (int t = 0; t < 500; ++t) {
    const double a = normal(random);
    rows.insert(rows.end(), {a + 100.0, 0.5 * a + normal(random), 7.0, normal(random), a * a,
                             3.0 * a - normal(random)});
  }
  Matrix expected = Correlations(rows, n);
  for (int j = 0; j < n; ++j) expected(2, j) = expected(j, 2) = 0.0;
  for (EstimatorMethod method : {EstimatorMethod::kPaper, EstimatorMethod::kRobust,
                                 EstimatorMethod::kSimilarity, EstimatorMethod::kFused}) {
    EstimatorOptions options = EstimatorOptions::Khepera();
    options.method = method;
    TdoaEstimator estimator(n, options);
    estimator.AddBlock(std::vector<double>(rows.begin(), rows.begin() + n));
    EXPECT_TRUE(estimator.PartSpread().signal_correlation.data.empty()) << "one sample: none";
    estimator.AddBlock(std::vector<double>(rows.begin() + n, rows.end()));
    const Matrix r = estimator.PartSpread().signal_correlation;
    ASSERT_EQ(r.rows, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) EXPECT_NEAR(r(i, j), expected(i, j), 1e-9) << i << " " << j;
    }
  }
  TdoaEstimator many(kPartSignalSensors + 1, EstimatorOptions::Khepera());
  many.AddBlock(std::vector<double>(static_cast<size_t>(kPartSignalSensors + 1) * 300, 0.0));
  EXPECT_TRUE(many.PartSpread().signal_correlation.data.empty());
}

}  // namespace
}  // namespace bodyschema
