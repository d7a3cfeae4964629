// The slow, obviously right far-field fit the fast one is tested against:
// Levenberg-Marquardt on every unknown at once with dense normal equations
// and a Huber loss, t_ik = o_k + q_i . v_k / |v_k| (q_i = p_i / c), and the
// noise floor of that model (its Cramer-Rao bound).
#ifndef BODYSCHEMA_TESTS_SUPPORT_PLANE_WAVE_REFERENCE_HPP_
#define BODYSCHEMA_TESTS_SUPPORT_PLANE_WAVE_REFERENCE_HPP_

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "bodyschema/matrix.hpp"
#include "support/arrival_events.hpp"
#include "support/dense_levenberg_marquardt.hpp"

namespace bodyschema::testing {

// The RMS distance between the fit and the truth after a rotation (and
// mirror) and a translation, but no scaling: the fit must be metric.
inline double RigidRmsError(const Matrix& truth, const Matrix& fit) {
  Eigen::MatrixXd a(truth.rows, truth.cols), b(fit.rows, fit.cols);
  for (int i = 0; i < truth.rows; ++i) {
    for (int c = 0; c < truth.cols; ++c) a(i, c) = truth(i, c), b(i, c) = fit(i, c);
  }
  a.rowwise() -= a.colwise().mean();
  b.rowwise() -= b.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(b.transpose() * a,
                                        Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::MatrixXd rotation = svd.matrixU() * svd.matrixV().transpose();
  return std::sqrt((b * rotation - a).squaredNorm() / a.rows());
}

// The arrays of the measurements: 16 sensors in a ball of 0.15 m
// (12 in a disc in 2D), 400 plane waves, 343 m/s, 20 us timing noise, wild
// cells of up to +-5 ms.
struct GeometryCase {
  const char* name;
  int dim;
  DirectionSpread spread;
};
inline constexpr GeometryCase kGeometries[] = {{"sphere", 3, DirectionSpread::kAll},
                                               {"hemisphere", 3, DirectionSpread::kHemisphere},
                                               {"horizon band", 3, DirectionSpread::kHorizonBand},
                                               {"plane", 2, DirectionSpread::kAll}};

struct PlaneWaveParameters {
  Eigen::MatrixXd q, v;  // n x d sensors / c; m x d directions (any length)
  Eigen::VectorXd o;     // m event times
};

// Huber's loss of every observed cell's residual, delta in time units.
inline double HuberCost(const Matrix& times, const PlaneWaveParameters& x, double delta) {
  double cost = 0.0;
  for (int i = 0; i < times.rows; ++i) {
    for (int k = 0; k < times.cols; ++k) {
      if (std::isnan(times(i, k))) continue;
      const double r = std::abs(times(i, k) - x.o(k) - x.q.row(i).dot(x.v.row(k).normalized()));
      cost += r <= delta ? 0.5 * r * r : delta * (r - 0.5 * delta);
    }
  }
  return cost;
}

// Minimises HuberCost from `x` (each step: the weighted Gauss-Newton system
// over all n d + m d + m unknowns, damped by Marquardt's lambda).
// With offsets_only, the sensors and directions stay as given.
inline PlaneWaveParameters ReferencePlaneWaveFit(const Matrix& times, PlaneWaveParameters x,
                                                 double delta, bool offsets_only = false) {
  const int n = times.rows, m = times.cols, d = static_cast<int>(x.q.cols());
  const int unknowns = n * d + m * d + m;
  int cells = 0;
  for (double t : times.data) cells += !std::isnan(t);
  // the weighted Jacobian, a row per observed cell: sqrt(w) d(model)/d(unknowns)
  auto linearise = [&](const PlaneWaveParameters& at, Eigen::MatrixXd* jacobian,
                       Eigen::VectorXd* residual) {
    *jacobian = Eigen::MatrixXd::Zero(cells, unknowns);
    residual->resize(cells);
    int row = 0;
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < m; ++k) {
        if (std::isnan(times(i, k))) continue;
        const double length = at.v.row(k).norm();
        const Eigen::VectorXd u = at.v.row(k).transpose() / length;
        const double r = times(i, k) - at.o(k) - at.q.row(i).dot(u);
        const double root = std::sqrt(std::abs(r) <= delta ? 1.0 : delta / std::abs(r));
        const Eigen::MatrixXd projector = Eigen::MatrixXd::Identity(d, d) - u * u.transpose();
        jacobian->block(row, i * d, 1, d) = root * u.transpose();
        jacobian->block(row, n * d + k * d, 1, d) =
            root * (projector * at.q.row(i).transpose()).transpose() / length;
        (*jacobian)(row, n * d + m * d + k) = root;
        (*residual)(row) = root * r;
        ++row;
      }
    }
    if (offsets_only) jacobian->leftCols(n * d + m * d).setZero();
  };
  auto moved = [&](PlaneWaveParameters trial, const Eigen::VectorXd& step) {
    for (int i = 0; i < n; ++i) trial.q.row(i) += step.segment(i * d, d).transpose();
    for (int k = 0; k < m; ++k) {
      trial.v.row(k) += step.segment(n * d + k * d, d).transpose();
      trial.v.row(k).normalize();  // the model sees its direction only
      trial.o(k) += step(n * d + m * d + k);
    }
    return trial;
  };
  return DenseLevenbergMarquardt(
      std::move(x), 2000,
      [&](const PlaneWaveParameters& at) { return HuberCost(times, at, delta); }, linearise, moved);
}

