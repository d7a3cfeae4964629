// `bodyschema estimate`: a recording in, sensor positions out.
#include <iostream>
#include <stdexcept>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/estimator.hpp"
#include "bodyschema/evaluation.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/output_file.hpp"
#include "cli/commands.hpp"
#include "cli/outputs.hpp"
#include "cli/progress.hpp"

namespace bodyschema::cli {

std::string FlagForField(const std::string& field) {
  if (field == "max_lag") return "--max-lag";
  if (field == "num_sensors") return "the recording";
  return "--" + field;
}

EstimatorOptions ResolveEstimatorOptions(const EstimatorFlags& flags) {
  EstimatorOptions options;
  if (flags.preset.empty() || flags.preset == "khepera") {
    options = EstimatorOptions::Khepera();
  } else if (flags.preset == "quadruped") {
    options = EstimatorOptions::Quadruped();
  } else {
    throw UsageError("option --preset " + flags.preset + ": must be khepera or quadruped");
  }
  if (flags.window) options.window = *flags.window;
  if (flags.max_lag) options.max_lag = *flags.max_lag;
  if (flags.stride) options.stride = *flags.stride;
  if (flags.rate) options.rate = *flags.rate;
  if (flags.dim) options.dim = *flags.dim;
  if (!ParseLagSearchBackend(flags.backend, &options.backend)) {
    throw UsageError("option --backend " + flags.backend + ": must be direct or reference");
  }
  if (auto error = options.Validate()) {
    throw UsageError("option " + FlagForField(error->field()) + ": " + error->what());
  }
  return options;
}

namespace {

std::string ErrorCell(const SchemaErrors& errors, double value) {
  return errors.valid ? FormatNumber(value, 6) : "";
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
    static const char* kAxes[] = {"x", "y", "z"};
    out_ << "step,update";
    if (with_errors_) out_ << ",relative_error,procrustes_error";
    for (const std::string& name : names) {
      for (int c = 0; c < dim; ++c) out_ << ',' << name << '_' << kAxes[c];
    }
    out_ << '\n';
  }
  void Write(const Evaluation& e) {
    ThrowIfMappingFailed(e.snapshot);
    out_ << e.snapshot.samples_seen << ',' << e.snapshot.updates;
    if (with_errors_) {
      out_ << ',' << ErrorCell(e.errors, e.errors.relative) << ','
           << ErrorCell(e.errors, e.errors.procrustes);
    }
    for (double v : e.snapshot.positions.data) out_ << ',' << FormatNumber(v);
    out_ << '\n';
  }

 private:
  std::ostream& out_;
  bool with_errors_;
};

void PrintSummary(std::ostream& summary, const std::string& recording_name,
                  const Recording& recording, const EstimatorOptions& options,
                  const Snapshot& snapshot, const Matrix* truth) {
  const int n = recording.num_sensors();
  summary << "recording: " << recording_name << " (" << n << " sensors, "
          << recording.num_samples() << " samples)\n";
  summary << "options: window " << options.window << ", max-lag " << options.max_lag
          << ", stride " << options.stride << ", rate " << FormatNumber(options.rate)
          << ", dim " << options.dim << "\n";
  summary << "updates: " << snapshot.updates << "\n";
  summary << "sensors never measured: ";
  if (snapshot.unmeasured_sensors.empty()) summary << "none";
  for (size_t k = 0; k < snapshot.unmeasured_sensors.size(); ++k) {
    summary << (k ? ", " : "") << recording.sensor_names[snapshot.unmeasured_sensors[k]];
  }
  summary << "\n";
  if (!truth) return;
  const SchemaErrors errors = EvaluateSchema(*truth, snapshot.positions, snapshot.unmeasured_sensors);
  if (errors.valid) {
    summary << "relative error e_r (eq. 8): " << FormatNumber(errors.relative, 6) << "\n";
    summary << "procrustes error: " << FormatNumber(errors.procrustes, 6) << "\n";
    if (errors.sensors_used < n) {
      summary << "(errors over " << errors.sensors_used << " of " << n << " sensors)\n";
    }
  } else {
    summary << "errors: not defined (fewer than two measured sensors)\n";
  }
}

}  // namespace

