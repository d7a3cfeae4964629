// `bodyschema estimate`: a recording in, sensor positions out.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/estimator.hpp"
#include "bodyschema/io.hpp"
#include "cli/commands.hpp"
#include "cli/output_file.hpp"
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
  // option constraints that do not depend on the data
  if (auto error = ValidateOptions(options, options.dim + 1)) {
    throw UsageError("option " + FlagForField(error->field) + ": " + error->message);
  }
  return options;
}

namespace {

std::string ErrorCell(const SchemaErrors& errors, double value) {
  return errors.valid ? FormatNumber(value, 6) : "";
}

}  // namespace

int RunEstimate(const EstimateArgs& args) {
  if (args.history_every < 1) {
    throw UsageError("option --history-every " + std::to_string(args.history_every) +
                     ": must be >= 1");
  }
  const EstimatorOptions options = ResolveEstimatorOptions(args.flags);
  const Recording recording = ReadRecordingCsv(args.recording);
  const std::string recording_name = args.recording == "-" ? "<stdin>" : args.recording;
  const int n = recording.num_sensors();
  if (auto error = ValidateOptions(options, n)) {
    throw InputError(recording_name, 0, 0, error->message);
  }
  if (recording.num_samples() < options.buffer_length()) {
    throw InputError(recording_name, 0, 0,
                     std::to_string(recording.num_samples()) + " samples, but window " +
                         std::to_string(options.window) + " + 2 x max-lag " +
                         std::to_string(options.max_lag) + " needs at least " +
                         std::to_string(options.buffer_length()));
  }

  // truth, in the recording's sensor order and the estimate's dimension
  Matrix truth;
  const bool has_truth = !args.truth.empty();
  if (has_truth) {
    const SensorPositions table = ReadPositionsCsv(args.truth);
    truth = ProjectToDimension(MatchPositions(table, recording.sensor_names, args.truth),
                               options.dim);
    bool spread = false;  // some sensor away from the first
    for (int r = 1; r < n && !spread; ++r) {
      for (int c = 0; c < truth.cols; ++c) spread = spread || truth(r, c) != truth(0, c);
    }
    if (!spread) throw InputError(args.truth, 0, 0, "all sensors at the same position");
  }

  // summary goes to stderr when the positions take stdout
  std::ostream& summary = args.output == "-" ? std::cerr : std::cout;

  std::ofstream history_file;
  std::ostream* history = nullptr;
  if (!args.history.empty()) {
    history = OpenOutput(args.history, &history_file);
    static const char* kAxes[] = {"x", "y", "z"};
    *history << "step,update";
    if (has_truth) *history << ",relative_error,procrustes_error";
    for (const std::string& name : recording.sensor_names) {
      for (int c = 0; c < options.dim; ++c) *history << ',' << name << '_' << kAxes[c];
    }
    *history << '\n';
  }

  TdoaEstimator estimator(n, options);
  Progress progress("estimate", recording.num_samples());
  const std::span<const double> all(recording.samples);
  for (int row = 0; row < recording.num_samples(); ++row) {
    const bool updated = estimator.AddSample(all.subspan(static_cast<size_t>(row) * n, n));
    if (history && updated && estimator.updates() % args.history_every == 0) {
      const Snapshot snapshot = estimator.TakeSnapshot();
      *history << snapshot.samples_seen << ',' << snapshot.updates;
      if (has_truth) {
        const SchemaErrors errors =
            EvaluateSchema(truth, snapshot.positions, snapshot.unmeasured_sensors);
        *history << ',' << ErrorCell(errors, errors.relative) << ','
                 << ErrorCell(errors, errors.procrustes);
      }
      for (double v : snapshot.positions.data) *history << ',' << FormatNumber(v);
      *history << '\n';
    }
    if (row % 1024 == 0) progress.Update(row);
  }
  progress.Finish();

  const Snapshot snapshot = estimator.TakeSnapshot();
  for (int s : snapshot.unmeasured_sensors) {
    std::cerr << "warning: sensor '" << recording.sensor_names[s]
              << "' never got a measurement (its signal is flat); it is placed at the "
                 "centroid and left out of the errors\n";
  }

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
  if (has_truth) {
    const SchemaErrors errors =
        EvaluateSchema(truth, snapshot.positions, snapshot.unmeasured_sensors);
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
  if (args.output.empty()) {
    summary << "positions:\n";
    WritePositionsCsv(summary, recording.sensor_names, snapshot.positions);
  } else {
    std::ofstream file;
    std::ostream* out = OpenOutput(args.output, &file);
    WritePositionsCsv(*out, recording.sensor_names, snapshot.positions);
    if (args.output != "-") summary << "positions written to " << args.output << "\n";
  }
  if (history) history->flush();
  return 0;
}

}  // namespace bodyschema::cli
