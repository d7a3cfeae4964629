// Which model an arrival-time table follows (`--model auto`): both metric
// models are fitted, the one the data favour is kept if its residual looks
// like timing noise, and otherwise neither is (the pairwise statistics,
// which need no model). docs/method.md, "Choosing the model".
#ifndef BODYSCHEMA_ARRIVAL_MODEL_CHOICE_HPP_
#define BODYSCHEMA_ARRIVAL_MODEL_CHOICE_HPP_

#include <string>

#include "bodyschema/enum_table.hpp"
#include "bodyschema/far_field.hpp"
#include "bodyschema/matrix.hpp"
#include "bodyschema/point_source.hpp"

namespace bodyschema {

enum class ArrivalModelKind {
  kPairwise,     // neither model: each pair's statistic of |t_j - t_i|, up to scale
  kFarField,     // plane waves (far_field.hpp)
  kPointSource,  // sources at unknown places and times (point_source.hpp)
};
inline constexpr EnumName<ArrivalModelKind> kArrivalModelKindNames[] = {
    {ArrivalModelKind::kPairwise, "pairwise"},
    {ArrivalModelKind::kFarField, "far-field"},
    {ArrivalModelKind::kPointSource, "point-source"}};

// How well one model's fit explains the table. The residuals are each
// observed cell's arrival time less the fit's travel time and less its
// event's median of those differences, over the events the fit used.
struct ArrivalModelScore {
  bool fitted = false;  // false: the fit refused the table (see the result's message)
  // the residuals' robust sigma (1.4826 x median |r|) over the arrival
  // times' own (each less its event's median): 0 a perfect fit, 1 none
  double residual_share = 0.0;
  // the correlation of each sensor's residuals with its nearest fitted
  // neighbour's in the same events (cells within 4 robust sigmas): near 0
  // or below for timing noise, large where the misfit is smooth over the array
  double neighbour_correlation = 0.0;
  // each event's residuals (the same cells) regressed on its
  // sensors' fitted positions, the F statistic pooled over the events: near
  // 1 or below for timing noise, large where residuals lean along the array
  // (a speed that changes from event to event, which neither model has)
  double position_trend = 0.0;
  // N ln(sigma^2) + k ln N over the observed cells of the events both fits
  // used (N cells, k the events' parameters): the lower is favoured
  double criterion = 0.0;
};

struct ArrivalModelChoice {
  ArrivalModelKind model = ArrivalModelKind::kPairwise;
  std::string reason;  // one clause for the summary: why this model
  ArrivalModelScore far_field, point_source;
  FarFieldResult far_field_fit;        // kept to use when chosen
  PointSourceResult point_source_fit;  // not run for dim 1 (status kNotEnoughData)
};

// Thresholds of the choice: a fit is kept if its residual share is at most
// kAnyResidualShare, or at most kNoiseResidualShare with a residual that
// looks like noise: neighbour correlation at most kNoiseCorrelation and
// position trend at most kNoiseTrend (docs/method.md gives the measured
// ranges behind them).
inline constexpr double kAnyResidualShare = 0.1;
inline constexpr double kNoiseResidualShare = 0.5;
inline constexpr double kNoiseCorrelation = 0.3;
inline constexpr double kNoiseTrend = 2.0;

// `arrival_times`: sensors x events, NaN where a sensor did not hear an
// event, as FitFarField takes it; dim 1 to 3 (point sources need 2 or 3);
// speed > 0 in distance per time unit. std::invalid_argument for a bad dim
// or speed.
ArrivalModelChoice ChooseArrivalModel(const Matrix& arrival_times, int dim, double speed);

}  // namespace bodyschema

#endif  // BODYSCHEMA_ARRIVAL_MODEL_CHOICE_HPP_
