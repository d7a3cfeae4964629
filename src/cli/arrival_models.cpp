// The metric arrival-time models through the command line (arrival_models.hpp).
#include "cli/arrival_models.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <ostream>
#include <sstream>

#include "bodyschema/arrival_model_choice.hpp"
#include "bodyschema/error.hpp"
#include "bodyschema/far_field.hpp"
#include "bodyschema/format.hpp"
#include "bodyschema/point_source.hpp"

namespace bodyschema::cli {

namespace {

// "model: NAME, dim D, speed C; events used U of M; cells rejected as wild R
// of O; residual rms ...; expected position error ..."
template <typename Fit>
std::string ModelLine(const char* name, const ArrivalPlan& plan, const Fit& fit) {
  const int used = static_cast<int>(std::count(fit.event_used.begin(), fit.event_used.end(), 1));
  std::ostringstream line;
  line << "model: " << name << ", dim " << plan.dim << ", speed " << FormatNumber(plan.speed)
       << "; events used " << used << " of " << fit.event_used.size() << "; cells rejected as wild "
       << fit.cells_rejected << " of " << fit.cells_observed << "; residual rms "
       << FormatNumber(fit.residual_rms, 3) << " (time units); expected position error "
       << FormatNumber(fit.position_uncertainty, 3) << " (speed x time units)";
  return line.str();
}

ArrivalOutcome FarFieldOutcome(const FarFieldResult& fit, const ArrivalPlan& plan) {
  ArrivalOutcome outcome;
  outcome.model = ArrivalModel::kFarField;
  outcome.positions = fit.positions;
  outcome.unmeasured = fit.unmeasured_sensors;
  outcome.method = ModelLine("far-field", plan, fit);
  outcome.position_uncertainty = fit.position_uncertainty;
  return outcome;
}

ArrivalOutcome PointSourceOutcome(const PointSourceResult& fit,
                                  const std::vector<std::string>& events, const ArrivalPlan& plan) {
  ArrivalOutcome outcome;
  outcome.model = ArrivalModel::kPointSource;
  outcome.positions = fit.positions;
  outcome.unmeasured = fit.unmeasured_sensors;
  const int far = static_cast<int>(std::count(fit.source_far.begin(), fit.source_far.end(), 1));
  outcome.method = ModelLine("point-source", plan, fit) + "; sources too far to place " +
                   std::to_string(far) + " (plane waves: their directions only)";
  outcome.position_uncertainty = fit.position_uncertainty;
  outcome.sources = {events,         fit.sources,   fit.source_directions, fit.emission_times,
                     fit.source_far, fit.event_used};
  return outcome;
}

// --model auto: both fits, and the one the table follows (or neither).
ArrivalOutcome ChosenOutcome(const Matrix& arrival_times, const std::vector<std::string>& events,
                             const ArrivalPlan& plan) {
  const ArrivalModelChoice choice = ChooseArrivalModel(arrival_times, plan.dim, plan.speed);
  ArrivalOutcome outcome;
  if (choice.model == ArrivalModelKind::kFarField) {
    outcome = FarFieldOutcome(choice.far_field_fit, plan);
  } else if (choice.model == ArrivalModelKind::kPointSource) {
    outcome = PointSourceOutcome(choice.point_source_fit, events, plan);
  }
  outcome.choice = choice.reason;
  return outcome;
}

}  // namespace

ArrivalOutcome FitArrivalModel(const Matrix& arrival_times, const std::vector<std::string>& events,
                               const ArrivalPlan& plan, const std::string& input) {
  if (plan.model == ArrivalModel::kAuto) return ChosenOutcome(arrival_times, events, plan);
  if (plan.model == ArrivalModel::kFarField) {
    FarFieldOptions options;
    options.dim = plan.dim;
    options.speed = plan.speed;
    const FarFieldResult fit = FitFarField(arrival_times, options);
    if (fit.status != MappingStatus::kOk) throw InputError(input, 0, 0, fit.message);
    return FarFieldOutcome(fit, plan);
  }
  PointSourceOptions options;
  options.dim = plan.dim;
  options.speed = plan.speed;
  const PointSourceResult fit = FitPointSources(arrival_times, options);
  if (fit.status != MappingStatus::kOk) throw InputError(input, 0, 0, fit.message);
  return PointSourceOutcome(fit, events, plan);
}

void PrintSpeedAgainstDistance(std::ostream& summary, const ArrivalPlan& plan,
                               const ArrivalOutcome& outcome, double scale,
                               const KnownDistance& known, const std::vector<std::string>& names,
                               const std::string& input) {
  if (outcome.model == ArrivalModel::kPairwise || !plan.speed_given) return;
  const double implied = plan.speed * scale;
  const double fitted = known.distance / scale;  // the pair's distance before the scale
  const double departure = std::abs(scale - 1.0) * fitted;
  if (std::abs(scale - 1.0) > 0.05 &&
      departure > 3.0 * std::sqrt(2.0) * outcome.position_uncertainty) {
    std::cerr << "warning: " << input << ": --speed " << FormatNumber(plan.speed)
              << " contradicts --known-distance: the fit puts " << names[known.a] << " and "
              << names[known.b] << " " << FormatNumber(fitted, 4)
              << " apart, which makes the wave speed " << FormatNumber(implied, 4)
              << "; check the speed and its unit, or the distance\n";
  }
  summary << "speed from the known distance: " << FormatNumber(implied, 6) << " (--speed "
          << FormatNumber(plan.speed) << ")\n";
}

void WriteSourcesCsv(std::ostream& out, const ArrivalSources& sources, double scale) {
  const int dim = sources.places.cols;
  const char* axes[] = {"x", "y", "z"};
  out << "event";
  for (int c = 0; c < dim; ++c) out << ',' << axes[c];
  for (int c = 0; c < dim; ++c) out << ",direction_" << axes[c];
  out << ",emission_time,far\n";
  for (size_t k = 0; k < sources.events.size(); ++k) {
    if (!sources.used[k]) continue;
    out << sources.events[k];  // a CSV cell of the input: no comma, no line break
    const int row = static_cast<int>(k);
    for (int c = 0; c < dim; ++c) out << ',' << FormatNumber(scale * sources.places(row, c));
    for (int c = 0; c < dim; ++c) out << ',' << FormatNumber(sources.directions(row, c));
    out << ',' << FormatNumber(sources.emission_times[k]) << ',' << int{sources.far[k]} << '\n';
  }
}

}  // namespace bodyschema::cli