int RunEstimate(const EstimateArgs& args) {
  if (args.history_every < 1) {
    throw UsageError("option --history-every " + std::to_string(args.history_every) +
                     ": must be >= 1");
  }
  const EstimatorOptions options = ResolveEstimatorOptions(args.flags);
  CheckOutputs({{"-o", args.output}, {"--history", args.history}},
               {{"the input recording", args.recording}, {"the truth", args.truth}});
  const Recording recording = ReadRecordingCsv(args.recording);
  const std::string recording_name = args.recording == "-" ? "<stdin>" : args.recording;
  const int n = recording.num_sensors();
  std::optional<TdoaEstimator> estimator;
  try {
    estimator.emplace(n, options);
  } catch (const OptionError& e) {
    throw InputError(recording_name, 0, 0, e.what());  // the options alone passed
  }
  if (auto too_short = options.CheckRecordingLength(recording.num_samples())) {
    throw InputError(recording_name, 0, 0, *too_short);
  }

  // truth, in the recording's sensor order and the estimate's dimension
  Matrix truth;
  const bool has_truth = !args.truth.empty();
  if (has_truth) {
    const SensorPositions table = ReadPositionsCsv(args.truth);
    try {
      truth = TruthForEstimate(MatchPositions(table, recording.sensor_names, args.truth),
                               options.dim);
    } catch (const std::invalid_argument& e) {
      throw InputError(args.truth, 0, 0, e.what());
    }
  }

  // summary goes to stderr when the positions take stdout
  std::ostream& summary = args.output == "-" ? std::cerr : std::cout;

  // the history is written to a temporary file and replaces the old one at the end
  std::optional<OutputFile> history_file;
  std::optional<HistoryWriter> history;
  std::optional<EvaluationLoop> loop;
  if (!args.history.empty()) {
    history_file.emplace(args.history);
    history.emplace(history_file->stream(), recording.sensor_names, options.dim, has_truth);
    EvaluationSchedule schedule;
    schedule.unit = EvaluationSchedule::Unit::kUpdates;
    schedule.every = args.history_every;
    loop.emplace(&*estimator, schedule, has_truth ? &truth : nullptr,
                 [&](const Evaluation& e) { history->Write(e); });
  }

  Progress progress("estimate", recording.num_samples());
  const std::span<const double> all(recording.samples);
  for (int64_t row = 0; row < recording.num_samples(); ++row) {
    const auto sample = all.subspan(static_cast<size_t>(row) * n, n);
    if (loop) {
      loop->AddSample(sample);
    } else {
      estimator->AddSample(sample);
    }
    if (row % 1024 == 0) progress.Update(row);
  }
  if (loop) loop->Finish();
  progress.Finish();

  const Snapshot snapshot = estimator->TakeSnapshot();
  ThrowIfMappingFailed(snapshot);
  for (int s : snapshot.unmeasured_sensors) {
    std::cerr << "warning: sensor '" << recording.sensor_names[s]
              << "' never got a measurement (its signal is flat); it is placed at the "
                 "centroid and left out of the errors\n";
  }
  PrintSummary(summary, recording_name, recording, options, snapshot, has_truth ? &truth : nullptr);
  if (args.output.empty()) {
    if (history_file) history_file->Commit();
    summary << "positions:\n";
    WritePositionsCsv(summary, recording.sensor_names, snapshot.positions);
    return 0;
  }
  OutputFile out(args.output);
  WritePositionsCsv(out.stream(), recording.sensor_names, snapshot.positions);
  out.Check();
  if (history_file) history_file->Commit();
  out.Commit();
  if (args.output != "-") summary << "positions written to " << args.output << "\n";
  return 0;
}

}  // namespace bodyschema::cli
