// The top eigenpairs of classical MDS's B for many sensors: block subspace
// iteration with Rayleigh-Ritz, one n x n x (k + guard) product per
// iteration instead of a full eigendecomposition (O(n^3)). Internal to mds.cpp
// and its tests.
#ifndef BODYSCHEMA_SRC_CORE_TOP_EIGENPAIRS_HPP_
#define BODYSCHEMA_SRC_CORE_TOP_EIGENPAIRS_HPP_

#include <Eigen/Dense>

namespace bodyschema::internal {

// Sensors from which ClassicalMds uses TopEigenpairs (below, the full
// solver: the paper's sizes keep their bits).
inline constexpr int kTopEigenpairsFrom = 128;
// Extra vectors in the block: they speed convergence and guard against a
// negative eigenvalue of large magnitude hiding a positive one.
inline constexpr int kTopEigenpairsGuard = 6;
inline constexpr int kTopEigenpairsIterations = 300;
// A Ritz pair is converged when ||B x - theta x|| <= this x n max|B_ij|.
inline constexpr double kTopEigenpairsTolerance = 1e-13;

// The k largest eigenvalues of the symmetric `b` (largest first) and their
// unit eigenvectors. Returns false, and ClassicalMds falls back to the full
// solver, when it does not converge or cannot vouch that no eigenvalue
// outside its block is larger.
bool TopEigenpairs(const Eigen::MatrixXd& b, int k, Eigen::VectorXd* values,
                   Eigen::MatrixXd* vectors);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_TOP_EIGENPAIRS_HPP_
