// Classical MDS reproduces exact Euclidean configurations.
#include "bodyschema/mds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <random>

#include "bodyschema/error_measures.hpp"
#include "core/top_eigenpairs.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

class MdsDimensionTest : public ::testing::TestWithParam<int> {};

TEST_P(MdsDimensionTest, ExactDistancesReproduceTheConfiguration) {
  const int dim = GetParam();
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const int n = dim + 1 + static_cast<int>(seed) * 3;
    const Matrix truth = testing::RandomLayout(n, dim, seed);
    const Matrix estimate = ClassicalMds(testing::EuclideanDistances(truth), dim).positions;
    ASSERT_EQ(estimate.rows, n);
    ASSERT_EQ(estimate.cols, dim);
    EXPECT_LT(ProcrustesError(truth, estimate), 1e-9);
    // same scale too: the pairwise distances themselves come back
    const Matrix d0 = testing::EuclideanDistances(truth), d1 = testing::EuclideanDistances(estimate);
    for (size_t e = 0; e < d0.data.size(); ++e) EXPECT_NEAR(d1.data[e], d0.data[e], 1e-9);
    // centred on the origin
    for (int c = 0; c < dim; ++c) {
      double mean = 0.0;
      for (int i = 0; i < n; ++i) mean += estimate(i, c) / n;
      EXPECT_NEAR(mean, 0.0, 1e-9);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(OneTwoThree, MdsDimensionTest, ::testing::Values(1, 2, 3));

TEST(ClassicalMds, ColumnsBeyondTheRankAreZero) {
  const Matrix line = testing::RandomLayout(6, 1, 3);
  const Matrix estimate = ClassicalMds(testing::EuclideanDistances(line), 3).positions;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(estimate(i, 1), 0.0, 1e-6);
    EXPECT_NEAR(estimate(i, 2), 0.0, 1e-6);
  }
  EXPECT_LT(ProcrustesError(ProjectToDimension(line, 3), estimate), 1e-6);
}

TEST(ClassicalMds, SignIsDeterministic) {
  const Matrix truth = testing::RandomLayout(7, 2, 9);
  const Matrix a = ClassicalMds(testing::EuclideanDistances(truth), 2).positions;
  const Matrix b = ClassicalMds(testing::EuclideanDistances(truth), 2).positions;
  EXPECT_EQ(a, b);
  for (int c = 0; c < 2; ++c) {
    int largest = 0;
    for (int i = 0; i < 7; ++i) {
      if (std::abs(a(i, c)) > std::abs(a(largest, c))) largest = i;
    }
    EXPECT_GT(a(largest, c), 0.0);
  }
}

TEST(ClassicalMdsWithGaps, IsolatedSensorsSitAtTheOrigin) {
  const Matrix truth = testing::RandomLayout(5, 2, 2);
  const Matrix d = testing::EuclideanDistances(truth);
  Dissimilarities dissimilarities{5, d, std::vector<double>(25, 1.0), std::vector<uint8_t>(25, 1)};
  for (int j = 0; j < 5; ++j) dissimilarities.known[3 * 5 + j] = dissimilarities.known[j * 5 + 3] = 0;
  const MappingResult result = ClassicalMdsWithGaps(dissimilarities, 2);
  EXPECT_EQ(result.status, MappingStatus::kOk);
  EXPECT_EQ(result.unmeasured_sensors, std::vector<int>{3});
  const Matrix& estimate = result.positions;
  EXPECT_EQ(estimate(3, 0), 0.0);
  EXPECT_EQ(estimate(3, 1), 0.0);
  // the other four are exact
  Matrix truth4(4, 2), est4(4, 2);
  int k = 0;
  for (int i = 0; i < 5; ++i) {
    if (i == 3) continue;
    for (int c = 0; c < 2; ++c) {
      truth4(k, c) = truth(i, c);
      est4(k, c) = estimate(i, c);
    }
    ++k;
  }
  EXPECT_LT(ProcrustesError(truth4, est4), 1e-9);
}

TEST(ClassicalMdsWithGaps, NothingKnownSaysSoAndGivesZeros) {
  const Dissimilarities nothing{4, Matrix(4, 4), std::vector<double>(16, 0.0),
                                std::vector<uint8_t>(16, 0)};
  const MappingResult result = ClassicalMdsWithGaps(nothing, 2);
  EXPECT_EQ(result.status, MappingStatus::kNotEnoughData);
  EXPECT_FALSE(result.message.empty());
  EXPECT_EQ(result.unmeasured_sensors.size(), 4u);
  for (double v : result.positions.data) EXPECT_EQ(v, 0.0);
}

// The unknown pairs get the mean of the known off-diagonal entries, computed
// here directly, and MDS of that filled matrix is what comes back.
TEST(ClassicalMdsWithGaps, FillsUnknownPairsWithTheMeanOfTheKnownOnes) {
  const Matrix truth = testing::RandomLayout(6, 2, 4);
  Dissimilarities d{6, testing::EuclideanDistances(truth), std::vector<double>(36, 1.0), std::vector<uint8_t>(36, 1)};
  for (int i = 0; i < 6; ++i) d.known[i * 6 + i] = 0;
  d.known[0 * 6 + 4] = d.known[4 * 6 + 0] = 0;
  d.known[2 * 6 + 5] = d.known[5 * 6 + 2] = 0;
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      if (i != j && d.is_known(i, j)) {
        sum += d.values(i, j);
        ++count;
      }
    }
  }
  Matrix filled = d.values;
  filled(0, 4) = filled(4, 0) = filled(2, 5) = filled(5, 2) = sum / count;
  EXPECT_EQ(ClassicalMdsWithGaps(d, 2).positions, ClassicalMds(filled, 2).positions);
}

