// The far-field model refined by Levenberg-Marquardt over every unknown at
// once: t_ik = o_k + q_i . u_k with |u_k| = 1 (q_i = p_i / c, in time units).
// The event blocks (o_k and u_k's two tangent steps) are eliminated first
// (a Schur complement), so a step costs O(cells d^3 + (n d)^3).
#ifndef BODYSCHEMA_SRC_CORE_FAR_FIELD_REFINEMENT_HPP_
#define BODYSCHEMA_SRC_CORE_FAR_FIELD_REFINEMENT_HPP_

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "eliminated_least_squares.hpp"

namespace bodyschema::far_field {

using least_squares::ActiveCells;
using least_squares::SmallMatrix;
using least_squares::SmallVector;

struct PlaneWaveModel {
  Eigen::MatrixXd q;  // n x d: positions / speed, time units
  Eigen::MatrixXd u;  // m x d: unit propagation directions
  Eigen::VectorXd o;  // m: the events' times
};

// The sum of squared residuals over the active cells.
double PlaneWaveCost(const ActiveCells& cells, const PlaneWaveModel& model);

// Least squares from `model` (directions normalised first) to a relative
// decrease of 1e-12 or 200 steps; returns the final cost. The sensors' mean
// is moved to the origin (the offsets absorb it).
double RefinePlaneWaves(const ActiveCells& cells, PlaneWaveModel& model);

// Each sensor's position uncertainty (RMS, time units: q's) in the
// least-squares fit at `model` for timing noise sigma: sigma sqrt(tr) of its
// block of I^+, I the Fisher information of the sensors with the events'
// unknowns eliminated, its pseudo-inverse leaving out the gauge (shifts and
// rotations); 0 for a sensor out of the fit. Large where the events leave a
// sensor, or an axis of the whole array, undetermined.
std::vector<double> PositionUncertainties(const ActiveCells& cells, const PlaneWaveModel& model,
                                          double sigma);

// An orthonormal basis of the plane normal to the unit vector u (d x d-1).
SmallMatrix TangentBasis(const SmallVector& u);

}  // namespace bodyschema::far_field

#endif  // BODYSCHEMA_SRC_CORE_FAR_FIELD_REFINEMENT_HPP_
