// Metric geometry from point-source events (`--model point-source`).
//
// Model: event k is emitted at the unknown place x_k at the unknown time o_k
// and spreads at speed c (a touch on a skin, a tap on a shell, a clap in a
// room); sensor i at p_i hears it at t_ik = o_k + |p_i - x_k| / c. Sensors,
// sources and emission times are fitted together: two starts for the sensors
// (the pairwise arrival statistic's layout, the far-field fit's), each source
// located from them, then Levenberg-Marquardt over every unknown with the
// events eliminated, and cells that do not fit rejected; the start that fits
// best is kept (docs/method.md, "Point-source events").
//
// The scale comes from c alone: scaling every place and c by one factor
// gives the same times, so without a known speed the positions are in
// speed x time units (give --known-distance to fix them in metres).
#ifndef BODYSCHEMA_POINT_SOURCE_HPP_
#define BODYSCHEMA_POINT_SOURCE_HPP_

#include <cstdint>
#include <string>
#include <vector>

#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

struct PointSourceOptions {
  int dim = 2;         // 2: a skin patch with its touches on it; 3: a room
  double speed = 1.0;  // c, distance per arrival-time unit: positions in c x time units
  // a cell whose standardised residual exceeds this many robust standard
  // deviations (1.4826 x the median absolute residual) is rejected as wild
  double outlier_sigmas = 6.0;
};

struct PointSourceResult {
  MappingStatus status = MappingStatus::kOk;
  std::string message;  // one sentence when status != kOk
  Matrix positions;     // sensors x dim, centred on the sensors; speed x time units
  // events x dim, the same frame; 0 for an unused event or a far one
  Matrix sources;
  // events x dim, unit vectors from the sensors' centroid towards each source
  Matrix source_directions;
  // 1 for a source beyond 1000 RMS radii of the array: a plane wave to it,
  // its direction known, its place not (its row of `sources` is 0)
  std::vector<uint8_t> source_far;
  // events, time units: when each was emitted; for a far one, when its wave
  // front crossed the sensors' centroid (0 for an unused event)
  std::vector<double> emission_times;
  std::vector<uint8_t> event_used;  // 1 for an event located by at least dim + 2 sensors
  int64_t cells_observed = 0;       // non-missing cells
  int64_t cells_rejected = 0;       // of which rejected as wild
  double residual_rms = 0.0;        // of the cells kept, in time units
  // the fit's own expected RMS position error for timing noise of
  // residual_rms (the Cramer-Rao bound at the fit), in speed x time units
  double position_uncertainty = 0.0;
  std::vector<int> unmeasured_sensors;  // not placed by the events: at the origin
};

// `arrival_times`: sensors x events, NaN where a sensor did not hear an
// event. Needs at least dim + 2 sensors and enough events seen by dim + 2 of
// them; fewer, events that leave the sensors' places open, or a table the
// model does not fit give status != kOk with a message.
// std::invalid_argument for a bad dim or speed.
PointSourceResult FitPointSources(const Matrix& arrival_times, const PointSourceOptions& options);

}  // namespace bodyschema

#endif  // BODYSCHEMA_POINT_SOURCE_HPP_
