// How far an estimated configuration is from the truth, up to the gauge MDS
// cannot know (translation, rotation, reflection, scale).
#ifndef BODYSCHEMA_ERROR_MEASURES_HPP_
#define BODYSCHEMA_ERROR_MEASURES_HPP_

#include <cstdint>
#include <vector>

#include "bodyschema/matrix.hpp"

namespace bodyschema {

// Relative error e_r of eq. (8), mirror-resolved. `truth` and `estimate` are
// n x d with the same d (1, 2 or 3) and n >= 2.
//
// Both configurations are centred on their centroids, divided by the norm of
// their reference sensor and rotated so that it lies on +x; in 3D they are
// then rotated about x so that the second reference sensor lies in the x-y
// plane with y >= 0. e_r = (1/n) sum_i ||x_i' - x_hat_i'||, the smaller of the
// values for the estimate and its mirror image.
//
// The reference sensor is sensor 1 (row 0) as in the paper; if the truth has
// it at the centroid, the first row that is not is used (and likewise for the
// second reference in 3D: the first row not collinear with the first). An
// estimate collapsed onto its centroid counts as all points at the origin, so
// e_r = mean ||x_i'||. Never NaN.
double RelativeError(const Matrix& truth, const Matrix& estimate);

// The estimate moved onto the truth by the best similarity transform.
struct ProcrustesAlignment {
  double error = 0.0;  // RMS distance, truth scaled to unit RMS radius
  Matrix aligned;      // the estimate in the truth's frame and scale (n x d)
};

// Procrustes error: truth centred and scaled to unit RMS radius about its
// centroid; the estimate translated, rotated (reflection allowed) and scaled
// to fit it best in least squares; the error is the RMS distance that remains.
// 0 for a perfect estimate, 1 for an estimate collapsed onto a point.
// `aligned` is returned in the truth's original frame and units.
ProcrustesAlignment AlignProcrustes(const Matrix& truth, const Matrix& estimate);
double ProcrustesError(const Matrix& truth, const Matrix& estimate);

// Reduces an n x k configuration to its best-fitting n x dim one (principal
// axes about the centroid), or pads it with zero columns when k < dim. Used
// when a truth file has z but the estimate is 2D (a flat ring of sensors).
// If the coordinates beyond `dim` are constant they are simply dropped, so
// the configuration keeps its frame.
Matrix ProjectToDimension(const Matrix& points, int dim);

// The factor that makes sensors `a` and `b` of `positions` (n x d, rows) lie
// `distance` apart: distance / ||p_a - p_b||. A schema is known up to a
// similarity; one known distance fixes its scale (in the distance's unit).
// Throws std::invalid_argument if a or b is out of range, a == b, the
// distance is not finite and > 0, or the two sensors coincide in `positions`.
double KnownDistanceScale(const Matrix& positions, int a, int b, double distance);

// A truth ready to compare with estimates of dimension `dim`: reduced (or
// padded) by ProjectToDimension. Throws std::invalid_argument("all sensors
// at the same position") when no sensor differs from the first, since no
// error is defined against such a truth.
Matrix TruthForEstimate(const Matrix& truth, int dim);

// Both errors over the sensors not listed in `excluded` (for example those
// that never got a measurement and sit at the origin by convention). `truth`
// and `estimate` are n x d with the same d. `valid` is false, and the numbers
// 0, when fewer than three sensors remain (any two align exactly: their
// errors would be 0 whatever the estimate) or their true positions coincide.
struct SchemaErrors {
  bool valid = false;
  double relative = 0.0;    // e_r, eq. (8)
  double procrustes = 0.0;  // Procrustes error
  int sensors_used = 0;
  // the sensor whose true position fixes eq. (8)'s frame (a row of the
  // truth), and its distance from the centroid over the truth's RMS radius:
  // near 0, an error in that sensor turns the whole frame and inflates e_r
  int frame_sensor = 0;
  double frame_sensor_radius = 0.0;
};
SchemaErrors EvaluateSchema(const Matrix& truth, const Matrix& estimate,
                            const std::vector<int>& excluded);

// Both errors at one step of a run (samples seen, or control steps): a
// point of an error curve. `errors` is not valid before the first update.
struct ErrorAtStep {
  int64_t step = 0;
  SchemaErrors errors;
};

}  // namespace bodyschema

#endif  // BODYSCHEMA_ERROR_MEASURES_HPP_
