// The mappers on peers' published cases: scikit-learn's
// sklearn/manifold/tests/test_mds.py (Borg and Groenen, "Modern
// Multidimensional Scaling", p. 154) and the textbook identities.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/mds.hpp"
#include "bodyschema/smacof.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

Dissimilarities AllKnown(const Matrix& values) {
  const int n = values.rows;
  Dissimilarities d;
  d.num_sensors = n;
  d.values = values;
  d.weights.assign(static_cast<size_t>(n) * n, 1.0);
  d.known.assign(static_cast<size_t>(n) * n, 1);
  for (int i = 0; i < n; ++i) d.weights[i * n + i] = 0.0, d.known[i * n + i] = 0;
  return d;
}

Matrix FromRows(std::initializer_list<std::initializer_list<double>> rows) {
  Matrix m(static_cast<int>(rows.size()), static_cast<int>(rows.begin()->size()));
  int i = 0;
  for (const auto& row : rows) {
    int j = 0;
    for (double v : row) m(i, j++) = v;
    ++i;
  }
  return m;
}

TEST(PublishedCases, OneSmacofIterationFromBorgAndGroenensStart) {
  const Matrix delta = FromRows({{0, 5, 3, 4}, {5, 0, 2, 2}, {3, 2, 0, 1}, {4, 2, 1, 0}});
  const Matrix start = FromRows({{-0.266, -0.539}, {0.451, 0.252}, {0.016, -0.238}, {-0.200, 0.524}});
  const Matrix expected =
      FromRows({{-1.415, -2.471}, {1.633, 1.107}, {0.249, -0.067}, {-0.468, 1.431}});
  SmacofOptions options;
  options.max_iterations = 1;
  options.start = &start;
  options.principal_axes = false;
  SmacofReport report;
  const MappingResult result = WeightedSmacof(AllKnown(delta), 2, options, &report);
  ASSERT_EQ(result.status, MappingStatus::kOk);
  EXPECT_EQ(report.iterations, 1);
  for (size_t k = 0; k < expected.data.size(); ++k) {
    EXPECT_NEAR(result.positions.data[k], expected.data[k], 1.5e-3) << k;  // 3 decimals
  }
}

TEST(PublishedCases, SmacofRecoversExactPointsWithStressBelowOneInAMillion) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  for (int dim = 1; dim <= 3; ++dim) {
    Matrix points(12, dim);
    for (double& v : points.data) v = normal(rng);
    SmacofReport report;
    const Dissimilarities d = AllKnown(testing::EuclideanDistances(points));
    const MappingResult result = WeightedSmacof(d, dim, {}, &report);
    ASSERT_EQ(result.status, MappingStatus::kOk);
    EXPECT_LT(WeightedStress(d, result.positions), 1e-6) << dim;
    EXPECT_LT(ProcrustesError(points, result.positions), 1e-3) << dim;
  }
}

TEST(PublishedCases, ClassicalMdsOfEuclideanDistancesIsPca) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> normal;
  Matrix points(20, 3);
  for (int i = 0; i < 20; ++i) {
    points(i, 0) = 3.0 * normal(rng);
    points(i, 1) = 1.5 * normal(rng);
    points(i, 2) = 0.5 * normal(rng);
  }
  // PCA: the centred points on their right singular vectors, each sign so
  // that its largest-magnitude entry is positive (ClassicalMds's rule)
  Eigen::MatrixXd x(20, 3);
  for (int i = 0; i < 20; ++i) {
    for (int c = 0; c < 3; ++c) x(i, c) = points(i, c);
  }
  x.rowwise() -= x.colwise().mean();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(x, Eigen::ComputeThinV);
  Eigen::MatrixXd pca = x * svd.matrixV();
  for (int c = 0; c < 3; ++c) {
    Eigen::Index largest = 0;
    pca.col(c).cwiseAbs().maxCoeff(&largest);
    if (pca(largest, c) < 0.0) pca.col(c) *= -1.0;
  }
  for (int dim = 1; dim <= 3; ++dim) {
    const MappingResult mds = ClassicalMds(testing::EuclideanDistances(points), dim);
    ASSERT_EQ(mds.status, MappingStatus::kOk);
    for (int i = 0; i < 20; ++i) {
      for (int c = 0; c < dim; ++c) EXPECT_NEAR(mds.positions(i, c), pca(i, c), 1e-9) << dim;
    }
  }
}

}  // namespace
}  // namespace bodyschema
