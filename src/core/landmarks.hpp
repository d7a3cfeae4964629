// Landmark MDS's second half, shared by the dense mapper (mds.cpp) and the
// sparse SMACOF start (sparse_smacof.cpp), which measures the distances to its
// landmarks along the known pairs. Internal.
#ifndef BODYSCHEMA_SRC_CORE_LANDMARKS_HPP_
#define BODYSCHEMA_SRC_CORE_LANDMARKS_HPP_

#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema::internal {

// Classical MDS of the m landmarks' dissimilarities `landmark_d` (m x m),
// then every one of n sensors placed by distance-based triangulation from
// `to_landmarks` (n x m: its dissimilarity to each landmark), the result
// centred. Both inputs already scaled by 2^shift (NormalisingShift); the
// positions come back scaled by 2^-shift.
MappingResult TriangulateFromLandmarks(const Matrix& landmark_d, const Matrix& to_landmarks,
                                       int dim, int shift);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_LANDMARKS_HPP_
