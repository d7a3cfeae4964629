// The slow, obviously right point-source fit the fast one is tested against:
// Levenberg-Marquardt on every unknown at once with dense normal equations,
// t_ik = o_k + |q_i - y_k| (q = p / c, y = s / c, each source's place
// explicit), and the noise floor of that model (its Cramer-Rao bound).
#ifndef BODYSCHEMA_TESTS_SUPPORT_POINT_SOURCE_REFERENCE_HPP_
#define BODYSCHEMA_TESTS_SUPPORT_POINT_SOURCE_REFERENCE_HPP_

#include <Eigen/Dense>
#include <cmath>
#include <utility>
#include <vector>

#include "bodyschema/matrix.hpp"
#include "support/arrival_events.hpp"
#include "support/dense_levenberg_marquardt.hpp"

namespace bodyschema::testing {

struct PointSourceParameters {
  Eigen::MatrixXd q, y;  // n x d sensors / c; m x d sources / c
  Eigen::VectorXd o;     // m emission times
};

inline PointSourceParameters TruePointSources(const EventSet& set, double speed) {
  const int n = set.layout.rows, m = set.sources.rows, d = set.layout.cols;
  PointSourceParameters x{Eigen::MatrixXd(n, d), Eigen::MatrixXd(m, d), Eigen::VectorXd(m)};
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < d; ++c) x.q(i, c) = set.layout(i, c) / speed;
  for (int k = 0; k < m; ++k) {
    for (int c = 0; c < d; ++c) x.y(k, c) = set.sources(k, c) / speed;
    x.o(k) = set.emitted[k];
  }
  return x;
}

// The sum of squared residuals over the present cells.
inline double PointSourceCost(const Matrix& times, const PointSourceParameters& x) {
  double cost = 0.0;
  for (int i = 0; i < times.rows; ++i) {
    for (int k = 0; k < times.cols; ++k) {
      if (std::isnan(times(i, k))) continue;
      const double r = times(i, k) - x.o(k) - (x.q.row(i) - x.y.row(k)).norm();
      cost += r * r;
    }
  }
  return cost;
}

// Minimises PointSourceCost from `x`; each step the Gauss-Newton system over
// all n d + m d + m unknowns, damped by Marquardt's lambda.
inline PointSourceParameters ReferencePointSourceFit(const Matrix& times, PointSourceParameters x) {
  const int n = times.rows, m = times.cols, d = static_cast<int>(x.q.cols());
  const int unknowns = n * d + m * d + m;
  int cells = 0;
  for (double t : times.data) cells += !std::isnan(t);
  auto linearise = [&](const PointSourceParameters& at, Eigen::MatrixXd* jacobian,
                       Eigen::VectorXd* residual) {
    *jacobian = Eigen::MatrixXd::Zero(cells, unknowns);
    residual->resize(cells);
    int row = 0;
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < m; ++k) {
        if (std::isnan(times(i, k))) continue;
        const Eigen::RowVectorXd difference = at.q.row(i) - at.y.row(k);
        const double distance = difference.norm();
        const Eigen::RowVectorXd g = difference / distance;
        jacobian->block(row, i * d, 1, d) = g;
        jacobian->block(row, n * d + k * d, 1, d) = -g;
        (*jacobian)(row, n * d + m * d + k) = 1.0;
        (*residual)(row) = times(i, k) - at.o(k) - distance;
        ++row;
      }
    }
  };
  auto moved = [&](PointSourceParameters trial, const Eigen::VectorXd& step) {
    for (int i = 0; i < n; ++i) trial.q.row(i) += step.segment(i * d, d).transpose();
    for (int k = 0; k < m; ++k) {
      trial.y.row(k) += step.segment(n * d + k * d, d).transpose();
      trial.o(k) += step(n * d + m * d + k);
    }
    return trial;
  };
  return DenseLevenbergMarquardt(
      std::move(x), 500,
      [&](const PointSourceParameters& at) { return PointSourceCost(times, at); }, linearise,
      moved);
}

// The noise floor: the RMS position error (in the layout's units) an
// efficient estimator reaches with every source and emission time unknown:
// the Fisher information of the positions with each event's unknowns
// eliminated, its pseudo-inverse (the gauge: shifts and rotations), times
// sigma^2, over the clean present cells.
inline double PointSourceNoiseFloor(const EventSet& set, double sigma, double speed) {
  const int n = set.times.rows, m = set.times.cols, d = set.layout.cols;
  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(n * d, n * d);
  for (int k = 0; k < m; ++k) {
    Eigen::MatrixXd event_block = Eigen::MatrixXd::Zero(d + 1, d + 1);
    std::vector<std::pair<int, Eigen::MatrixXd>> coupling;
    for (int i = 0; i < n; ++i) {
      if (std::isnan(set.times(i, k)) || set.wild(i, k)) continue;
      Eigen::VectorXd g(d);
      for (int c = 0; c < d; ++c) g(c) = set.layout(i, c) - set.sources(k, c);
      g.normalize();
      Eigen::VectorXd e(d + 1);  // the event's unknowns: o_k, then y_k
      e(0) = 1.0;
      e.tail(d) = -g;
      event_block += e * e.transpose();
      information.block(i * d, i * d, d, d) += g * g.transpose();
      coupling.emplace_back(i, g * e.transpose());
    }
    if (coupling.empty()) continue;
    // pseudo-inverse: an event heard by d or fewer clean cells is not located
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> event_spectrum(event_block);
    Eigen::VectorXd inverse = event_spectrum.eigenvalues();
    for (int c = 0; c <= d; ++c) {
      inverse(c) =
          inverse(c) > 1e-12 * event_spectrum.eigenvalues().maxCoeff() ? 1.0 / inverse(c) : 0.0;
    }
    const Eigen::MatrixXd block_inverse = event_spectrum.eigenvectors() * inverse.asDiagonal() *
                                          event_spectrum.eigenvectors().transpose();
    for (const auto& [i, wi] : coupling) {
      for (const auto& [j, wj] : coupling) {
        information.block(i * d, j * d, d, d) -= wi * block_inverse * wj.transpose();
      }
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> spectrum(information);
  const int gauge = d * (d + 1) / 2;
  double trace = 0.0;
  for (int c = gauge; c < n * d; ++c) trace += 1.0 / spectrum.eigenvalues()(c);
  return sigma * speed * std::sqrt(trace / n);
}

}  // namespace bodyschema::testing

#endif  // BODYSCHEMA_TESTS_SUPPORT_POINT_SOURCE_REFERENCE_HPP_