TEST(ClassicalMds, NonFiniteInputIsAFailureNotZeros) {
  Matrix d = testing::EuclideanDistances(testing::RandomLayout(5, 2, 6));
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    d(1, 3) = d(3, 1) = bad;
    const MappingResult result = ClassicalMds(d, 2);
    EXPECT_EQ(result.status, MappingStatus::kFailed) << bad;
    EXPECT_NE(result.message.find("(1, 3)"), std::string::npos) << result.message;
    for (double v : result.positions.data) EXPECT_EQ(v, 0.0);
  }
}

// Distances of any finite size: squared after a power-of-two normalisation,
// so 1e200 does not overflow and 1e-200 does not underflow.
TEST(ClassicalMds, AnyFiniteScaleReproducesTheConfiguration) {
  const Matrix truth = testing::RandomLayout(6, 2, 8);
  const Matrix d = testing::EuclideanDistances(truth);
  const Matrix ordinary = ClassicalMds(d, 2).positions;
  for (double scale : {1e200, 1e-200, 1e300, 1e-300}) {
    Matrix scaled = d;
    for (double& v : scaled.data) v *= scale;
    const MappingResult result = ClassicalMds(scaled, 2);
    ASSERT_EQ(result.status, MappingStatus::kOk) << scale;
    for (size_t k = 0; k < ordinary.data.size(); ++k) {
      EXPECT_NEAR(result.positions.data[k] / scale, ordinary.data[k], 1e-9) << scale;
    }
  }
  // a power of two changes no bit
  Matrix doubled = d;
  for (double& v : doubled.data) v *= 1024.0;
  Matrix back = ClassicalMds(doubled, 2).positions;
  for (double& v : back.data) v /= 1024.0;
  EXPECT_EQ(back, ordinary);
}

