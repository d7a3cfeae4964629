// `bodyschema estimate FILE --format arrivals`: arrival times of events in,
// sensor positions out.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include "bodyschema/arrivals.hpp"
#include "bodyschema/error_measures.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/output_file.hpp"
#include "cli/arrival_models.hpp"
#include "cli/choices.hpp"
#include "cli/commands.hpp"
#include "cli/estimate_output.hpp"
#include "cli/output_frame.hpp"
#include "cli/outputs.hpp"
#include "cli/progress.hpp"
#include "report/estimate_report.hpp"

namespace bodyschema::cli {

namespace {

// The options of the recording path that mean nothing for events.
void RejectSeriesOptions(const EstimateArgs& args) {
  const EstimatorFlags& f = args.method.flags;
  const std::pair<bool, const char*> series_only[] = {
      {!f.preset.empty(), "--preset"},
      {f.window.has_value(), "--window"},
      {f.max_lag.has_value(), "--max-lag"},
      {f.stride.has_value(), "--stride"},
      {f.rate.has_value(), "--learning-rate"},
      {!f.backend.empty(), "--backend"},
      {f.threads.has_value(), "--threads"},
      {!f.mapper.empty(), "--mapper"},
      {!args.outputs.save_state.empty(), "--save-state"},
      {args.outputs.save_every.has_value(), "--save-every"},
      {!args.method.resume.empty(), "--resume"},
      {!f.method.empty(), "--method"},
      {!args.input.ego_turn_rate.empty(), "--ego-turn-rate"},
      {!args.outputs.parts.empty(), "--parts"},
      {!args.outputs.diagnostics.empty(), "--diagnostics"},
      {args.outputs.verbose, "--verbose"},
      {args.method.num_parts.has_value(), "--num-parts"},
      {!f.follow_changes.empty(), "--follow-changes"},
      {!args.input.time_column.empty(), "--time-column"},
      {args.input.no_time_column, "--no-time-column"},
      {args.input.sample_rate.has_value(), "--sample-rate"}};
  for (const auto& [given, flag] : series_only) {
    if (given) {
      throw UsageError(std::string("option ") + flag +
                       ": only for recordings, not with --format arrivals");
    }
  }
}

// The positions' units for the model used (auto: planned as a model's, set
// again once it has chosen).
PositionsUnits ArrivalUnits(const ArrivalPlan& plan, ArrivalModel used) {
  const bool metric = plan.known_distance || plan.speed_given;
  return {metric                            ? "m"
          : used != ArrivalModel::kPairwise ? "arrival-time units"
                                            : "arrival-time units, up to scale",
          metric};
}

ArrivalPlan PlanArrivals(const EstimateArgs& args) {
  RejectSeriesOptions(args);
  ArrivalPlan plan;
  if (auto model = ParseChoice(kArrivalModelNames, "--model", args.method.model)) {
    plan.model = *model;
  }
  const bool fitted = plan.model != ArrivalModel::kPairwise;
  const std::string model_name = EnumNameOf(kArrivalModelNames, plan.model);
  plan.statistic = RequireChoice(kArrivalStatisticNames, "--statistic", args.method.statistic);
  // with auto, the statistic is the pairwise path's if neither model fits
  if (fitted && plan.model != ArrivalModel::kAuto && args.method.statistic != "auto") {
    throw UsageError("option --statistic " + args.method.statistic + ": not with --model " +
                     model_name + " (the model uses every event, not a statistic)");
  }
  if (args.method.speed) {
    const std::string flag = "option --speed " + FormatNumber(*args.method.speed) + ": ";
    if (!fitted) {
      throw UsageError(flag +
                       "needs --model far-field, point-source or auto (a pairwise statistic "
                       "has no metric scale; give --known-distance A,B,D instead)");
    }
    if (!(*args.method.speed > 0.0) || !std::isfinite(*args.method.speed)) {
      throw UsageError(flag + "must be a number > 0 (343 for sound in air, in m/s)");
    }
    plan.speed = *args.method.speed;
    plan.speed_given = true;
  }
  if (args.method.flags.dim) {
    if (*args.method.flags.dim < 1 || *args.method.flags.dim > 3) {
      throw UsageError("option --dim " + std::to_string(*args.method.flags.dim) +
                       ": must be 1, 2 or 3");
    }
    plan.dim = *args.method.flags.dim;
  }
  if (plan.model == ArrivalModel::kPointSource && plan.dim < 2) {
    throw UsageError(
        "option --dim 1: --model point-source needs 2 (sources on a patch) or 3 (a room)");
  }
  if (fitted && !args.outputs.history.empty()) {
    throw UsageError("option --history: not with --model " + model_name +
                     " (one fit of all events)");
  }
  if (!args.outputs.sources.empty()) {
    if (plan.model != ArrivalModel::kPointSource) {
      throw UsageError("option --sources " + args.outputs.sources +
                       ": needs --model point-source (only it places the sources)");
    }
    if (args.outputs.frame != "axes") {
      throw UsageError("option --sources " + args.outputs.sources + ": not with --frame " +
                       args.outputs.frame + " (the sources stay in the estimate's frame)");
    }
  }
  plan.known_distance = !args.method.known_distance.empty();
  plan.units = ArrivalUnits(plan, plan.model);
  return plan;
}

// The history CSV of the statistics path: a row every --history-every events.
class EventHistoryWriter {
 public:
  EventHistoryWriter(std::ostream& out, const std::vector<std::string>& names, int dim,
                     const Matrix* truth)
      : out_(out), truth_(truth) {
    WriteHistoryHeader(out_, "event,statistic", truth_ != nullptr, names, dim);
  }
  void Write(const ArrivalSnapshot& s) {
    if (s.status != MappingStatus::kOk) return;  // too early: no row
    out_ << s.events_seen << ',' << ArrivalStatisticName(s.statistic);
    SchemaErrors errors;
    if (truth_) errors = EvaluateSchema(*truth_, s.positions, s.unmeasured_sensors);
    WriteHistoryCells(out_, truth_ ? &errors : nullptr, s.positions);
  }

