// Metric geometry from plane-wave events (`--model far-field`).
//
// Model: sensor i at p_i hears event k, a plane wave travelling along the
// unit vector u_k at speed c, at t_ik = o_k + p_i . u_k / c (o_k the event's
// unknown time). The centred arrival-time matrix (sensors x events) has rank
// dim; it is factorised with missing cells, cells that do not fit are
// rejected, and |u_k| = 1 fixes the factorisation's linear ambiguity up to a
// rotation (docs/method.md, "Far-field events").
#ifndef BODYSCHEMA_FAR_FIELD_HPP_
#define BODYSCHEMA_FAR_FIELD_HPP_

#include <cstdint>
#include <string>
#include <vector>

#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

struct FarFieldOptions {
  int dim = 3;         // 2: a planar array with events in its plane
  double speed = 1.0;  // c, distance per arrival-time unit: positions in c x time units
  // a cell whose residual exceeds this many robust standard deviations
  // (1.4826 x the median absolute residual) is rejected as wild
  double outlier_sigmas = 6.0;
};

struct FarFieldResult {
  MappingStatus status = MappingStatus::kOk;
  std::string message;           // one sentence when status != kOk
  Matrix positions;              // sensors x dim, centred; units of speed x time
  Matrix directions;             // events x dim, unit propagation directions (0 if unused)
  std::vector<uint8_t> event_used;  // 1 for an event seen by at least dim + 1 sensors
  int64_t cells_observed = 0;    // non-missing cells
  int64_t cells_rejected = 0;    // of which rejected as wild
  double residual_rms = 0.0;     // of the cells kept, in time units
  // the fit's own expected RMS position error for timing noise of
  // residual_rms (the Cramer-Rao bound at the fit), in speed x time units
  double position_uncertainty = 0.0;
  std::vector<int> unmeasured_sensors;  // in fewer than dim + 1 usable events: at the origin
};

// `arrival_times`: sensors x events, NaN where a sensor did not see an event.
// Needs at least dim + 2 sensors and dim (dim + 1) / 2 + 1 usable events;
// fewer, directions that do not span dim dimensions, or a failed solve give
// status != kOk with a message. std::invalid_argument for a bad dim or speed.
FarFieldResult FitFarField(const Matrix& arrival_times, const FarFieldOptions& options);

}  // namespace bodyschema

#endif  // BODYSCHEMA_FAR_FIELD_HPP_
