// Classical MDS (Torgerson): double centring + top eigenpairs.
#include "bodyschema/mds.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/scaling.hpp"
#include "core/top_eigenpairs.hpp"

namespace bodyschema {

namespace internal {

bool TopEigenpairs(const Eigen::MatrixXd& b, int k, Eigen::VectorXd* values,
                   Eigen::MatrixXd* vectors) {
  const int n = static_cast<int>(b.rows());
  const int p = std::min(n, k + kTopEigenpairsGuard);
  // a fixed start, so that the result depends on B alone (a resumed
  // estimate gives the same bits): B times a deterministic spread of columns
  Eigen::MatrixXd start(n, p);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < p; ++c) start(i, c) = std::cos(0.7548776662 * (i + 1) * (c + 1) + c);
  }
  Eigen::MatrixXd basis = Eigen::HouseholderQR<Eigen::MatrixXd>(b * start).householderQ() *
                          Eigen::MatrixXd::Identity(n, p);
  const double scale = b.cwiseAbs().maxCoeff() * n;  // >= |every eigenvalue|
  if (!(scale > 0.0)) return false;
  for (int iteration = 0; iteration < kTopEigenpairsIterations; ++iteration) {
    const Eigen::MatrixXd image = b * basis;  // the one n x n x p product per iteration
    // Rayleigh-Ritz in the block, Ritz values by magnitude, largest first
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> small(basis.transpose() * image);
    if (small.info() != Eigen::Success) return false;
    std::vector<int> order(p);
    for (int c = 0; c < p; ++c) order[c] = c;
    std::sort(order.begin(), order.end(), [&](int x, int y) {
      return std::abs(small.eigenvalues()(x)) > std::abs(small.eigenvalues()(y));
    });
    Eigen::MatrixXd rotation(p, p);
    Eigen::VectorXd ritz(p);
    for (int c = 0; c < p; ++c) {
      rotation.col(c) = small.eigenvectors().col(order[c]);
      ritz(c) = small.eigenvalues()(order[c]);
    }
    const Eigen::MatrixXd ritz_vectors = basis * rotation, ritz_images = image * rotation;
    // the k largest Ritz values (by value) among the block's
    std::vector<int> by_value(p);
    for (int c = 0; c < p; ++c) by_value[c] = c;
    std::stable_sort(by_value.begin(), by_value.end(),
                     [&](int x, int y) { return ritz(x) > ritz(y); });
    bool converged = true;
    for (int c = 0; c < k; ++c) {
      const int j = by_value[c];
      const double residual = (ritz_images.col(j) - ritz(j) * ritz_vectors.col(j)).norm();
      if (!(residual <= kTopEigenpairsTolerance * scale)) converged = false;
    }
    if (converged) {
      // every eigenvalue outside the block is at most the block's smallest in
      // magnitude: below the k-th by value, or the block may have missed one
      if (std::abs(ritz(p - 1)) >= ritz(by_value[k - 1]) && p < n) return false;
      values->resize(k);
      vectors->resize(n, k);
      for (int c = 0; c < k; ++c) {
        (*values)(c) = ritz(by_value[c]);
        vectors->col(c) = ritz_vectors.col(by_value[c]);
      }
      return true;
    }
    basis = Eigen::HouseholderQR<Eigen::MatrixXd>(ritz_images).householderQ() *
            Eigen::MatrixXd::Identity(n, p);
  }
  return false;
}

}  // namespace internal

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

  Eigen::VectorXd values;   // the top `dim` eigenvalues, largest first
  Eigen::MatrixXd vectors;  // their eigenvectors
  if (!(n >= internal::kTopEigenpairsFrom &&
        internal::TopEigenpairs(b, std::min(dim, n), &values, &vectors))) {
    // eigenvalues come sorted ascending: the top `dim` are at the end
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(b);
    if (solver.info() != Eigen::Success) {
      result.status = MappingStatus::kFailed;
      result.message = "classical MDS: the eigen-solver did not converge";
      return result;
    }
    const int top = std::min(dim, n);
    values = solver.eigenvalues().tail(top).reverse();
    vectors = solver.eigenvectors().rightCols(top).rowwise().reverse();
  }
  for (int c = 0; c < values.size(); ++c) {
    const double value = values(c);
    if (!(value > 0.0)) continue;  // beyond the rank (or numerical noise)
    Eigen::VectorXd v = vectors.col(c);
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
