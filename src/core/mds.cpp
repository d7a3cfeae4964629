// Classical MDS (Torgerson): double centring + top eigenpairs.
#include "bodyschema/mds.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/scaling.hpp"

namespace bodyschema {

MappingResult ClassicalMds(const Matrix& dissimilarity, int dim) {
  const int n = dissimilarity.rows;
  if (n < 1 || dissimilarity.cols != n || dim < 1) {
    throw std::invalid_argument("ClassicalMds: need a square matrix and dim >= 1");
  }
  MappingResult result;
  result.positions = Matrix(n, dim);
  double largest = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (!std::isfinite(dissimilarity(i, j))) {
        result.status = MappingStatus::kFailed;
        result.message = "classical MDS: dissimilarity (" + std::to_string(i) + ", " +
                         std::to_string(j) + ") is not finite";
        return result;
      }
      largest = std::max(largest, std::abs(dissimilarity(i, j)));
    }
  }
  // normalised by a power of two before squaring, so any finite D works and D
  // of ordinary size gives the same bits (scaling by 2^k commutes with rounding)
  const int shift = internal::NormalisingShift(largest);
  // B = -1/2 J D^2 J, without forming J
  Eigen::MatrixXd d2(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double d = std::ldexp(dissimilarity(i, j), shift);
      d2(i, j) = d * d;
    }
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
  if (solver.info() != Eigen::Success) {
    result.status = MappingStatus::kFailed;
    result.message = "classical MDS: the eigen-solver did not converge";
    return result;
  }
  for (int c = 0; c < dim && c < n; ++c) {
    const int k = n - 1 - c;
    const double value = solver.eigenvalues()(k);
    if (!(value > 0.0)) continue;  // beyond the rank (or numerical noise)
    Eigen::VectorXd v = solver.eigenvectors().col(k);
    Eigen::Index largest = 0;
    v.cwiseAbs().maxCoeff(&largest);
    if (v(largest) < 0.0) v = -v;
    const double length = std::sqrt(value);
    for (int i = 0; i < n; ++i) result.positions(i, c) = std::ldexp(v(i) * length, -shift);
  }
  return result;
}

MappingResult ClassicalMdsWithGaps(const Dissimilarities& dissimilarities, int dim) {
  const int n = dissimilarities.num_sensors;
  const Matrix& values = dissimilarities.values;
  MappingResult result;
  std::vector<int> active;
  double known_sum = 0.0;
  int64_t known_count = 0;
  for (int i = 0; i < n; ++i) {
    bool any = false;
    for (int j = 0; j < n; ++j) {
      if (i != j && dissimilarities.is_known(i, j)) {
        any = true;
        known_sum += values(i, j);
        ++known_count;
      }
    }
    (any ? active : result.isolated_sensors).push_back(i);
  }
  result.positions = Matrix(n, dim);
  if (active.size() < 2) {
    result.status = MappingStatus::kNotEnoughData;
    result.message = "fewer than two sensors have a measured pair: no positions yet";
    return result;
  }
  const double fill = known_sum / static_cast<double>(known_count);
  const int m = static_cast<int>(active.size());
  Matrix sub(m, m);
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      const int i = active[a], j = active[b];
      if (i == j) continue;
      sub(a, b) = dissimilarities.is_known(i, j) ? values(i, j) : fill;
    }
  }
  const MappingResult sub_result = ClassicalMds(sub, dim);
  result.status = sub_result.status;
  result.message = sub_result.message;
  if (sub_result.status != MappingStatus::kOk) return result;
  for (int a = 0; a < m; ++a) {
    for (int c = 0; c < dim; ++c) result.positions(active[a], c) = sub_result.positions(a, c);
  }
  return result;
}

}  // namespace bodyschema
