// `estimate --format arrivals --model ...`: the metric models' fits of a
// whole table of arrival times, their summary lines and the --sources file.
#ifndef BODYSCHEMA_SRC_CLI_ARRIVAL_MODELS_HPP_
#define BODYSCHEMA_SRC_CLI_ARRIVAL_MODELS_HPP_

#include <iosfwd>
#include <string>
#include <vector>

#include "bodyschema/arrivals.hpp"
#include "bodyschema/enum_table.hpp"
#include "bodyschema/matrix.hpp"
#include "bodyschema/positions_formats.hpp"
#include "cli/estimate_output.hpp"

namespace bodyschema::cli {

enum class ArrivalModel {
  kPairwise,     // the pairwise statistics (the default)
  kFarField,     // plane waves
  kPointSource,  // sources at unknown places and times
  kAuto,         // the one of the three the table follows (arrival_model_choice.hpp)
};
inline constexpr EnumName<ArrivalModel> kArrivalModelNames[] = {
    {ArrivalModel::kPairwise, "pairwise"},
    {ArrivalModel::kFarField, "far-field"},
    {ArrivalModel::kPointSource, "point-source"},
    {ArrivalModel::kAuto, "auto"}};

struct ArrivalPlan {
  ArrivalModel model = ArrivalModel::kPairwise;
  ArrivalStatistic statistic = ArrivalStatistic::kAuto;
  int dim = 2;
  double speed = 1.0;
  bool speed_given = false, known_distance = false;  // --speed, --known-distance
  PositionsUnits units;
};

// The point-source model's sources, for --sources.
struct ArrivalSources {
  std::vector<std::string> events;  // the events' labels (the `event` cells or row numbers)
  Matrix places;                    // events x dim; 0 for a far one
  Matrix directions;                // events x dim, unit vectors from the sensors' centroid
  std::vector<double> emission_times;
  std::vector<uint8_t> far, used;
};

struct ArrivalOutcome {
  ArrivalModel model = ArrivalModel::kPairwise;  // the one used (never kAuto)
  std::string choice;  // --model auto's reason (the summary's "model choice:"); else empty
  Matrix positions;
  std::vector<int> unmeasured;
  Matrix dissimilarities;  // n x n; 0 x 0 for the models
  std::string method;      // the summary's line
  double position_uncertainty =
      0.0;                 // the models': expected RMS position error, speed x time units
  ArrivalSources sources;  // the point-source model's
};

// The table (sensors x events, NaN where not seen) fitted by plan.model
// (far-field, point-source or auto); throws InputError naming `input` when
// the model refuses it. With auto, an outcome of model kPairwise has only
// `choice` set: the caller runs the pairwise statistics.
ArrivalOutcome FitArrivalModel(const Matrix& arrival_times, const std::vector<std::string>& events,
                               const ArrivalPlan& plan, const std::string& input);

// With --speed and --known-distance on a model's fit (`scale` the known
// distance's factor): the speed it implies (speed x scale) as a summary
// line, and a warning on stderr naming `input` when that departs from
// --speed by more than 5% and by more than 3 x the pair's expected distance
// error (the fit's position error x sqrt 2): a wrong speed or unit, or a
// wrong distance. Nothing without both.
void PrintSpeedAgainstDistance(std::ostream& summary, const ArrivalPlan& plan,
                               const ArrivalOutcome& outcome, double scale,
                               const KnownDistance& known, const std::vector<std::string>& names,
                               const std::string& input);

// The --sources CSV: event,x,y[,z],direction_x,...,emission_time,far, a row
// per event the model used; places scaled by `scale` (--known-distance).
void WriteSourcesCsv(std::ostream& out, const ArrivalSources& sources, double scale);

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_ARRIVAL_MODELS_HPP_