// The noise floor: the RMS position error (metres) an efficient estimator
// reaches with the directions and event times unknown, from the Fisher
// information of the positions with the events' unknowns eliminated, its
// pseudo-inverse (the gauge: a shift and a rotation), times sigma^2,
// over the clean present cells.
inline double PlaneWaveNoiseFloor(const EventSet& set, double sigma, double speed) {
  const int n = set.times.rows, m = set.times.cols, d = set.layout.cols;
  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(n * d, n * d);
  for (int k = 0; k < m; ++k) {
    Eigen::VectorXd u(d);
    for (int c = 0; c < d; ++c) u(c) = set.directions(k, c);
    // the event's unknowns: o_k and u_k's tangent steps
    Eigen::MatrixXd tangent = Eigen::MatrixXd::Identity(d, d) - u * u.transpose();
    Eigen::MatrixXd event_block = Eigen::MatrixXd::Zero(d + 1, d + 1);
    std::vector<std::pair<int, Eigen::MatrixXd>> coupling;
    for (int i = 0; i < n; ++i) {
      if (std::isnan(set.times(i, k)) || set.wild(i, k)) continue;
      Eigen::VectorXd e(d + 1);
      e(0) = 1.0;
      Eigen::VectorXd p(d);
      for (int c = 0; c < d; ++c) p(c) = set.layout(i, c) / speed;
      e.tail(d) = tangent * p;
      event_block += e * e.transpose();
      information.block(i * d, i * d, d, d) += u * u.transpose();
      coupling.emplace_back(i, u * e.transpose());
    }
    if (coupling.empty()) continue;
    // pseudo-inverse: the tangent parametrisation has one null direction (along u)
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> spectrum(event_block);
    Eigen::VectorXd inverse = spectrum.eigenvalues();
    for (int c = 0; c <= d; ++c) {
      inverse(c) = inverse(c) > 1e-12 * spectrum.eigenvalues().maxCoeff() ? 1.0 / inverse(c) : 0.0;
    }
    const Eigen::MatrixXd block_inverse =
        spectrum.eigenvectors() * inverse.asDiagonal() * spectrum.eigenvectors().transpose();
    for (const auto& [i, wi] : coupling) {
      for (const auto& [j, wj] : coupling) {
        information.block(i * d, j * d, d, d) -= wi * block_inverse * wj.transpose();
      }
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> spectrum(information);
  const double largest = spectrum.eigenvalues().maxCoeff();
  double trace = 0.0;
  for (int c = 0; c < n * d; ++c) {
    if (spectrum.eigenvalues()(c) > 1e-9 * largest) trace += 1.0 / spectrum.eigenvalues()(c);
  }
  return sigma * speed * std::sqrt(trace / n);
}

}  // namespace bodyschema::testing

#endif  // BODYSCHEMA_TESTS_SUPPORT_PLANE_WAVE_REFERENCE_HPP_
