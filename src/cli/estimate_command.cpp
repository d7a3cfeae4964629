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
#include "bodyschema/isomap.hpp"
#include "bodyschema/output_file.hpp"
#include "bodyschema/state_file.hpp"
#include "cli/choices.hpp"
#include "cli/commands.hpp"
#include "cli/estimate_output.hpp"
#include "cli/outputs.hpp"
#include "cli/progress.hpp"
#include "report/estimate_report.hpp"

namespace bodyschema::cli {

std::string FlagForField(const std::string& field) {
  if (field == "num_sensors") return "the recording";
  if (field == "rate") return "--learning-rate";
  std::string flag = "--" + field;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

EstimatorOptions ResolveEstimatorOptions(const EstimatorFlags& flags) {
  EstimatorChoices choices;
  choices.preset = ParseChoice(kEstimatorPresetNames, "--preset", flags.preset)
                       .value_or(EstimatorPreset::kKhepera);
  choices.window = flags.window;
  choices.max_lag = flags.max_lag;
  choices.stride = flags.stride;
  choices.rate = flags.rate;
  choices.dim = flags.dim;
  choices.threads = flags.threads ? *flags.threads
                                  : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  choices.backend = ParseChoice(kLagSearchBackendNames, "--backend", flags.backend);
  choices.method = ParseChoice(kEstimatorMethodNames, "--method", flags.method);
  if (!flags.follow_changes.empty() && flags.follow_changes != "on" &&
      flags.follow_changes != "off") {
    throw UsageError("option --follow-changes " + flags.follow_changes + ": must be on or off");
  }
  choices.mapper = ParseChoice(kMapperKindNames, "--mapper", flags.mapper);
  choices.smoothing = flags.smoothing;
  choices.neighbours = flags.neighbours;
  try {
    EstimatorOptions options = bodyschema::ResolveEstimatorOptions(choices);
    // set here, not among the choices: CheckFollowChanges checks it against
    // the method, which for --resume is the state's
    if (!flags.follow_changes.empty()) options.follow_changes = flags.follow_changes == "on";
    return options;
  } catch (const OptionError& error) {
    throw UsageError("option " + FlagForField(error.field()) + ": " + error.what());
  }
}

void CheckFollowChanges(const EstimatorFlags& flags, const EstimatorOptions& options) {
  if (!flags.follow_changes.empty() && options.method != EstimatorMethod::kRobust) {
    throw UsageError("option --follow-changes " + flags.follow_changes +
                     ": needs --method robust (the paper's method never adapts)");
  }
}

namespace {

// The options of a resumed state, checked against the flags the user gave:
// a flag that contradicts the state is an error (the state's options are the
// ones that produced its averages).
EstimatorOptions CheckResumedOptions(const EstimatorFlags& flags, const EstimatorOptions& saved,
                                     const std::string& file) {
  const EstimatorOptions given = ResolveEstimatorOptions(flags);
  auto check = [&](bool asked, const std::string& flag, const std::string& value,
                   const std::string& saved_value) {
    if (asked && value != saved_value) {
      throw UsageError("option " + flag + " " + value + ": the state in " + file + " has " +
                       saved_value);
    }
  };
  const bool preset = !flags.preset.empty();
  check(preset || flags.window.has_value(), "--window", std::to_string(given.window),
        std::to_string(saved.window));
  check(preset || flags.max_lag.has_value(), "--max-lag", std::to_string(given.max_lag),
        std::to_string(saved.max_lag));
  check(preset || flags.stride.has_value(), "--stride", std::to_string(given.stride),
        std::to_string(saved.stride));
  check(preset || flags.rate.has_value(), "--learning-rate", FormatNumber(given.rate, 17),
        FormatNumber(saved.rate, 17));
  check(preset || flags.dim.has_value(), "--dim", std::to_string(given.dim),
        std::to_string(saved.dim));
  check(!flags.backend.empty(), "--backend", LagSearchBackendName(given.backend),
        LagSearchBackendName(saved.backend));
  check(!flags.method.empty(), "--method", EstimatorMethodName(given.method),
        EstimatorMethodName(saved.method));
  check(!flags.mapper.empty(), "--mapper", MapperKindName(given.mapper),
        MapperKindName(saved.mapper));
  CheckFollowChanges(flags, saved);
  check(!flags.follow_changes.empty(), "--follow-changes", given.follow_changes ? "on" : "off",
        saved.follow_changes ? "on" : "off");
  check(flags.smoothing.has_value(), "--smoothing", std::to_string(given.smoothing),
        std::to_string(saved.smoothing));
  check(flags.neighbours.has_value(), "--neighbours", std::to_string(given.neighbours),
        std::to_string(saved.neighbours));
  EstimatorOptions resumed = saved;
  resumed.threads = given.threads;  // a speed, not part of the state
  return resumed;
}

// The saved state, for these sensors: the names must be the recording's.
TdoaEstimator ResumeEstimator(const SavedState& saved, const std::vector<std::string>& names,
                              const std::string& file) {
  if (saved.sensor_names != names) {
    auto list = [](const std::vector<std::string>& v) {
      std::string text;
      for (size_t k = 0; k < v.size() && k < 8; ++k) text += (k ? ", " : "") + v[k];
      return text + (v.size() > 8 ? ", ..." : "");
    };
    throw InputError(file, 0, 0,
                     "the state is of " + std::to_string(saved.sensor_names.size()) +
                         " sensors (" + list(saved.sensor_names) + ") but the recording has " +
                         std::to_string(names.size()) + " (" + list(names) + ")");
  }
  try {
    return TdoaEstimator(saved.state);
  } catch (const std::invalid_argument& e) {  // OptionError too
    throw InputError(file, 0, 0, e.what());
  }
}

// The turn-rate column of --ego-turn-rate: its index among the recording's
// columns (-1 without the option). Needs a time column to integrate over.
int FindEgoColumn(const std::string& name, const RecordingReader& recording) {
  if (name.empty()) return -1;
  const auto& columns = recording.sensor_names();
  const auto found = std::find(columns.begin(), columns.end(), name);
  if (found == columns.end()) {
    throw UsageError("option --ego-turn-rate " + name + ": " + recording.name() +
                     " has no column '" + name + "'");
  }
  if (!recording.has_time()) {
    throw UsageError("option --ego-turn-rate " + name + ": " + recording.name() +
                     " has no time column (t or time) to turn the rate into angles");
  }
  return static_cast<int>(found - columns.begin());
}

// A column named like a time ("timestamp", "Time (s)", "ts") that is read
// as a sensor: said before the work, as a truth without it may fail first.
// Returns whether it warned.
bool WarnAboutTimeLikeNames(const RecordingReader& recording) {
  if (recording.has_time()) return false;
  bool warned = false;
  for (const std::string& name : recording.sensor_names()) {
    std::string lower = name;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.find("time") == std::string::npos && lower.find("stamp") == std::string::npos &&
        lower != "ts") {
      continue;
    }
    std::cerr << "warning: " << recording.name() << ": column '" << name
              << "' is named like a time but is read as a sensor: if it is the time, give "
                 "--time-column " << name << "\n";
    warned = true;
  }
  return warned;
}

// What the time column (or its absence) suggests went wrong: a sensor that
// only increases is likely a time by another name; steps far from the usual
// one are likely dropped rows, and the estimator takes rows as equally spaced.
void WarnAboutTime(const RecordingReader& recording, int ego_column, bool warned_by_name) {
  if (!recording.has_time()) {
    if (warned_by_name) return;
    for (int s : recording.IncreasingSensors()) {
      if (s == ego_column) continue;
      const std::string& name = recording.sensor_names()[s];
      std::cerr << "warning: " << recording.name() << ": column '" << name
                << "' only increases, as a time does; it is read as a sensor: if it is the "
                   "time, give --time-column " << name << "\n";
    }
    return;
  }
  const TimeSteps& steps = recording.time_steps();
  if (steps.irregular == 0) return;
  std::cerr << "warning: " << recording.name() << ": the time column's step is "
            << FormatNumber(steps.nominal) << " but is far from it at " << steps.irregular
            << (steps.irregular == 1 ? " row" : " rows") << " (";
  for (size_t k = 0; k < steps.lines.size(); ++k) {
    std::cerr << (k ? ", " : "") << "line " << steps.lines[k] << ": "
              << FormatNumber(steps.steps[k]);
  }
  std::cerr << (steps.irregular > static_cast<int64_t>(steps.lines.size()) ? ", ..." : "")
            << "): rows may be missing, and the estimator takes the rows as equally spaced\n";
}

void ThrowIfMappingFailed(const Snapshot& snapshot) {
  if (snapshot.status == MappingStatus::kFailed) {
    throw std::runtime_error("after " + std::to_string(snapshot.samples_seen) +
                             " samples: " + snapshot.message);
  }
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

// The pairs a change restarted, and the sensor in most of them (the one that
// moved, when one did).
void PrintChangesFollowed(std::ostream& summary, const std::vector<std::string>& names,
                          const std::vector<int64_t>& restart_count) {
  const size_t n = names.size();
  std::vector<int64_t> per_sensor(n, 0);
  int64_t pairs = 0, restarts = 0;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      const int64_t r = restart_count[i * n + j];
      if (r == 0) continue;
      ++pairs;
      restarts += r;
      ++per_sensor[i];
      ++per_sensor[j];
    }
  }
  summary << "changes followed: ";
  if (restarts == 0) {
    summary << "none\n";
    return;
  }
  const size_t most = static_cast<size_t>(
      std::max_element(per_sensor.begin(), per_sensor.end()) - per_sensor.begin());
  summary << restarts << " restarts of " << pairs << " ordered pairs; the most on " << names[most]
          << "'s (" << per_sensor[most] << " of its " << 2 * (n - 1) << ")\n";
}

// "body parts: 2 (...)" and a line per part; against the truth's bodies, the
// adjusted Rand index.
void PrintParts(std::ostream& summary, const std::vector<std::string>& names,
                const BodyParts& parts, bool fixed, const std::vector<std::string>& truth_bodies) {
  summary << "body parts: " << parts.num_parts;
  if (fixed) {
    summary << " (--num-parts)";
  } else {
    summary << " (chosen by the mean silhouette of each split of the lag spreads: ";
    for (size_t k = 0; k < parts.silhouettes.size(); ++k) {
      const double s = parts.silhouettes[k];
      summary << (k ? ", " : "") << k + 2 << " parts "
              << (std::isnan(s) ? std::string("(a part of one sensor)") : FormatNumber(s, 3));
    }
    if (parts.silhouettes.empty()) summary << "too few sensors to split";
    summary << "; a split needs " << FormatNumber(kPartSilhouette) << ")";
  }
  summary << "\n";
  for (int p = 1; p <= parts.num_parts; ++p) {
    summary << "  part " << p << ":";
    for (size_t i = 0; i < names.size(); ++i) {
      if (parts.part[i] == p) summary << ' ' << names[i];
    }
    summary << "\n";
  }
  if (!truth_bodies.empty()) {
    summary << "parts against the truth's bodies: adjusted Rand index "
            << FormatNumber(AdjustedRandIndex(parts.part, NumberedLabels(truth_bodies)), 3)
            << "\n";
  }
}

// With a truth of several bodies: each body's sensors mapped on their own
// against their true positions (the bodies move relative to each other, so
// one frame for all is no truth).
void PrintErrorsPerBody(std::ostream& summary, const std::vector<std::string>& names,
                        const Matrix& truth, const std::vector<std::string>& bodies,
                        const Snapshot& snapshot, const EstimatorOptions& options) {
  const std::vector<int> body_of = NumberedLabels(bodies);
  std::vector<std::string> distinct;  // body k's name at k - 1
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (body_of[i] > static_cast<int>(distinct.size())) distinct.push_back(bodies[i]);
  }
  if (distinct.size() < 2) return;
  const MappingResult mapped =
      MapPartsSeparately(snapshot.dissimilarities, body_of, options.mapper, options.dim);
  summary << "procrustes error per body (each mapped alone):";
  for (size_t b = 0; b < distinct.size(); ++b) {
    std::vector<int> members;
    for (size_t i = 0; i < names.size(); ++i) {
      if (body_of[i] == static_cast<int>(b) + 1) members.push_back(static_cast<int>(i));
    }
    Matrix body_truth(static_cast<int>(members.size()), truth.cols);
    Matrix body_estimate(static_cast<int>(members.size()), options.dim);
    std::vector<int> unmeasured;
    for (size_t m = 0; m < members.size(); ++m) {
      for (int c = 0; c < truth.cols; ++c) {
        body_truth(static_cast<int>(m), c) = truth(members[m], c);
      }
      for (int c = 0; c < options.dim; ++c) {
        body_estimate(static_cast<int>(m), c) = mapped.positions(members[m], c);
      }
      if (std::count(mapped.isolated_sensors.begin(), mapped.isolated_sensors.end(), members[m])) {
        unmeasured.push_back(static_cast<int>(m));
      }
    }
    const SchemaErrors e = mapped.status == MappingStatus::kOk
                               ? EvaluateSchema(body_truth, body_estimate, unmeasured)
                               : SchemaErrors{};
    summary << (b ? "," : "") << ' ' << distinct[b] << ' '
            << (e.valid ? FormatNumber(e.procrustes, 6) : std::string("not defined")) << " ("
            << members.size() << " sensors)";
  }
  summary << "\n";
}