// The block iteration ClassicalMds uses from kTopEigenpairsFrom sensors on,
// against the full eigendecomposition, on noisy near-Euclidean and on
// strongly non-Euclidean dissimilarities: the same positions up to the
// gauge (compared through their Gram matrices X X^T, which any rotation
// within a repeated eigenvalue leaves alone).
TEST(ClassicalMds, ManySensorsGiveTheFullEigensolversPositions) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int n : {internal::kTopEigenpairsFrom, 200, 333}) {
    for (int dim : {1, 2, 3}) {
      for (double noise : {0.0, 0.05, 1.0}) {
        Matrix d(n, n);
        Eigen::MatrixXd points(n, 3);
        for (int i = 0; i < n; ++i) for (int c = 0; c < 3; ++c) points(i, c) = gauss(rng) * (c + 1);
        for (int i = 0; i < n; ++i) {
          for (int j = i + 1; j < n; ++j) {
            d(i, j) = d(j, i) = std::abs((points.row(i) - points.row(j)).norm() + noise * gauss(rng));
          }
        }
        const Matrix fast = ClassicalMds(d, dim).positions;
        // the reference: B and its full eigendecomposition, here
        Eigen::MatrixXd d2(n, n);
        for (int i = 0; i < n; ++i) for (int j = 0; j < n; ++j) d2(i, j) = d(i, j) * d(i, j);
        const Eigen::MatrixXd centring =
            Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / n);
        const Eigen::MatrixXd b = -0.5 * centring * d2 * centring;
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> full(b);
        Eigen::MatrixXd expected_gram = Eigen::MatrixXd::Zero(n, n);
        for (int c = 0; c < dim; ++c) {
          const double value = full.eigenvalues()(n - 1 - c);
          if (value > 0) {
            const Eigen::VectorXd v = full.eigenvectors().col(n - 1 - c);
            expected_gram += value * v * v.transpose();
          }
        }
        Eigen::MatrixXd x(n, dim);
        for (int i = 0; i < n; ++i) for (int c = 0; c < dim; ++c) x(i, c) = fast(i, c);
        const double error = (x * x.transpose() - expected_gram).norm() / expected_gram.norm();
        EXPECT_LT(error, 1e-9) << "n " << n << " dim " << dim << " noise " << noise;
        // near-Euclidean ones take the block iteration, not the fallback
        Eigen::VectorXd values;
        Eigen::MatrixXd vectors;
        if (noise < 0.1) {
          EXPECT_TRUE(internal::TopEigenpairs(b, dim, &values, &vectors));
        }
      }
    }
  }
}

// A block that only holds negative eigenvalues of larger magnitude than the
// top positive ones cannot vouch for them: TopEigenpairs says so and
// ClassicalMds takes the full solver.
TEST(TopEigenpairs, RefusesWhenNegativeEigenvaluesCouldHideThePositiveOnes) {
  const int n = 150;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::MatrixXd random(n, n);
  for (int i = 0; i < n; ++i) for (int j = 0; j < n; ++j) random(i, j) = gauss(rng);
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(random).householderQ();
  Eigen::VectorXd spectrum = Eigen::VectorXd::Constant(n, 0.01);
  spectrum(0) = 5.0;
  spectrum(1) = 4.0;
  for (int k = 2; k < 2 + 8; ++k) spectrum(k) = -10.0 - k;  // eight strong negative ones
  const Eigen::MatrixXd b = q * spectrum.asDiagonal() * q.transpose();
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  EXPECT_FALSE(internal::TopEigenpairs(b, 2, &values, &vectors));
  // with the negative ones weaker than the positive ones it finds them
  for (int k = 2; k < 2 + 8; ++k) spectrum(k) = -1.0;
  ASSERT_TRUE(internal::TopEigenpairs(q * spectrum.asDiagonal() * q.transpose(), 2, &values,
                                      &vectors));
  EXPECT_NEAR(values(0), 5.0, 1e-10);
  EXPECT_NEAR(values(1), 4.0, 1e-10);
  EXPECT_NEAR(std::abs(vectors.col(0).dot(q.col(0))), 1.0, 1e-10);
}

// Landmark MDS: the definition's promises on random layouts.
Matrix DistancesOf(const Matrix& points, double noise, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  const int n = points.rows;
  Matrix d(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      double squared = 0.0;
      for (int c = 0; c < points.cols; ++c) squared += std::pow(points(i, c) - points(j, c), 2);
      d(i, j) = d(j, i) = std::abs(std::sqrt(squared) + noise * gauss(rng));
    }
  }
  return d;
}

