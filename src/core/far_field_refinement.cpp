// Levenberg-Marquardt for the plane-wave model with the events eliminated
// (far_field_refinement.hpp). Gauss-Newton on r_ik = t_ik - o_k - q_i . u_k:
// the model's derivatives are u_k for q_i, 1 for o_k and B_k^T q_i for u_k's
// tangent step (u_k <- normalise(u_k + B_k delta)).
#include "far_field_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace bodyschema::far_field {

SmallMatrix TangentBasis(const SmallVector& u) {
  const int d = static_cast<int>(u.size());
  SmallMatrix basis(d, std::max(d - 1, 0));
  if (d == 2) basis.col(0) << -u(1), u(0);
  if (d == 3) {
    int axis = 0;
    u.cwiseAbs().minCoeff(&axis);  // the axis least along u: a well-conditioned cross product
    const Eigen::Vector3d unit(u(0), u(1), u(2));
    const Eigen::Vector3d first = unit.cross(Eigen::Vector3d::Unit(axis)).normalized();
    basis.col(0) = first;
    basis.col(1) = unit.cross(first);
  }
  return basis;
}

double PlaneWaveCost(const ActiveCells& cells, const PlaneWaveModel& model) {
  double cost = 0.0;
  for (int k = 0; k < cells.t->cols(); ++k) {
    for (int i = 0; i < cells.t->rows(); ++i) {
      if (!cells.Active(i, k)) continue;
      const double r = (*cells.t)(i, k) - model.o(k) - model.q.row(i).dot(model.u.row(k));
      cost += r * r;
    }
  }
  return cost;
}

namespace {

// The undamped normal equations at one point (sensors q_i; events o_k then
// u_k's tangent step), and each event's tangent basis B_k.
struct PlaneWaveBlocks {
  least_squares::EliminationBlocks equations;
  std::vector<SmallMatrix> tangent;
};

PlaneWaveBlocks BuildPlaneWaveBlocks(const ActiveCells& cells, const PlaneWaveModel& model) {
  const int n = static_cast<int>(cells.t->rows()), m = static_cast<int>(cells.t->cols());
  const int d = static_cast<int>(model.q.cols());
  PlaneWaveBlocks blocks{least_squares::EliminationBlocks(n, m, d, d), std::vector<SmallMatrix>(m)};
  SmallVector e(d);
  for (int k = 0; k < m; ++k) {
    if (!(*cells.event_used)[k]) continue;
    const SmallVector u = model.u.row(k).transpose();
    blocks.tangent[k] = TangentBasis(u);
    for (int i = 0; i < n; ++i) {
      if (!cells.Active(i, k)) continue;
      const double r = (*cells.t)(i, k) - model.o(k) - model.q.row(i).dot(u);
      e(0) = 1.0;
      e.tail(d - 1) = blocks.tangent[k].transpose() * model.q.row(i).transpose();
      blocks.equations.AddCell(i, k, u, e, r);
    }
  }
  return blocks;
}

PlaneWaveModel ApplyPlaneWaveStep(const PlaneWaveBlocks& blocks, const PlaneWaveModel& model,
                                  const Eigen::MatrixXd& dq, const Eigen::MatrixXd& de) {
  PlaneWaveModel next = model;
  const int d = static_cast<int>(model.q.cols());
  next.q += dq;
  for (int k = 0; k < model.u.rows(); ++k) {
    if (blocks.equations.event_empty(k)) continue;
    next.o(k) += de(k, 0);
    const SmallVector moved =
        model.u.row(k).transpose() + blocks.tangent[k] * de.row(k).tail(d - 1).transpose();
    next.u.row(k) = moved.normalized().transpose();
  }
  return next;
}

// The gauge: a shift of every q_i that the offsets absorb.
void CentreSensors(const ActiveCells& cells, PlaneWaveModel& model) {
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(model.q.cols());
  int used = 0;
  for (int i = 0; i < model.q.rows(); ++i) {
    if ((*cells.sensor_used)[i]) mean += model.q.row(i), ++used;
  }
  if (used == 0) return;
  mean /= used;
  for (int i = 0; i < model.q.rows(); ++i) {
    if ((*cells.sensor_used)[i]) model.q.row(i) -= mean;
  }
  for (int k = 0; k < model.u.rows(); ++k) model.o(k) += mean.dot(model.u.row(k));
}

}  // namespace

std::vector<double> PositionUncertainties(const ActiveCells& cells, const PlaneWaveModel& model,
                                          double sigma) {
  // the gauge: d shifts and d (d - 1) / 2 rotations leave the cost unchanged
  const int d = static_cast<int>(model.q.cols());
  return least_squares::PositionUncertainties(BuildPlaneWaveBlocks(cells, model).equations,
                                              d * (d + 1) / 2, sigma);
}

double RefinePlaneWaves(const ActiveCells& cells, PlaneWaveModel& model) {
  for (int k = 0; k < model.u.rows(); ++k) {
    const double norm = model.u.row(k).norm();
    if (norm > 0.0) model.u.row(k) /= norm;
  }
  CentreSensors(cells, model);
  least_squares::LevenbergMarquardt(
      model, [&](const PlaneWaveModel& at) { return BuildPlaneWaveBlocks(cells, at); },
      ApplyPlaneWaveStep, [&](const PlaneWaveModel& at) { return PlaneWaveCost(cells, at); });
  CentreSensors(cells, model);
  return PlaneWaveCost(cells, model);
}

}  // namespace bodyschema::far_field
