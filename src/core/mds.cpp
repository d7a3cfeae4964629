// Classical MDS (Torgerson): double centring + top eigenpairs.
#include "bodyschema/mds.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace bodyschema {

Matrix ClassicalMds(const Matrix& dissimilarity, int dim) {
  const int n = dissimilarity.rows;
  if (n < 1 || dissimilarity.cols != n || dim < 1) {
    throw std::invalid_argument("ClassicalMds: need a square matrix and dim >= 1");
  }
  // B = -1/2 J D^2 J, without forming J
  Eigen::MatrixXd d2(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) d2(i, j) = dissimilarity(i, j) * dissimilarity(i, j);
  }
  const Eigen::VectorXd row_mean = d2.rowwise().mean();
  const double total_mean = row_mean.mean();
  Eigen::MatrixXd b = d2;
  b.colwise() -= row_mean;
  b.rowwise() -= row_mean.transpose();
  b.array() += total_mean;
  b *= -0.5;
  b = 0.5 * (b + b.transpose());  // exact symmetry for the solver

  // eigenvalues come sorted ascending: the top `dim` are at the end
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(b);
  Matrix positions(n, dim);
  if (solver.info() != Eigen::Success) return positions;
  for (int c = 0; c < dim && c < n; ++c) {
    const int k = n - 1 - c;
    const double value = solver.eigenvalues()(k);
    if (!(value > 0.0)) continue;  // beyond the rank (or numerical noise)
    Eigen::VectorXd v = solver.eigenvectors().col(k);
    Eigen::Index largest = 0;
    v.cwiseAbs().maxCoeff(&largest);
    if (v(largest) < 0.0) v = -v;
    const double length = std::sqrt(value);
    for (int i = 0; i < n; ++i) positions(i, c) = v(i) * length;
  }
  return positions;
}

Matrix ClassicalMdsWithGaps(const Matrix& dissimilarity, const std::vector<unsigned char>& known,
                            int dim, std::vector<int>* isolated) {
  const int n = dissimilarity.rows;
  isolated->clear();
  std::vector<int> active;
  double known_sum = 0.0;
  int64_t known_count = 0;
  for (int i = 0; i < n; ++i) {
    bool any = false;
    for (int j = 0; j < n; ++j) {
      if (i != j && known[static_cast<size_t>(i) * n + j]) {
        any = true;
        known_sum += dissimilarity(i, j);
        ++known_count;
      }
    }
    (any ? active : *isolated).push_back(i);
  }
  Matrix positions(n, dim);
  if (active.size() < 2) return positions;
  const double fill = known_sum / static_cast<double>(known_count);
  const int m = static_cast<int>(active.size());
  Matrix sub(m, m);
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      const int i = active[a], j = active[b];
      if (i == j) continue;
      sub(a, b) = known[static_cast<size_t>(i) * n + j] ? dissimilarity(i, j) : fill;
    }
  }
  const Matrix sub_positions = ClassicalMds(sub, dim);
  for (int a = 0; a < m; ++a) {
    for (int c = 0; c < dim; ++c) positions(active[a], c) = sub_positions(a, c);
  }
  return positions;
}

}  // namespace bodyschema