Matrix RandomPoints(int n, int dim, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix p(n, dim);
  for (double& v : p.data) v = u(rng);
  return p;
}

TEST(LandmarkMds, IsExactForEuclideanDistancesAndClassicalMdsForFewSensors) {
  std::mt19937_64 rng(21);
  for (int dim : {1, 2, 3}) {
    const Matrix points = RandomPoints(500, dim, rng);
    const Matrix d = DistancesOf(points, 0.0, rng);
    const MappingResult landmark = LandmarkMds(d, dim, 40);
    ASSERT_EQ(landmark.status, MappingStatus::kOk);
    EXPECT_LT(ProcrustesError(points, landmark.positions), 1e-9) << dim << "D";
    // centred on the origin, as classical MDS
    for (int c = 0; c < dim; ++c) {
      double mean = 0.0;
      for (int i = 0; i < 500; ++i) mean += landmark.positions(i, c) / 500;
      EXPECT_NEAR(mean, 0.0, 1e-12);
    }
    // no more sensors than landmarks: classical MDS, bit for bit
    Matrix few(30, 30);
    for (int i = 0; i < 30; ++i) for (int j = 0; j < 30; ++j) few(i, j) = d(i, j);
    EXPECT_EQ(LandmarkMds(few, dim, 40).positions, ClassicalMds(few, dim).positions);
  }
  EXPECT_THROW(LandmarkMds(Matrix(3, 3), 2, 0), std::invalid_argument);
}

// Each sensor is triangulated from m noisy distances where classical MDS uses
// all n, so its error is about sqrt(n / m) times classical MDS's: measured
// 2.4-2.5x at n = 400, m = 64 (docs/method.md). More landmarks, less error.
TEST(LandmarkMds, NoisyDistancesCostAboutTheSquareRootOfSensorsOverLandmarks) {
  std::mt19937_64 rng(22);
  for (double noise : {0.01, 0.05}) {
    const int n = 400;
    const Matrix points = RandomPoints(n, 2, rng);
    const Matrix d = DistancesOf(points, noise, rng);
    const double classical = ProcrustesError(points, ClassicalMds(d, 2).positions);
    double previous = 1.0;
    for (int m : {16, 64, 256}) {
      const double landmark = ProcrustesError(points, LandmarkMds(d, 2, m).positions);
      EXPECT_LE(landmark, 1.25 * std::sqrt(static_cast<double>(n) / m) * classical)
          << "noise " << noise << " landmarks " << m;
      EXPECT_LT(landmark, previous);
      previous = landmark;
    }
  }
}

TEST(LandmarkMds, AnyFiniteScaleAndGapsWork) {
  std::mt19937_64 rng(23);
  const Matrix points = RandomPoints(200, 2, rng);
  Matrix d = DistancesOf(points, 0.0, rng);
  for (double& v : d.data) v *= 1e200;  // squares would overflow unscaled
  const MappingResult huge = LandmarkMds(d, 2, 20);
  ASSERT_EQ(huge.status, MappingStatus::kOk);
  EXPECT_LT(ProcrustesError(points, huge.positions), 1e-9);
  for (double v : huge.positions.data) EXPECT_TRUE(std::isfinite(v));
  // an isolated sensor sits at the origin and is listed, as with classical MDS
  Dissimilarities gaps;
  gaps.num_sensors = 200;
  gaps.values = DistancesOf(points, 0.0, rng);
  gaps.weights.assign(200 * 200, 1.0);
  gaps.known.assign(200 * 200, 1);
  for (int k = 0; k < 200; ++k) gaps.known[7 * 200 + k] = gaps.known[k * 200 + 7] = 0;
  const MappingResult mapped = LandmarkMdsWithGaps(gaps, 2, 20);
  ASSERT_EQ(mapped.status, MappingStatus::kOk);
  EXPECT_EQ(mapped.unmeasured_sensors, std::vector<int>{7});
  EXPECT_EQ(mapped.positions(7, 0), 0.0);
}

}  // namespace
}  // namespace bodyschema
