// `bodyschema estimate`: a recording in, sensor positions out.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bodyschema/body_parts.hpp"
#include "bodyschema/error_measures.hpp"
#include "bodyschema/estimator.hpp"
#include "bodyschema/evaluation.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/motion_time_scale.hpp"
#include "bodyschema/output_file.hpp"
#include "bodyschema/state_file.hpp"
#include "cli/choices.hpp"
#include "cli/commands.hpp"
#include "cli/estimate_output.hpp"
#include "cli/estimate_summary.hpp"
#include "cli/estimator_flags.hpp"
#include "cli/output_frame.hpp"
#include "cli/outputs.hpp"
#include "cli/progress.hpp"
#include "report/estimate_report.hpp"

namespace bodyschema::cli {
namespace {

// The turn-rate column of --ego-turn-rate: its index among the recording's
// columns (-1 without the option). Needs a time column to integrate over.
int FindEgoColumn(const std::string& name, const RecordingReader& recording,
                  std::optional<double> sample_rate) {
  if (name.empty()) return -1;
  const auto& columns = recording.sensor_names();
  const auto found = std::find(columns.begin(), columns.end(), name);
  if (found == columns.end()) {
    throw UsageError("option --ego-turn-rate " + name + ": " + recording.name() +
                     " has no column '" + name + "'");
  }
  if (!recording.has_time() && !sample_rate) {
    throw UsageError("option --ego-turn-rate " + name + ": " + recording.name() +
                     " has no time column (t or time) to turn the rate into angles; give one, "
                     "or --sample-rate");
  }
  return static_cast<int>(found - columns.begin());
}

// The history CSV: a header, then one row per evaluation.
class HistoryWriter {
 public:
  HistoryWriter(std::ostream& out, const std::vector<std::string>& names, int dim, bool with_errors)
      : out_(out), with_errors_(with_errors) {
    WriteHistoryHeader(out_, "step,update", with_errors_, names, dim);
  }
  void Write(const Evaluation& e) {
    ThrowIfMappingFailed(e.snapshot);
    out_ << e.snapshot.samples_seen << ',' << e.snapshot.updates;
    WriteHistoryCells(out_, with_errors_ ? &e.errors : nullptr, e.snapshot.positions);
  }

 private:
  std::ostream& out_;
  bool with_errors_;
};

// The flags a series estimate refuses before it reads anything.
void CheckSeriesFlags(const EstimateArgs& args) {
  for (const auto& [given, flag] : {std::pair{!args.method.model.empty(), "--model"},
                                    std::pair{args.method.speed.has_value(), "--speed"},
                                    std::pair{args.method.statistic != "auto", "--statistic"},
                                    std::pair{!args.outputs.sources.empty(), "--sources"}}) {
    if (given) throw UsageError(std::string("option ") + flag + ": only with --format arrivals");
  }
  CheckSharedEstimateFlags(args.outputs, args.method.max_memory);
  if (!args.input.time_column.empty() && args.input.no_time_column) {
    throw UsageError("option --no-time-column: not with --time-column " + args.input.time_column);
  }
  const std::optional<double> rate = args.input.sample_rate;
  if (rate && !(*rate > 0.0 && std::isfinite(*rate))) {
    throw UsageError("option --sample-rate " + FormatNumber(*rate) + ": must be a number > 0 (Hz)");
  }
  if (args.outputs.save_every && *args.outputs.save_every < 1) {
    throw UsageError("option --save-every " + std::to_string(*args.outputs.save_every) +
                     ": must be >= 1");
  }
  if (args.outputs.save_every && args.outputs.save_state.empty()) {
    throw UsageError("option --save-every needs --save-state FILE");
  }
}

// No output may be an input, and none but --save-state the resumed state.
void CheckOutputPaths(const EstimateArgs& args) {
  CheckOutputs({{"-o", args.outputs.positions},
                {"--history", args.outputs.history},
                {"--save-state", args.outputs.save_state},
                {"--plot", args.outputs.plot},
                {"--report", args.outputs.report},
                {"--parts", args.outputs.parts},
                {"--diagnostics", args.outputs.diagnostics}},
               {{"the input recording", args.input.path},
                {"the truth", args.input.truth},
                {"the --frame reference", FrameReferencePath(args.outputs.frame)}});
  // the resumed state may be saved over (that is how a run goes on), nothing else may
  CheckOutputs({{"-o", args.outputs.positions},
                {"--history", args.outputs.history},
                {"--plot", args.outputs.plot},
                {"--report", args.outputs.report},
                {"--parts", args.outputs.parts},
                {"--diagnostics", args.outputs.diagnostics}},
               {{"the resumed state (--resume)", args.method.resume}});
}

// One estimate of a recording, in three steps that each use what the one
// before settled: Plan (flags, outputs opened, the resumed state), Feed (the
// recording, row by row) and Finish (the snapshot, the summary, every
// output written, then committed all or none).
class SeriesEstimate {
 public:
  explicit SeriesEstimate(const EstimateArgs& args) : args_(args) {}
  void Plan();
  void Feed();
  int Finish();

