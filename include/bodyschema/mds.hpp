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
// all are placed at the origin and listed in `unmeasured_sensors`; the other
// unknown entries are filled with the mean of all known off-diagonal entries
// before MDS runs on the remaining sensors. Fewer than two such sensors give
// status kNotEnoughData.
MappingResult ClassicalMdsWithGaps(const Dissimilarities& dissimilarities, int dim);

// Landmark MDS (de Silva and Tenenbaum 2004): classical MDS of `landmarks`
// sensors chosen farthest-first (the first: the sensor with the largest sum of
// dissimilarities; ties to the lower index), then every sensor placed by
// distance-based triangulation from its squared dissimilarities to them,
// x = -1/2 L# (d^2 - mean landmark d^2), L# the pseudo-inverse transpose of
// the landmarks' positions; the result centred on the origin. O(n m + m^3)
// instead of O(n^3); exact for Euclidean D of rank <= dim. With at most
// `landmarks` sensors it is ClassicalMds. Same contract as ClassicalMds.
MappingResult LandmarkMds(const Matrix& dissimilarity, int dim, int landmarks);
inline constexpr int kDefaultLandmarks = 64;
// With the unknown pairs and unmeasured sensors of ClassicalMdsWithGaps.
MappingResult LandmarkMdsWithGaps(const Dissimilarities& dissimilarities, int dim, int landmarks);

}  // namespace bodyschema

#endif  // BODYSCHEMA_MDS_HPP_