void PrintSummary(std::ostream& summary, const RecordingReader& recording,
                  const std::vector<std::string>& names, const EstimatorOptions& options,
                  const Snapshot& snapshot, const Matrix* truth) {
  const int n = static_cast<int>(names.size());
  summary << "recording: " << recording.name() << " (" << n << " sensors, "
          << recording.samples_read() << " samples)\n";
  if (recording.time_steps().nominal > 0.0) {
    summary << "sample period: " << FormatNumber(recording.time_steps().nominal)
            << " (the median step of the time column '" << recording.time_name() << "')\n";
  }
  summary << "options: window " << options.window << ", max-lag " << options.max_lag
          << ", stride " << options.stride << ", rate " << FormatNumber(options.rate)
          << ", dim " << options.dim;
  if (options.method != EstimatorMethod::kPaper) {
    summary << ", method " << EstimatorMethodName(options.method) << ", mapper "
            << MapperKindName(options.mapper);
  }
  if (options.method == EstimatorMethod::kSimilarity) summary << ", smoothing " << options.smoothing;
  if (options.mapper == MapperKind::kIsomap) {
    summary << ", neighbours " << IsomapNeighbours(options.neighbours, n - static_cast<int>(
                                                       snapshot.unmeasured_sensors.size()));
  }
  if (options.ego_turn) summary << ", lags as the robot's turns";
  if (options.method == EstimatorMethod::kRobust && !options.follow_changes) {
    summary << ", not following changes";
  }
  summary << "\n";
  if (options.method == EstimatorMethod::kRobust && snapshot.updates > 0) {
    summary << "time scale: window " << snapshot.window_used << ", max-lag " << snapshot.max_lag_used;
    if (snapshot.period > 0.0) {
      summary << " (the motion's period: " << FormatNumber(snapshot.period) << " samples)\n";
    } else {
      summary << " (no period found: the options' max-lag)\n";
    }
  }
  summary << "updates: " << snapshot.updates << "\n";
  summary << "sensors never measured: ";
  if (snapshot.unmeasured_sensors.empty()) summary << "none";
  for (size_t k = 0; k < snapshot.unmeasured_sensors.size(); ++k) {
    summary << (k ? ", " : "") << names[snapshot.unmeasured_sensors[k]];
  }
  summary << "\n";
  if (!snapshot.restart_count.empty()) PrintChangesFollowed(summary, names, snapshot.restart_count);
  if (!truth) return;
  PrintErrors(summary, EvaluateSchema(*truth, snapshot.positions, snapshot.unmeasured_sensors), n);
}

}  // namespace

