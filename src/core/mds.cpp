// Classical MDS (Torgerson): double centring + top eigenpairs.
#include "bodyschema/mds.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/landmarks.hpp"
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

namespace {

// The known part of `dissimilarities`, unknown pairs filled with the mean of
// the known ones, mapped by `solve`; unmeasured sensors at the origin.
template <typename Solve>
MappingResult WithGaps(const Dissimilarities& dissimilarities, int dim, Solve solve) {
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
    (any ? active : result.unmeasured_sensors).push_back(i);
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
  const MappingResult sub_result = solve(sub);
  result.status = sub_result.status;
  result.message = sub_result.message;
  if (sub_result.status != MappingStatus::kOk) return result;
  for (int a = 0; a < m; ++a) {
    for (int c = 0; c < dim; ++c) result.positions(active[a], c) = sub_result.positions(a, c);
  }
  return result;
}

}  // namespace

MappingResult ClassicalMdsWithGaps(const Dissimilarities& dissimilarities, int dim) {
  return WithGaps(dissimilarities, dim, [dim](const Matrix& d) { return ClassicalMds(d, dim); });
}

MappingResult LandmarkMdsWithGaps(const Dissimilarities& dissimilarities, int dim, int landmarks) {
  return WithGaps(dissimilarities, dim,
                  [dim, landmarks](const Matrix& d) { return LandmarkMds(d, dim, landmarks); });
}

MappingResult LandmarkMds(const Matrix& dissimilarity, int dim, int landmarks) {
  const int n = dissimilarity.rows;
  if (n < 1 || dissimilarity.cols != n || dim < 1 || landmarks < 1) {
    throw std::invalid_argument("LandmarkMds: need a square matrix, dim >= 1 and landmarks >= 1");
  }
  const int m = std::max(landmarks, dim + 1);
  if (n <= m) return ClassicalMds(dissimilarity, dim);
  for (double v : dissimilarity.data) {
    if (!std::isfinite(v)) return ClassicalMds(dissimilarity, dim);  // its failure message
  }
  // farthest-first landmarks, from the sensor farthest from all others
  std::vector<int> chosen;
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  int next = 0;
  double best_sum = -1.0;
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) sum += dissimilarity(i, j);
    if (sum > best_sum) best_sum = sum, next = i;
  }
  std::vector<uint8_t> is_landmark(n, 0);
  while (static_cast<int>(chosen.size()) < m) {
    chosen.push_back(next);
    is_landmark[next] = 1;
    int farthest = -1;
    for (int i = 0; i < n; ++i) {
      nearest[i] = std::min(nearest[i], dissimilarity(i, next));
      if (!is_landmark[i] && (farthest < 0 || nearest[i] > nearest[farthest])) farthest = i;
    }
    next = farthest;
  }
  // in units of a power of two, as ClassicalMds, so that squaring any finite
  // D stays finite; scaled back at the end
  double largest = 0.0;
  for (double v : dissimilarity.data) largest = std::max(largest, std::abs(v));
  const int shift = internal::NormalisingShift(largest);
  auto scaled = [&](int i, int j) { return std::ldexp(dissimilarity(i, j), shift); };
  Matrix landmark_d(m, m), to_landmarks(n, m);
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) landmark_d(a, b) = scaled(chosen[a], chosen[b]);
  }
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < m; ++a) to_landmarks(i, a) = scaled(i, chosen[a]);
  }
  return internal::TriangulateFromLandmarks(landmark_d, to_landmarks, dim, shift);
}

namespace internal {

MappingResult TriangulateFromLandmarks(const Matrix& landmark_d, const Matrix& to_landmarks,
                                       int dim, int shift) {
  const int m = landmark_d.rows, n = to_landmarks.rows;
  MappingResult result = ClassicalMds(landmark_d, dim);
  if (result.status != MappingStatus::kOk) return result;
  const Matrix& l = result.positions;  // m x dim, column c = v_c sqrt(lambda_c)
  // L#: column c is v_c / sqrt(lambda_c) = L_c / |L_c|^2 (zero beyond the rank)
  std::vector<double> inverse_norm(dim, 0.0);
  for (int c = 0; c < dim; ++c) {
    double squared = 0.0;
    for (int a = 0; a < m; ++a) squared += l(a, c) * l(a, c);
    inverse_norm[c] = squared > 0.0 ? 1.0 / squared : 0.0;
  }
  std::vector<double> mean_squared(m, 0.0);  // the landmarks' column means of D^2
  for (int b = 0; b < m; ++b) {
    for (int a = 0; a < m; ++a) mean_squared[b] += landmark_d(a, b) * landmark_d(a, b) / m;
  }
  Matrix positions(n, dim);
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < m; ++a) {
      const double d = to_landmarks(i, a);
      const double excess = d * d - mean_squared[a];
      for (int c = 0; c < dim; ++c) positions(i, c) += -0.5 * excess * l(a, c) * inverse_norm[c];
    }
  }
  for (int c = 0; c < dim; ++c) {
    double mean = 0.0;
    for (int i = 0; i < n; ++i) mean += positions(i, c) / n;
    for (int i = 0; i < n; ++i) positions(i, c) = std::ldexp(positions(i, c) - mean, -shift);
  }
  result.positions = std::move(positions);
  return result;
}

}  // namespace internal

}  // namespace bodyschema
