// Weighted SMACOF with missing pairs: a shortest-path start, Guttman
// transforms, a stopping rule on the weighted stress.
#include "bodyschema/smacof.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bodyschema/mds.hpp"
#include "core/guttman_loop.hpp"
#include "core/principal_axes.hpp"

namespace bodyschema {
namespace {

// A pair's weight in the fit: known pairs only, non-negative and finite.
double PairWeight(const Dissimilarities& d, int i, int j) {
  if (!d.is_known(i, j)) return 0.0;
  const double w = d.weights[static_cast<size_t>(i) * d.num_sensors + j];
  return std::isfinite(w) && w > 0.0 ? w : 0.0;
}

double Distance(const Eigen::MatrixXd& x, int a, int b) { return (x.row(a) - x.row(b)).norm(); }

// sigma over the active sensors, with the fit's own weights
double Stress(const Eigen::MatrixXd& weight, const Eigen::MatrixXd& delta,
              const Eigen::MatrixXd& x) {
  double residual = 0.0, norm = 0.0;
  for (int a = 0; a < x.rows(); ++a) {
    for (int b = a + 1; b < x.rows(); ++b) {
      if (weight(a, b) == 0.0) continue;
      const double r = Distance(x, a, b) - delta(a, b);
      residual += weight(a, b) * r * r;
      norm += weight(a, b) * delta(a, b) * delta(a, b);
    }
  }
  return norm > 0.0 ? residual / norm : 0.0;
}

}  // namespace

double WeightedStress(const Dissimilarities& dissimilarities, const Matrix& positions) {
  const int n = dissimilarities.num_sensors;
  if (positions.rows != n) throw std::invalid_argument("WeightedStress: one row per sensor");
  double residual = 0.0, norm = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double w = PairWeight(dissimilarities, i, j);
      if (w == 0.0) continue;
      double squared = 0.0;
      for (int c = 0; c < positions.cols; ++c) {
        const double diff = positions(i, c) - positions(j, c);
        squared += diff * diff;
      }
      const double delta = dissimilarities.values(i, j);
      residual += w * (std::sqrt(squared) - delta) * (std::sqrt(squared) - delta);
      norm += w * delta * delta;
    }
  }
  return norm > 0.0 ? residual / norm : 0.0;
}

namespace {

// The fit over the active sensors: weights, targets, and the shortest-path
// fill of the unknown pairs (Floyd-Warshall) that the start maps.
struct SmacofFit {
  Eigen::MatrixXd weight, delta, path;
  double mean_known = 0.0;
};

SmacofFit PrepareFit(const Dissimilarities& d, const std::vector<int>& active) {
  const int m = static_cast<int>(active.size());
  const double infinity = std::numeric_limits<double>::infinity();
  SmacofFit fit;
  fit.weight = Eigen::MatrixXd::Zero(m, m);
  fit.delta = Eigen::MatrixXd::Constant(m, m, infinity);
  double weight_sum = 0.0, known_sum = 0.0;
  int known_pairs = 0;
  for (int a = 0; a < m; ++a) {
    fit.delta(a, a) = 0.0;
    for (int b = 0; b < m; ++b) {
      if (a == b) continue;
      const double w = PairWeight(d, active[a], active[b]);
      if (w == 0.0) continue;
      fit.weight(a, b) = w;
      fit.delta(a, b) = d.values(active[a], active[b]);
      if (a < b) weight_sum += w, known_sum += fit.delta(a, b), ++known_pairs;
    }
  }
  fit.path = fit.delta;
  for (int k = 0; k < m; ++k) {
    for (int a = 0; a < m; ++a) {
      if (fit.path(a, k) == infinity) continue;
      for (int b = 0; b < m; ++b) {
        fit.path(a, b) = std::min(fit.path(a, b), fit.path(a, k) + fit.path(k, b));
      }
    }
  }
  // another group: tied loosely at the mean
  const double tiny = 1e-6 * weight_sum / known_pairs;
  fit.mean_known = known_sum / known_pairs;
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      if (a == b || fit.weight(a, b) > 0.0 || fit.path(a, b) != infinity) continue;
      fit.path(a, b) = fit.delta(a, b) = fit.mean_known;
      fit.weight(a, b) = tiny;
    }
  }
  return fit;
}

// The start: the caller's, or classical MDS of the filled matrix; a start
// of all one point spread apart. False (and `result` says why) on failure.
bool StartPositions(const SmacofFit& fit, const std::vector<int>& active, int dim,
                    const SmacofOptions& options, Eigen::MatrixXd* x, MappingResult* result) {
  const int m = static_cast<int>(active.size());
  x->resize(m, dim);
  if (options.start) {
    if (options.start->rows != result->positions.rows || options.start->cols != dim) {
      throw std::invalid_argument("WeightedSmacof: the start must be n x dim");
    }
    for (int a = 0; a < m; ++a) {
      for (int c = 0; c < dim; ++c) (*x)(a, c) = (*options.start)(active[a], c);
    }
  } else {
    Matrix filled(m, m);
    for (int a = 0; a < m; ++a) {
      for (int b = 0; b < m; ++b) filled(a, b) = 0.5 * (fit.path(a, b) + fit.path(b, a));
    }
    const MappingResult start = ClassicalMds(filled, dim);
    if (start.status != MappingStatus::kOk) {
      result->status = start.status;
      result->message = start.message;
      return false;
    }
    for (int a = 0; a < m; ++a) {
      for (int c = 0; c < dim; ++c) (*x)(a, c) = start.positions(a, c);
    }
  }
  if (x->norm() == 0.0) {
    for (int a = 0; a < m; ++a) {
      for (int c = 0; c < dim; ++c)
        (*x)(a, c) = std::cos(0.7548776662 * (a + 1) * (c + 1)) * fit.mean_known;
    }
  }
  return true;
}

