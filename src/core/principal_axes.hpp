// The mappers' last step, shared by weighted SMACOF and cue fusion. Internal.
#ifndef BODYSCHEMA_SRC_CORE_PRINCIPAL_AXES_HPP_
#define BODYSCHEMA_SRC_CORE_PRINCIPAL_AXES_HPP_

#include <Eigen/Dense>
#include <vector>

#include "bodyschema/matrix.hpp"

namespace bodyschema::internal {

// `x` (one row per active sensor) centred, turned onto its principal axes,
// each axis' sign so that its largest-magnitude coordinate is positive (equal
// inputs, equal outputs), into the active sensors' rows of `positions`.
void PlaceOnPrincipalAxes(Eigen::MatrixXd x, const std::vector<int>& active, int dim,
                          Matrix* positions);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_PRINCIPAL_AXES_HPP_
