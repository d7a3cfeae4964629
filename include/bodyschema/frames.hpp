// The frame sensor positions are expressed in. An estimate comes in a frame
// of its own (origin at the centroid, principal axes, up to a rotation and a
// mirror image of the body); these move it into one a robot's tools can use:
// anchored on named sensors, or aligned to reference positions (a truth, a
// CAD file). Positions: one row per sensor, 1 to 3 columns, any unit.
#ifndef BODYSCHEMA_FRAMES_HPP_
#define BODYSCHEMA_FRAMES_HPP_

#include <vector>

#include "bodyschema/matrix.hpp"

namespace bodyschema {

// Sensor rows that fix an anchored frame. -1: not given.
struct FrameAnchors {
  int origin = -1;  // at (0, 0, 0)
  int axis = -1;    // on the +x axis
  int plane = -1;   // 2D and 3D: in the xy plane at y > 0 (required in 3D)
  int up = -1;      // 3D only: at z > 0, which fixes the mirror image
};

// `positions` moved rigidly so that the anchors sit as FrameAnchors says; the
// units are kept. In 1D, x points from origin to axis. In 2D without `plane`,
// y is x turned by +90 degrees (the mirror image stays the estimate's); with
// it, the plane sensor has y > 0 (a mirror if needed). In 3D, z = x cross y
// (right-handed); with `up`, the layout is mirrored through the xy plane if
// `up` would have z < 0, else the mirror image stays the estimate's. Throws
// std::invalid_argument when an anchor is out of range, repeated, given where
// it has no meaning, or the anchors do not fix the axes (axis at the origin,
// plane on the x axis, up in the xy plane: within 1e-9 of the layout's RMS
// radius).
Matrix AnchorPositions(const Matrix& positions, const FrameAnchors& anchors);

struct FrameAlignment {
  Matrix positions;           // every row of the input, moved (and scaled) onto the reference
  double scale = 1.0;         // the fitted scale; 1 when not fitted
  bool mirrored = false;      // the fit needed a mirror image
  double rms_residual = 0.0;  // RMS distance to the reference over `rows`, the reference's units
};

// The rigid motion (rotation, mirror image allowed, translation), or with
// `fit_scale` the similarity, that brings positions' `rows` closest in least
// squares to the same rows of `reference`, applied to every row. `reference`
// has the positions' rows and as many columns or more: a 2D estimate of a
// flat array is placed in a 3D frame (its positions padded with zeros), and
// the result has the reference's columns. Throws std::invalid_argument for
// other shapes, a row out of range or repeated, fewer than dim + 1 rows,
// reference rows that do not span the positions' dimensions (on a line for
// a 2D estimate, in a plane for a 3D one: the motion is not unique; their
// smallest spread under 1e-6 of their largest) or, with `fit_scale`,
// positions' rows that coincide.
FrameAlignment AlignToReference(const Matrix& positions, const Matrix& reference,
                                const std::vector<int>& rows, bool fit_scale);

}  // namespace bodyschema

#endif  // BODYSCHEMA_FRAMES_HPP_
