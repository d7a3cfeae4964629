// Classical (Torgerson) multidimensional scaling, the paper's mapping
// (docs/method.md, "Incremental Mapping Module").
#ifndef BODYSCHEMA_MDS_HPP_
#define BODYSCHEMA_MDS_HPP_

#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

// Classical MDS of a symmetric n x n dissimilarity matrix D (zero diagonal):
// B = -1/2 J D^2 J, J = I - 11^T / n; the top `dim` eigenpairs of B give
// positions = V * sqrt(max(eigenvalue, 0)), an n x dim matrix centred on the
// origin. Each eigenvector's sign is fixed so that its largest-magnitude
// entry is positive, so equal inputs give equal outputs. Columns beyond the
// rank of B are zero. Requires n >= 1 and dim >= 1 (std::invalid_argument).
// A non-finite D, or an eigen-solver that fails, gives status kFailed with a
// message and zero positions.
MappingResult ClassicalMds(const Matrix& dissimilarity, int dim);

// Classical MDS when some pairs are unknown. Sensors with no known pair at
// all are placed at the origin and listed in `isolated_sensors`; the other
// unknown entries are filled with the mean of all known off-diagonal entries
// before MDS runs on the remaining sensors. Fewer than two such sensors give
// status kNotEnoughData.
MappingResult ClassicalMdsWithGaps(const Dissimilarities& dissimilarities, int dim);

}  // namespace bodyschema

#endif  // BODYSCHEMA_MDS_HPP_
