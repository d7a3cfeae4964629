// The point-source model's least squares, in time units (q_i = p_i / c).
// Event k's source sits at y_k = u_k / rho_k from the origin (u_k a unit
// vector, rho_k >= 0 its inverse range) and reaches the origin at o_k, so
//   t_ik = o_k + f(q_i; u_k, rho_k),  f = (|rho q - u| - 1) / rho,
// which is |q_i - y_k| - |y_k|, and -u_k . q_i (a plane wave) at rho = 0:
// a far source is a point of the model, not a drift to infinity that a fit
// never ends (docs/method.md, "Point-source events").
#ifndef BODYSCHEMA_SRC_CORE_POINT_SOURCE_MODEL_HPP_
#define BODYSCHEMA_SRC_CORE_POINT_SOURCE_MODEL_HPP_

#include <Eigen/Dense>
#include <vector>

#include "eliminated_least_squares.hpp"

namespace bodyschema::point_source {

using least_squares::ActiveCells;
using least_squares::SmallMatrix;
using least_squares::SmallVector;

struct PointSourceModel {
  Eigen::MatrixXd q;    // n x d sensors / c
  Eigen::MatrixXd u;    // m x d unit vectors from the origin towards the sources
  Eigen::VectorXd rho;  // m inverse ranges (1 / time units), >= 0
  Eigen::VectorXd o;    // m times at which each event reaches the origin
};

// f(q; u, rho), stable at every rho >= 0.
double ArrivalDelay(const SmallVector& q, const SmallVector& u, double rho);

// r_ik for every cell (n x m; NaN cells give NaN).
Eigen::MatrixXd PointSourceResiduals(const Eigen::MatrixXd& t, const PointSourceModel& model);

// The weighted sum of squared residuals over the active cells.
double PointSourceCost(const ActiveCells& cells, const PointSourceModel& model);

// Levenberg-Marquardt over every unknown from `model` (to a relative decrease
// of 1e-12 or 200 steps); returns the final cost.
double RefinePointSources(const ActiveCells& cells, PointSourceModel& model);

// Event k's source with the sensors fixed, from the best of three starts (a
// plane wave, the first sensor to hear it, a linear solve), on its cells
// present with their sensor in use; the cells beyond 4 robust sigmas of its
// own residuals are then left out of its location.
void LocateSource(const ActiveCells& cells, int k, PointSourceModel& model);

// Sensor i's place with the events fixed, from the better of two starts
// (where it is, and a linear solve from the sources), on its cells present
// with their event in use, then on those within 4 robust sigmas of that fit:
// a sensor that a joint fit left in another minimum, its cells there
// rejected, is moved to the better one.
void LocateSensor(const ActiveCells& cells, int i, PointSourceModel& model);

// Each cell's derivative rows at `model`: g (d, for q_i) and h (d + 1, for
// o_k, u_k's tangent step and rho_k).
void CellDerivatives(const PointSourceModel& model, int i, int k, SmallVector* g, SmallVector* h);

// Each sensor's RMS position uncertainty (q's units) for timing noise sigma
// (least_squares::PositionUncertainties; the gauge: shifts and rotations).
std::vector<double> PointSourceUncertainties(const ActiveCells& cells,
                                             const PointSourceModel& model, double sigma);

}  // namespace bodyschema::point_source

#endif  // BODYSCHEMA_SRC_CORE_POINT_SOURCE_MODEL_HPP_