 private:
  void OpenRecording();
  void CreateEstimator();
  void StartHistory();
  Matrix PartPositions(const Snapshot& snapshot, double scale, std::ostream& summary,
                       std::vector<std::string>* part_labels);
  void WritePictures(const Snapshot& snapshot, const std::string& summary);

  const EstimateArgs& args_;
  EstimatorOptions options_;
  PositionsUnits estimate_units_, units_;  // before and after --frame
  OutputFrame frame_;
  PositionsFormat format_ = PositionsFormat::kCsv;
  bool with_parts_ = false;
  std::optional<EstimateOutputs> outputs_;
  std::optional<SavedState> resumed_;
  std::optional<RecordingReader> recording_;
  bool time_like_names_ = false;
  int ego_column_ = -1;
  std::vector<std::string> names_;
  std::vector<double> row_values_;
  double time_ = 0.0, previous_time_ = 0.0;
  bool have_previous_ = false;
  std::optional<TdoaEstimator> estimator_;
  int64_t seen_before_ = 0;
  std::optional<KnownDistance> known_distance_;
  std::vector<std::string> truth_bodies_;
  Matrix truth_;
  std::optional<HistoryWriter> history_;
  std::optional<EvaluationLoop> loop_;
  std::optional<MotionTimeScale> motion_scale_;  // the paper's method's (none with ego turns)
  std::vector<ErrorAtStep> error_history_;  // the report's error curves
};

void SeriesEstimate::Plan() {
  CheckSeriesFlags(args_);
  options_ = ResolveEstimatorOptions(args_.method.flags);
  estimate_units_ = {args_.method.known_distance.empty() ? "TDOA samples" : "m",
                     !args_.method.known_distance.empty()};
  units_ = FramedUnits(args_.outputs.frame, estimate_units_);
  format_ = ResolveOutputFormat(args_.outputs, units_, false);
  with_parts_ = !args_.outputs.parts.empty() || args_.method.num_parts.has_value();
  if (args_.method.num_parts && *args_.method.num_parts < 1) {
    throw UsageError("option --num-parts " + std::to_string(*args_.method.num_parts) +
                     ": must be >= 1");
  }
  if (with_parts_ && args_.outputs.frame != "axes") {
    throw UsageError("option --frame " + args_.outputs.frame +
                     ": not with body parts (each part comes in a frame of its own)");
  }
  if (with_parts_ && !args_.outputs.positions.empty() && format_ != PositionsFormat::kCsv) {
    throw UsageError("option -o " + args_.outputs.positions +
                     ": with body parts the positions come per part, as CSV "
                     "(sensor,x,y[,z],part) only");
  }
  CheckOutputPaths(args_);
  // opened first, so that a bad path fails before the work; committed all or none
  outputs_.emplace(OpenEstimateOutputs(args_.outputs));
  if (!args_.method.resume.empty()) {
    resumed_ = ReadStateFile(args_.method.resume);
    options_ =
        CheckResumedOptions(args_.method.flags, resumed_->state.options,
                            resumed_->state.num_sensors, args_.method.resume);
    resumed_->state.options.threads = options_.threads;
    if (options_.ego_turn != !args_.input.ego_turn_rate.empty()) {
      throw UsageError(options_.ego_turn
                           ? "option --ego-turn-rate: the state in " + args_.method.resume +
                                 " measures lags as turns; name the turn-rate column"
                           : "option --ego-turn-rate " + args_.input.ego_turn_rate +
                                 ": the state in " + args_.method.resume + " has no turns");
    }
  } else {
    CheckFollowChanges(args_.method.flags, options_);
    if (!args_.input.ego_turn_rate.empty()) {
      if (options_.method != EstimatorMethod::kRobust) {
        throw UsageError("option --ego-turn-rate " + args_.input.ego_turn_rate +
                         ": needs --method robust");
      }
      options_.ego_turn = true;
    }
  }
  OpenRecording();
  CreateEstimator();
  StartHistory();
}

void SeriesEstimate::OpenRecording() {
  TimeColumnChoice time_column;
  if (!args_.input.time_column.empty()) {
    time_column = {TimeColumnChoice::Mode::kNamed, args_.input.time_column};
  }
  if (args_.input.no_time_column) time_column.mode = TimeColumnChoice::Mode::kNone;
  // read as a stream: memory stays flat whatever the number of rows
  recording_.emplace(args_.input.path, time_column);
  if (args_.input.sample_rate && recording_->has_time()) {
    throw UsageError("option --sample-rate: " + recording_->name() + " has a time column ('" +
                     recording_->time_name() +
                     "'), whose steps give the rate (--no-time-column "
                     "reads it as a sensor)");
  }
  time_like_names_ = !args_.input.no_time_column && WarnAboutTimeLikeNames(*recording_);
  // the sensors: the recording's columns but the turn rate's
  ego_column_ = FindEgoColumn(args_.input.ego_turn_rate, *recording_, args_.input.sample_rate);
  names_ = recording_->sensor_names();
  if (ego_column_ >= 0) names_.erase(names_.begin() + ego_column_);
  const int n = static_cast<int>(names_.size());
  CheckOutputNames(args_.outputs, format_, names_, recording_->name());
  if (args_.method.num_parts && *args_.method.num_parts > n) {
    throw UsageError("option --num-parts " + std::to_string(*args_.method.num_parts) +
                     ": must be at most " + std::to_string(n) + " (the sensors of " +
                     recording_->name() + ")");
  }
  // the first row before anything else: a header-only file or bad row is reported as such
  recording_->Next(&row_values_, &time_);
}

void SeriesEstimate::CreateEstimator() {
  const int n = static_cast<int>(names_.size());
  if (resumed_) {
    estimator_.emplace(ResumeEstimator(*resumed_, names_, args_.method.resume));
    // a resumed run goes on from the saved run's last time (its first row turns from there)
    previous_time_ = resumed_->last_time;
    have_previous_ = resumed_->state.samples_seen > 0;
  } else {
    CheckMemoryNeed(EstimatorMemoryBytes(n, options_), n, recording_->name(),
                    args_.method.max_memory);
    try {
      estimator_.emplace(n, options_);
    } catch (const OptionError& e) {
      // the options alone passed: the recording's sensor count broke one
      if (e.field() != "num_sensors") {
        throw UsageError("option " + FlagForField(e.field()) + ": " + e.what());
      }
      throw InputError(recording_->name(), 0, 0, e.what());
    }
  }
  // what the estimator resolved (auto pairs, their mapper, the method's smoothing)
  options_.nearest_pairs = estimator_->state().options.nearest_pairs;
  options_.mapper = estimator_->state().options.mapper;
  options_.smoothing = estimator_->state().options.smoothing;
  seen_before_ = estimator_->samples_seen();
  if (!args_.method.known_distance.empty()) {
    known_distance_ = ParseKnownDistance(args_.method.known_distance, names_, "recording");
  }
  // truth, in the recording's sensor order and the estimate's dimension
  truth_ = ReadTruth(args_.input.truth, names_, options_.dim, &truth_bodies_);
  frame_ = PlanOutputFrame(args_.outputs.frame, args_.input.truth, names_, options_.dim);
  // the paper's method keeps its lag range: the motion's own, to warn when they differ
  if (options_.method == EstimatorMethod::kPaper && ego_column_ < 0) {
    motion_scale_.emplace(static_cast<int>(names_.size()), options_.window, options_.max_lag);
  }
}

void SeriesEstimate::StartHistory() {
  if (!outputs_->history) return;
  const bool has_truth = !args_.input.truth.empty();
  history_.emplace(outputs_->history->stream(), names_, options_.dim, has_truth);
  EvaluationSchedule schedule;
  schedule.unit = EvaluationSchedule::Unit::kUpdates;
  schedule.every = args_.outputs.history_every;
  loop_.emplace(&*estimator_, schedule, has_truth ? &truth_ : nullptr, [this](const Evaluation& e) {
    history_->Write(e);
    if (!args_.input.truth.empty()) error_history_.push_back({e.snapshot.samples_seen, e.errors});
  });
}

void SeriesEstimate::Feed() {
  std::vector<double> sample;
  Progress progress("estimate: samples", 0);
  for (int64_t row = 0; row == 0 || recording_->Next(&row_values_, &time_); ++row) {
    // row k of all the rows seen (a resumed run's included) at k / rate
    if (args_.input.sample_rate) time_ = (seen_before_ + row) / *args_.input.sample_rate;
    if (ego_column_ < 0) {
      if (loop_) {
        loop_->AddSample(row_values_);
      } else {
        estimator_->AddSample(row_values_);
      }
      if (motion_scale_) motion_scale_->AddSample(row_values_);
    } else {
      // the angle turned since the previous row (none before the very first)
      const double turn =
          have_previous_ ? row_values_[ego_column_] * (time_ - previous_time_) : 0.0;
      sample.assign(row_values_.begin(), row_values_.begin() + ego_column_);
      sample.insert(sample.end(), row_values_.begin() + ego_column_ + 1, row_values_.end());
      if (loop_) {
        loop_->AddSampleWithTurn(sample, turn);
      } else {
        estimator_->AddSampleWithTurn(sample, turn);
      }
    }
    previous_time_ = time_;
    have_previous_ = true;
    // a checkpoint of --save-every, written as the run goes (so a kill keeps it)
    if (args_.outputs.save_every && estimator_->samples_seen() % *args_.outputs.save_every == 0) {
      WriteFileAtomically(args_.outputs.save_state,
                          SerializeState(estimator_->state(), names_, previous_time_));
    }
    if (row % 1024 == 0) progress.Update(row);
  }
  if (loop_) loop_->Finish();
  progress.Finish();
  WarnAboutTime(*recording_, ego_column_, time_like_names_);
}

Matrix SeriesEstimate::PartPositions(const Snapshot& snapshot, double scale,
                                     std::ostream& summary, std::vector<std::string>* part_labels) {
  if (!with_parts_) return snapshot.positions;
  const BodyParts parts =
      FindBodyParts(estimator_->PartSpread(), args_.method.num_parts.value_or(0));
  PrintParts(summary, names_, parts, args_.method.num_parts.has_value(), truth_bodies_);
  for (int p : parts.part) part_labels->push_back(std::to_string(p));
  if (parts.num_parts == 1) return snapshot.positions;
  MappingResult mapped =
      MapPartsSeparately(snapshot.dissimilarities, parts.part, options_.mapper, options_.dim);
  if (mapped.status == MappingStatus::kFailed) {
    throw std::runtime_error("mapping the body parts: " + mapped.message);
  }
  for (double& v : mapped.positions.data) v *= scale;
  return std::move(mapped.positions);
}

void SeriesEstimate::WritePictures(const Snapshot& snapshot, const std::string& summary) {
  if (!outputs_->plot && !outputs_->report) return;
  report::EstimateReportData data;
  data.recording = recording_->name();
  data.names = names_;
  data.positions = snapshot.positions;
  data.position_units = units_.name;
  if (!args_.input.truth.empty()) {
    data.truth = truth_;
    data.errors = EvaluateSchema(truth_, snapshot.positions, snapshot.unmeasured_sensors);
  }
  data.unmeasured = snapshot.unmeasured_sensors;
  data.dissimilarities = snapshot.dissimilarities.values;
  data.history = error_history_;
  data.summary = summary;
  data.command = args_.outputs.command;
  WriteEstimatePictures(data, *outputs_);
}

int SeriesEstimate::Finish() {
  const std::string& name = recording_->name();
  if (auto too_short = options_.RecordingLengthProblem(estimator_->samples_seen())) {
    // saving the state of a start is fine: the rest of the recording comes later
    if (args_.outputs.save_state.empty()) throw InputError(name, 0, 0, *too_short);
    std::cerr << "warning: " << name << ": " << *too_short
              << "; no update yet, the state is saved for --resume\n";
  }
  Snapshot snapshot = estimator_->TakeSnapshot();
  ThrowIfMappingFailed(snapshot);
  ThrowIfNothingMeasured(snapshot, options_.method, name);
  // the map against what it was given, before a known distance scales it
  // (only --verbose and --diagnostics show it)
  const bool shows_stress = args_.outputs.verbose || outputs_->diagnostics != nullptr;
  const double map_stress = shows_stress && snapshot.status == MappingStatus::kOk
                                ? MapStress(snapshot.dissimilarities, snapshot.positions)
                                : 0.0;
  double scale = 1.0;  // TDOA samples to the known distance's unit
  if (known_distance_) {
    scale = ApplyKnownDistance(*known_distance_, args_.method.known_distance, names_,
                               snapshot.unmeasured_sensors, name, &snapshot.positions);
  }
  const std::vector<std::string> trust_warnings =
      TrustWarnings(snapshot, options_, motion_scale_ ? &*motion_scale_ : nullptr);
  for (const std::string& warning : trust_warnings) {
    std::cerr << "warning: " << name << ": " << warning << "\n";
  }
  WarnAboutUnmeasured(names_, snapshot.unmeasured_sensors);
  const bool has_truth = !args_.input.truth.empty();
  std::ostringstream summary;
  options_.activity_window = estimator_->state().options.activity_window;  // chosen by now
  PrintSummary(summary, *recording_, args_.input.sample_rate, names_, options_, snapshot,
               has_truth ? &truth_ : nullptr);
  if (has_truth && !truth_bodies_.empty()) {
    PrintErrorsPerBody(summary, names_, truth_, truth_bodies_, snapshot, options_);
  }
  if (args_.outputs.verbose) PrintVerboseDiagnostics(summary, names_, snapshot, map_stress);
  std::vector<std::string> part_labels;
  Matrix positions = PartPositions(snapshot, scale, summary, &part_labels);
  if (known_distance_) PrintScale(summary, *known_distance_, names_, scale, "TDOA sample");
  const std::string frame = ApplyOutputFrame(frame_, estimate_units_, snapshot.unmeasured_sensors,
                                             name, &positions, summary);
  // the summary goes to stderr when the positions take stdout
  std::ostream& out = args_.outputs.positions == "-" ? std::cerr : std::cout;
  out << summary.str();
  WritePictures(snapshot, summary.str());
  if (outputs_->state) {
    outputs_->state->stream() << SerializeState(estimator_->state(), names_, previous_time_);
  }
  if (outputs_->diagnostics) {
    WriteDiagnostics(outputs_->diagnostics->stream(), name, names_, options_, snapshot, map_stress,
                     trust_warnings);
  }
  if (outputs_->parts) {
    outputs_->parts->stream() << "sensor,part\n";
    for (size_t i = 0; i < names_.size(); ++i) {
      outputs_->parts->stream() << names_[i] << ',' << part_labels[i] << '\n';
    }
  }
  WriteEstimatePositions(args_.outputs.parent_frame, format_, names_, positions, units_, frame,
                         *outputs_, part_labels);
  const std::string resumed_line = resumed_ ? "resumed: " + args_.method.resume + " (" +
                                                  std::to_string(seen_before_) +
                                                  " samples seen before)\n"
                                            : "";
  return CommitEstimateOutputs(args_.outputs, *outputs_, out, resumed_line, names_, positions,
                               part_labels);
}

}  // namespace

int RunEstimate(const EstimateArgs& args) {
  if (args.input.format == "arrivals") return RunEstimateArrivals(args);
  if (args.input.format != "series") {
    throw UsageError("option --format " + args.input.format + ": must be series or arrivals");
  }
  SeriesEstimate estimate(args);
  estimate.Plan();
  estimate.Feed();
  return estimate.Finish();
}

}  // namespace bodyschema::cli