 private:
  std::ostream& out_;
  const Matrix* truth_;
};

// The largest difference of arrival times within one event, and the largest
// time: a table whose differences are all 0, lost below the times' precision,
// or too large to square has no layout (both models), and says why.
struct ArrivalSpread {
  double largest_difference = 0.0, largest_time = 0.0;
  void Add(const std::vector<double>& times) {
    double low = std::numeric_limits<double>::infinity(), high = -low;
    for (double t : times) {
      if (std::isnan(t)) continue;
      low = std::min(low, t);
      high = std::max(high, t);
    }
    if (!(low <= high)) return;
    largest_difference = std::max(largest_difference, high - low);
    largest_time = std::max({largest_time, std::abs(low), std::abs(high)});
  }
  // Throws InputError naming `input`.
  void Check(const std::string& input) const {
    // 64 steps of a double's precision (2^-52 of the time) at the largest
    // time: fewer could not give two digits (Unix times in seconds still
    // resolve differences of 24 us)
    constexpr double kPrecision = 64.0 / (1ull << 52);
    constexpr double kLargest = 1e100;  // squares and their sums stay far from overflow
    if (largest_difference == 0.0) {
      throw InputError(input, 0, 0,
                       "every event reached all its sensors at the same time (every difference "
                       "of arrival times is 0): there is no layout to find");
    }
    if (largest_difference <= kPrecision * largest_time) {
      throw InputError(input, 0, 0,
                       "the arrival times differ by at most " + FormatNumber(largest_difference) +
                           ", below the precision of times as large as " +
                           FormatNumber(largest_time) +
                           ": subtract a common offset (the first event's time) from every cell");
    }
    if (largest_difference > kLargest) {
      throw InputError(input, 0, 0,
                       "the arrival times differ by up to " + FormatNumber(largest_difference) +
                           ", too large to compute with: give them in a larger unit");
    }
  }
};

// What the events' pass counted and kept.
struct ArrivalTally {
  std::vector<double> all_times;    // the models': event-major, n per event
  std::vector<std::string> labels;  // the models': each kept event's label
  std::vector<int64_t> sensor_events;
  int64_t events = 0, skipped = 0;
  ArrivalSpread spread;
};

// Every event into the pairwise estimator (or kept for the far-field fit),
// then the checks of what they held.
ArrivalTally ReadEvents(ArrivalReader& reader, ArrivalEstimator* estimator,
                        EventHistoryWriter* history, int history_every) {
  const int n = reader.num_sensors();
  const std::vector<std::string>& names = reader.sensor_names();
  ArrivalTally tally;
  tally.sensor_events.assign(n, 0);
  Progress progress("estimate: events", 0);
  std::vector<double> times;
  std::string label;
  while (reader.Next(&times, &label)) {
    ++tally.events;
    int seen = 0;
    for (int s = 0; s < n; ++s) {
      if (!std::isnan(times[s])) ++tally.sensor_events[s], ++seen;
    }
    if (seen < 2) ++tally.skipped;
    if (seen >= 2) tally.spread.Add(times);
    if (estimator) {
      estimator->AddEvent(times);  // counts a skipped event too
    } else if (seen >= 2) {
      tally.all_times.insert(tally.all_times.end(), times.begin(), times.end());
      tally.labels.push_back(label);
    }
    if (history && tally.events % history_every == 0) history->Write(estimator->TakeSnapshot());
    if (tally.events % 1024 == 0) progress.Update(tally.events);
  }
  progress.Finish();
  const std::string& input = reader.name();
  for (int s = 0; s < n; ++s) {
    if (tally.sensor_events[s] == 0) {
      throw InputError(input, reader.header_line(),
                       static_cast<int>(s + 1 + reader.has_event_column()),
                       "sensor '" + names[s] + "' saw no event (its column is empty in every row)");
    }
  }
  if (tally.events == tally.skipped) {
    throw InputError(input, 0, 0, "no event was seen by two or more sensors");
  }
  tally.spread.Check(input);
  return tally;
}

void WarnAboutUnplaced(const std::vector<std::string>& names, const std::vector<int>& unmeasured) {
  for (int s : unmeasured) {
    std::cerr << "warning: sensor '" << names[s]
              << "' shares too few events with the others; it is placed at the centroid and left "
                 "out of the errors\n";
  }
}

ArrivalOutcome PairwiseOutcome(const ArrivalEstimator& estimator, const ArrivalPlan& plan,
                               EventHistoryWriter* history, int64_t events, int history_every,
                               const std::string& input) {
  const ArrivalSnapshot snapshot = estimator.TakeSnapshot();
  if (history && events % history_every != 0) history->Write(snapshot);
  if (snapshot.status != MappingStatus::kOk) {
    throw InputError(input, 0, 0, "after " + std::to_string(events) + " events: " + snapshot.message);
  }
  ArrivalOutcome outcome;
  outcome.positions = snapshot.positions;
  outcome.unmeasured = snapshot.unmeasured_sensors;
  outcome.dissimilarities = snapshot.dissimilarities.values;
  std::ostringstream method;
  method << "statistic: " << ArrivalStatisticName(snapshot.statistic);
  if (plan.statistic == ArrivalStatistic::kAuto) {
    method << " (auto: stress " << FormatNumber(snapshot.mean_stress, 3) << " for mean, "
           << FormatNumber(snapshot.upper_stress, 3) << " for upper; the lower wins)";
  }
  outcome.method = method.str();
  return outcome;
}

ArrivalOutcome ModelOutcome(ArrivalTally* tally, int n, const ArrivalPlan& plan,
                            const std::string& input) {
  const int m = static_cast<int>(tally->all_times.size() / n);
  Matrix matrix(n, m);
  for (int k = 0; k < m; ++k) {
    for (int s = 0; s < n; ++s) matrix(s, k) = tally->all_times[static_cast<size_t>(k) * n + s];
  }
  std::vector<double>().swap(tally->all_times);  // the fit's copies are enough
  ArrivalOutcome outcome = FitArrivalModel(matrix, tally->labels, plan, input);
  if (outcome.model != ArrivalModel::kPairwise) return outcome;
  // --model auto found that neither model fits: the pairwise statistics, as
  // without a model (an event seen by fewer than two sensors adds nothing but its count)
  if (plan.speed_given && !plan.known_distance) {
    throw InputError(input, 0, 0,
                     "--model auto: " + outcome.choice +
                         "; the pairwise statistics it falls back to have no metric scale, so "
                         "--speed cannot give metres: give --known-distance A,B,D instead");
  }
  ArrivalEstimator estimator(n, plan.dim, plan.statistic);
  std::vector<double> times(n, std::numeric_limits<double>::quiet_NaN());
  for (int64_t k = 0; k < tally->skipped; ++k) estimator.AddEvent(times);
  for (int k = 0; k < m; ++k) {
    for (int s = 0; s < n; ++s) times[s] = matrix(s, k);
    estimator.AddEvent(times);
  }
  std::string choice = std::move(outcome.choice);
  outcome = PairwiseOutcome(estimator, plan, nullptr, tally->events, 1, input);
  outcome.choice = std::move(choice);
  return outcome;
}

void WriteArrivalPictures(const std::string& command, const std::vector<std::string>& names,
                          const ArrivalOutcome& outcome, const ArrivalPlan& plan,
                          const Matrix* truth, const SchemaErrors& errors, const std::string& input,
                          const std::string& summary, EstimateOutputs& outputs) {
  if (!outputs.plot && !outputs.report) return;
  report::EstimateReportData data;
  data.recording = input;
  data.names = names;
  data.positions = outcome.positions;
  if (truth) {
    data.truth = *truth;
    data.errors = errors;
  }
  data.unmeasured = outcome.unmeasured;
  data.position_units = plan.units.name;
  data.dissimilarities = outcome.dissimilarities;
  data.dissimilarity_title = "pairwise |t_j - t_i| statistic, time units";
  data.dissimilarity_unit = "time units";
  data.dissimilarity_caption =
      "The dissimilarities MDS got: each pair's fenced statistic of |t_j - t_i| over the "
      "events (docs/method.md, \"Arrival-time events\").";
  data.summary = summary;
  data.command = command;
  WriteEstimatePictures(data, outputs);
}

}  // namespace

int RunEstimateArrivals(const EstimateArgs& args) {
  CheckSharedEstimateFlags(args.outputs, args.method.max_memory);
  ArrivalPlan plan = PlanArrivals(args);
  PositionsUnits units = FramedUnits(args.outputs.frame, plan.units);
  const PositionsFormat output_format = ResolveOutputFormat(args.outputs, units, true);
  CheckOutputs({{"-o", args.outputs.positions},
                {"--history", args.outputs.history},
                {"--plot", args.outputs.plot},
                {"--report", args.outputs.report},
                {"--sources", args.outputs.sources}},
               {{"the input arrival times", args.input.path},
                {"the truth", args.input.truth},
                {"the --frame reference", FrameReferencePath(args.outputs.frame)}});
  // opened first, so that a bad path fails before the work; committed all or none
  EstimateOutputs outputs = OpenEstimateOutputs(args.outputs);
  ArrivalReader reader(args.input.path);
  const std::string& input = reader.name();
  const std::vector<std::string>& names = reader.sensor_names();
  const int n = reader.num_sensors();
  CheckOutputNames(args.outputs, output_format, names, input);
  std::optional<KnownDistance> known_distance;
  if (!args.method.known_distance.empty()) {
    known_distance = ParseKnownDistance(args.method.known_distance, names, "input");
  }
  const Matrix truth = ReadTruth(args.input.truth, names, plan.dim);
  const OutputFrame frame = PlanOutputFrame(args.outputs.frame, args.input.truth, names, plan.dim);
  const bool has_truth = !args.input.truth.empty();
  std::optional<ArrivalEstimator> estimator;
  if (plan.model != ArrivalModel::kFarField && plan.model != ArrivalModel::kPointSource) {
    CheckMemoryNeed(ArrivalEstimator::MemoryBytes(n), n, input, args.method.max_memory);
    if (plan.model == ArrivalModel::kPairwise) estimator.emplace(n, plan.dim, plan.statistic);
  }
  std::optional<EventHistoryWriter> history;
  if (outputs.history) {
    history.emplace(outputs.history->stream(), names, plan.dim, has_truth ? &truth : nullptr);
  }
  EventHistoryWriter* history_writer = history ? &*history : nullptr;
  ArrivalTally tally = ReadEvents(reader, estimator ? &*estimator : nullptr, history_writer,
                                  args.outputs.history_every);
  ArrivalOutcome outcome = estimator
                               ? PairwiseOutcome(*estimator, plan, history_writer, tally.events,
                                                 args.outputs.history_every, input)
                               : ModelOutcome(&tally, n, plan, input);
  plan.units = ArrivalUnits(plan, outcome.model);  // auto: the model it chose
  units = FramedUnits(args.outputs.frame, plan.units);
  double scale = 1.0;
  if (known_distance) {
    scale = ApplyKnownDistance(*known_distance, args.method.known_distance, names,
                               outcome.unmeasured, input, &outcome.positions);
  }
  WarnAboutUnplaced(names, outcome.unmeasured);
  std::ostringstream text;
  text << "arrivals: " << input << " (" << n << " sensors, " << tally.events << " events";
  if (tally.skipped) text << ", " << tally.skipped << " skipped: seen by fewer than two sensors";
  text << ")\n";
  if (!outcome.choice.empty()) text << "model choice: " << outcome.choice << "\n";
  text << outcome.method << "\nunits: " << plan.units.name << "\n";
  SchemaErrors errors;
  if (has_truth) {
    errors = EvaluateSchema(truth, outcome.positions, outcome.unmeasured);
    PrintErrors(text, errors, names);
  }
  if (known_distance) {
    PrintScale(text, *known_distance, names, scale, "unit");
    PrintSpeedAgainstDistance(text, plan, outcome, scale, *known_distance, names, input);
  }
  Matrix framed = outcome.positions;  // the pictures stay in the estimate's frame
  const std::string frame_sentence =
      ApplyOutputFrame(frame, plan.units, outcome.unmeasured, input, &framed, text);
  std::ostream& summary = args.outputs.positions == "-" ? std::cerr : std::cout;
  summary << text.str();
  WriteArrivalPictures(args.outputs.command, names, outcome, plan, has_truth ? &truth : nullptr,
                       errors, input, text.str(), outputs);
  WriteEstimatePositions(args.outputs.parent_frame, output_format, names, framed, units,
                         frame_sentence, outputs);
  if (outputs.sources) WriteSourcesCsv(outputs.sources->stream(), outcome.sources, scale);
  return CommitEstimateOutputs(args.outputs, outputs, summary, "", names, framed);
}

}  // namespace bodyschema::cli