int RunEstimate(const EstimateArgs& args) {
  if (args.input_format == "arrivals") return RunEstimateArrivals(args);
  if (args.input_format != "series") {
    throw UsageError("option --format " + args.input_format + ": must be series or arrivals");
  }
  for (const auto& [given, flag] : {std::pair{!args.model.empty(), "--model"},
                                    std::pair{args.speed.has_value(), "--speed"},
                                    std::pair{args.statistic != "auto", "--statistic"}}) {
    if (given) throw UsageError(std::string("option ") + flag + ": only with --format arrivals");
  }
  CheckSharedEstimateFlags(args);
  if (!args.time_column.empty() && args.no_time_column) {
    throw UsageError("option --no-time-column: not with --time-column " + args.time_column);
  }
  if (args.save_every && *args.save_every < 1) {
    throw UsageError("option --save-every " + std::to_string(*args.save_every) + ": must be >= 1");
  }
  if (args.save_every && args.save_state.empty()) {
    throw UsageError("option --save-every needs --save-state FILE");
  }
  EstimatorOptions options = ResolveEstimatorOptions(args.flags);
  const PositionsUnits units{args.known_distance.empty() ? "TDOA samples" : "m",
                             !args.known_distance.empty()};
  const PositionsFormat output_format = ResolveOutputFormat(args, units);
  const bool with_parts = !args.parts.empty() || args.num_parts.has_value();
  if (args.num_parts && *args.num_parts < 1) {
    throw UsageError("option --num-parts " + std::to_string(*args.num_parts) + ": must be >= 1");
  }
  if (with_parts && !args.output.empty() && output_format != PositionsFormat::kCsv) {
    throw UsageError("option -o " + args.output + ": with body parts the positions come per part, "
                     "as CSV (sensor,x,y[,z],part) only");
  }
  CheckOutputs({{"-o", args.output}, {"--history", args.history}, {"--save-state", args.save_state},
                {"--plot", args.plot}, {"--report", args.report}, {"--parts", args.parts}},
               {{"the input recording", args.recording}, {"the truth", args.truth}});
  // the resumed state may be saved over (that is how a run goes on), nothing else may
  CheckOutputs({{"-o", args.output}, {"--history", args.history}, {"--plot", args.plot},
                {"--report", args.report}, {"--parts", args.parts}},
               {{"the resumed state (--resume)", args.resume}});
  // opened first, so that a bad path fails before the work; committed all or none
  EstimateOutputs outputs = OpenEstimateOutputs(args);
  std::optional<SavedState> resumed;
  if (!args.resume.empty()) {
    resumed = ReadStateFile(args.resume);
    options = CheckResumedOptions(args.flags, resumed->state.options, args.resume);
    resumed->state.options.threads = options.threads;
    if (options.ego_turn != !args.ego_turn_rate.empty()) {
      throw UsageError(options.ego_turn
                           ? "option --ego-turn-rate: the state in " + args.resume +
                                 " measures lags as turns; name the turn-rate column"
                           : "option --ego-turn-rate " + args.ego_turn_rate + ": the state in " +
                                 args.resume + " has no turns");
    }
  } else {
    CheckFollowChanges(args.flags, options);
  }
  if (args.resume.empty() && !args.ego_turn_rate.empty()) {
    if (options.method != EstimatorMethod::kRobust) {
      throw UsageError("option --ego-turn-rate " + args.ego_turn_rate + ": needs --method robust");
    }
    options.ego_turn = true;
  }
  TimeColumnChoice time_column;
  if (!args.time_column.empty()) time_column = {TimeColumnChoice::Mode::kNamed, args.time_column};
  if (args.no_time_column) time_column.mode = TimeColumnChoice::Mode::kNone;
  // read as a stream: memory stays flat whatever the number of rows
  RecordingReader recording(args.recording, time_column);
  const bool time_like_names =
      !args.no_time_column && WarnAboutTimeLikeNames(recording);
  const std::string& recording_name = recording.name();
  // the sensors: the recording's columns but the turn rate's
  const int ego_column = FindEgoColumn(args.ego_turn_rate, recording);
  std::vector<std::string> names = recording.sensor_names();
  if (ego_column >= 0) names.erase(names.begin() + ego_column);
  const int n = static_cast<int>(names.size());
  CheckOutputNames(args, output_format, names, recording_name);
  if (args.num_parts && *args.num_parts > n) {
    throw UsageError("option --num-parts " + std::to_string(*args.num_parts) +
                     ": must be at most " + std::to_string(n) + " (the sensors of " +
                     recording_name + ")");
  }
  // the first row before anything else, so that a header-only file or a bad
  // first row is reported as such
  std::vector<double> row_values, sample;
  double time = 0.0, previous_time = 0.0;
  recording.Next(&row_values, &time);
  std::optional<TdoaEstimator> estimator;
  if (resumed) {
    estimator.emplace(ResumeEstimator(*resumed, names, args.resume));
  } else {
    CheckMemoryNeed(EstimatorMemoryBytes(n, options), n, recording_name, args.max_memory);
    try {
      estimator.emplace(n, options);
    } catch (const OptionError& e) {
      // the options alone passed: the recording's sensor count broke one
      if (e.field() != "num_sensors") {
        throw UsageError("option " + FlagForField(e.field()) + ": " + e.what());
      }
      throw InputError(recording_name, 0, 0, e.what());
    }
  }
  const int64_t seen_before = estimator->samples_seen();
  std::optional<KnownDistance> known_distance;
  if (!args.known_distance.empty()) {
    known_distance = ParseKnownDistance(args.known_distance, names, "recording");
  }
  // a checkpoint of --save-every, written as the run goes (so a kill keeps it)
  auto save_checkpoint = [&] {
    WriteFileAtomically(args.save_state, SerializeState(estimator->state(), names, previous_time));
  };
  // a resumed run goes on from the saved run's last time (its first row turns from there)
  bool have_previous = false;
  if (resumed) {
    previous_time = resumed->last_time;
    have_previous = resumed->state.samples_seen > 0;
  }

  // truth, in the recording's sensor order and the estimate's dimension
  std::vector<std::string> truth_bodies;
  const Matrix truth = ReadTruth(args, names, options.dim, &truth_bodies);
  const bool has_truth = !args.truth.empty();

  // summary goes to stderr when the positions take stdout
  std::ostream& summary = args.output == "-" ? std::cerr : std::cout;

  std::optional<HistoryWriter> history;
  std::optional<EvaluationLoop> loop;
  std::vector<experiment::ErrorRow> error_history;  // for the report's error curves
  if (outputs.history) {
    history.emplace(outputs.history->stream(), names, options.dim, has_truth);
    EvaluationSchedule schedule;
    schedule.unit = EvaluationSchedule::Unit::kUpdates;
    schedule.every = args.history_every;
    loop.emplace(&*estimator, schedule, has_truth ? &truth : nullptr, [&](const Evaluation& e) {
      history->Write(e);
      if (has_truth) error_history.push_back({e.snapshot.samples_seen, e.errors});
    });
  }

  Progress progress("estimate: samples", 0);
  for (int64_t row = 0; row == 0 || recording.Next(&row_values, &time); ++row) {
    if (ego_column < 0) {
      if (loop) {
        loop->AddSample(row_values);
      } else {
        estimator->AddSample(row_values);
      }
    } else {
      // the angle turned since the previous row (none before the very first)
      const double turn = have_previous ? row_values[ego_column] * (time - previous_time) : 0.0;
      sample.assign(row_values.begin(), row_values.begin() + ego_column);
      sample.insert(sample.end(), row_values.begin() + ego_column + 1, row_values.end());
      if (loop) {
        loop->AddSampleWithTurn(sample, turn);
      } else {
        estimator->AddSampleWithTurn(sample, turn);
      }
    }
    previous_time = time;
    have_previous = true;
    if (args.save_every && estimator->samples_seen() % *args.save_every == 0) save_checkpoint();
    if (row % 1024 == 0) progress.Update(row);
  }
  if (loop) loop->Finish();
  progress.Finish();
  WarnAboutTime(recording, ego_column, time_like_names);
  if (auto too_short = options.CheckRecordingLength(estimator->samples_seen())) {
    // saving the state of a start is fine: the rest of the recording comes later
    if (args.save_state.empty()) throw InputError(recording_name, 0, 0, *too_short);
    std::cerr << "warning: " << recording_name << ": " << *too_short
              << "; no update yet, the state is saved for --resume\n";
  }

  Snapshot snapshot = estimator->TakeSnapshot();
  ThrowIfMappingFailed(snapshot);
  if (snapshot.status == MappingStatus::kNotEnoughData && snapshot.updates > 0) {
    throw InputError(recording_name, 0, 0,
                     "no pair of sensors was ever measured (every signal is flat, or all but "
                     "one): no positions");
  }
  double scale = 1.0;  // TDOA samples to the known distance's unit
  if (known_distance) {
    scale = ApplyKnownDistance(*known_distance, args.known_distance, names,
                               snapshot.unmeasured_sensors, recording_name, &snapshot.positions);
  }
  for (int s : snapshot.unmeasured_sensors) {
    std::cerr << "warning: sensor '" << names[s]
              << "' never got a measurement (its signal is flat); it is placed at the "
                 "centroid and left out of the errors\n";
  }
  std::ostringstream summary_text;
  PrintSummary(summary_text, recording, names, options, snapshot, has_truth ? &truth : nullptr);
  if (has_truth && !truth_bodies.empty()) {
    PrintErrorsPerBody(summary_text, names, truth, truth_bodies, snapshot, options);
  }
  std::vector<std::string> part_labels;
  Matrix output_positions = snapshot.positions;
  if (with_parts) {
    const BodyParts parts = FindBodyParts(estimator->LagSpread(), args.num_parts.value_or(0));
    PrintParts(summary_text, names, parts, args.num_parts.has_value(), truth_bodies);
    for (int p : parts.part) part_labels.push_back(std::to_string(p));
    if (parts.num_parts > 1) {
      MappingResult mapped =
          MapPartsSeparately(snapshot.dissimilarities, parts.part, options.mapper, options.dim);
      if (mapped.status == MappingStatus::kFailed) {
        throw std::runtime_error("mapping the body parts: " + mapped.message);
      }
      for (double& v : mapped.positions.data) v *= scale;
      output_positions = std::move(mapped.positions);
    }
  }
  if (known_distance) PrintScale(summary_text, *known_distance, names, scale, "TDOA sample");
  summary << summary_text.str();
  if (outputs.plot || outputs.report) {
    report::EstimateReportData data;
    data.recording = recording_name;
    data.names = names;
    data.positions = snapshot.positions;
    data.position_units = units.name;
    if (has_truth) {
      data.truth = truth;
      data.errors = EvaluateSchema(truth, snapshot.positions, snapshot.unmeasured_sensors);
    }
    data.unmeasured = snapshot.unmeasured_sensors;
    data.dissimilarities = snapshot.dissimilarities.values;
    data.history = error_history;
    data.summary = summary_text.str();
    data.command = args.command;
    WriteEstimatePictures(data, outputs);
  }
  if (outputs.state) {
    outputs.state->stream() << SerializeState(estimator->state(), names, previous_time);
  }
  if (outputs.parts) {
    outputs.parts->stream() << "sensor,part\n";
    for (int i = 0; i < n; ++i) {
      outputs.parts->stream() << names[i] << ',' << part_labels[i] << '\n';
    }
  }
  WriteEstimatePositions(args, output_format, names, output_positions, units, outputs, part_labels);
  const std::string resumed_line =
      resumed ? "resumed: " + args.resume + " (" + std::to_string(seen_before) +
                    " samples seen before)\n"
              : "";
  return CommitEstimateOutputs(args, outputs, summary, resumed_line, names, output_positions,
                               part_labels);
}

}  // namespace bodyschema::cli