// Guttman transforms X <- V^+ B(X) X until the stress stops falling. False
// (and `result` says why) on failure.
bool Iterate(const SmacofFit& fit, const SmacofOptions& options, Eigen::MatrixXd* x,
             SmacofReport* report, MappingResult* result) {
  const int m = static_cast<int>(x->rows());
  // V + 11^T / m, whose inverse acts as V^+ on B(X) X (its columns sum to zero)
  Eigen::MatrixXd v = -fit.weight;
  for (int a = 0; a < m; ++a) v(a, a) = fit.weight.row(a).sum();
  v.array() += 1.0 / m;
  const Eigen::LDLT<Eigen::MatrixXd> solver(v);
  if (solver.info() != Eigen::Success) {
    result->status = MappingStatus::kFailed;
    result->message = "SMACOF: the weight matrix could not be factored";
    return false;
  }
  Eigen::MatrixXd b(m, m);
  auto transform = [&](const Eigen::MatrixXd& current) -> Eigen::MatrixXd {
    for (int a = 0; a < m; ++a) {
      double diagonal = 0.0;
      for (int c = 0; c < m; ++c) {
        if (a == c) continue;
        const double d = Distance(current, a, c);
        const double entry =
            fit.weight(a, c) > 0.0 && d > 0.0 ? -fit.weight(a, c) * fit.delta(a, c) / d : 0.0;
        b(a, c) = entry;
        diagonal -= entry;
      }
      b(a, a) = diagonal;
    }
    return solver.solve(b * current);
  };
  return internal::GuttmanLoop(
      options, transform,
      [&](const Eigen::MatrixXd& positions) { return Stress(fit.weight, fit.delta, positions); }, x,
      report, result);
}

}  // namespace

MappingResult WeightedSmacof(const Dissimilarities& dissimilarities, int dim,
                             const SmacofOptions& options, SmacofReport* report) {
  const int n = dissimilarities.num_sensors;
  if (dim < 1 || dissimilarities.values.rows != n || dissimilarities.values.cols != n ||
      dissimilarities.weights.size() != static_cast<size_t>(n) * n ||
      dissimilarities.known.size() != static_cast<size_t>(n) * n) {
    throw std::invalid_argument(
        "WeightedSmacof: n x n dissimilarities, weights and known; dim >= 1");
  }
  if (report) *report = SmacofReport{};
  MappingResult result;
  result.positions = Matrix(n, dim);
  std::vector<int> active;
  for (int i = 0; i < n; ++i) {
    bool any = false;
    for (int j = 0; j < n && !any; ++j) any = i != j && PairWeight(dissimilarities, i, j) > 0.0;
    (any ? active : result.unmeasured_sensors).push_back(i);
  }
  if (active.size() < 2) {
    result.status = MappingStatus::kNotEnoughData;
    result.message = "fewer than two sensors have a measured pair: no positions yet";
    return result;
  }
  for (int a : active) {
    for (int b : active) {
      const double v = dissimilarities.values(a, b);
      if (PairWeight(dissimilarities, a, b) > 0.0 && !(std::isfinite(v) && v >= 0.0)) {
        result.status = MappingStatus::kFailed;
        result.message = "SMACOF: dissimilarity (" + std::to_string(a) + ", " +
                         std::to_string(b) + ") is not a finite non-negative number";
        return result;
      }
    }
  }
  const SmacofFit fit = PrepareFit(dissimilarities, active);
  Eigen::MatrixXd x;
  if (!StartPositions(fit, active, dim, options, &x, &result)) return result;
  if (!Iterate(fit, options, &x, report, &result)) return result;
  if (!options.principal_axes) {
    for (size_t a = 0; a < active.size(); ++a) {
      for (int c = 0; c < dim; ++c) result.positions(active[a], c) = x(a, c);
    }
    return result;
  }
  internal::PlaceOnPrincipalAxes(std::move(x), active, dim, &result.positions);
  return result;
}

namespace internal {

void PlaceOnPrincipalAxes(Eigen::MatrixXd x, const std::vector<int>& active, int dim,
                          Matrix* positions) {
  x.rowwise() -= x.colwise().mean();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(x, Eigen::ComputeThinV);
  Eigen::MatrixXd axes = x * svd.matrixV();
  for (int c = 0; c < axes.cols(); ++c) {
    Eigen::Index largest = 0;
    axes.col(c).cwiseAbs().maxCoeff(&largest);
    if (axes(largest, c) < 0.0) axes.col(c) *= -1.0;
  }
  for (size_t a = 0; a < active.size(); ++a) {
    for (int c = 0; c < dim && c < axes.cols(); ++c) (*positions)(active[a], c) = axes(a, c);
  }
}

}  // namespace internal
}  // namespace bodyschema
