#include "cli/estimate_output.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bodyschema/error.hpp"
#include "bodyschema/format.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/sensor_names.hpp"
#include "cli/choices.hpp"

namespace bodyschema::cli {

void CheckSharedEstimateFlags(const EstimateOutputArgs& outputs, std::optional<double> max_memory) {
  if (outputs.history_every < 1) {
    throw UsageError("option --history-every " + std::to_string(outputs.history_every) +
                     ": must be >= 1");
  }
  if (!outputs.plot.empty() && !report::IsPlotPath(outputs.plot)) {
    throw UsageError("option --plot " + outputs.plot + ": must end in .png or .svg");
  }
  if (max_memory && (!(*max_memory > 0.0) || !std::isfinite(*max_memory))) {
    throw UsageError("option --max-memory " + FormatNumber(*max_memory) +
                     ": must be a number of GB > 0");
  }
}

Matrix ReadTruth(const std::string& truth, const std::vector<std::string>& names, int dim,
                 std::vector<std::string>* bodies) {
  if (truth.empty()) return Matrix();
  const SensorPositions table = ReadPositionsCsv(truth);
  const Matrix matched = MatchPositions(table, names, truth);  // checks the names
  if (bodies && table.label_column == "body") *bodies = MatchLabels(table, names);
  try {
    return TruthForEstimate(matched, dim);
  } catch (const std::invalid_argument& e) {
    throw InputError(truth, 0, 0, e.what());
  }
}

void CheckMemoryNeed(double bytes, int sensors, const std::string& input,
                     std::optional<double> max_memory) {
  double limit = 0.0;
  std::string what;
  if (max_memory) {  // checked by CheckSharedEstimateFlags
    limit = *max_memory * 1e9;
    what = "--max-memory";
  } else {
    limit = static_cast<double>(sysconf(_SC_PHYS_PAGES)) *
            static_cast<double>(sysconf(_SC_PAGESIZE));
    what = "this machine's memory";
    rlimit address_space{};
    if (getrlimit(RLIMIT_AS, &address_space) == 0 && address_space.rlim_cur != RLIM_INFINITY &&
        static_cast<double>(address_space.rlim_cur) < limit) {
      limit = static_cast<double>(address_space.rlim_cur);
      what = "the address-space limit (ulimit -v)";
    }
    if (!(limit > 0.0)) return;  // not known: nothing to check against
  }
  if (bytes <= limit) return;
  throw InputError(input, 0, 0,
                   std::to_string(sensors) + " sensors need about " + FormatNumber(bytes / 1e9, 3) +
                       " GB for their n x n statistics, more than " + what + " (" +
                       FormatNumber(limit / 1e9, 3) +
                       " GB); give --max-memory GB to go on anyway");
}

void PrintErrors(std::ostream& summary, const SchemaErrors& errors,
                 const std::vector<std::string>& names) {
  const int sensors = static_cast<int>(names.size());
  if (errors.valid) {
    summary << "relative error e_r (eq. 8): " << FormatNumber(errors.relative, 6) << "\n";
    summary << "procrustes error: " << FormatNumber(errors.procrustes, 6) << "\n";
    if (errors.sensors_used < sensors) {
      summary << "(errors over " << errors.sensors_used << " of " << sensors << " sensors)\n";
    }
    if (errors.relative > 3.0 * errors.procrustes) {
      summary << "(e_r is measured in a frame that one sensor fixes, " << names[errors.frame_sensor]
              << ", at " << FormatNumber(errors.frame_sensor_radius, 2)
              << " of the layout's RMS radius from its centroid: an error in that sensor turns "
                 "the whole frame; the Procrustes error fits the frame to every sensor)\n";
    }
  } else {
    summary << "errors: not defined (fewer than three measured sensors; any two align exactly)\n";
  }
}

void PrintScale(std::ostream& summary, const KnownDistance& known,
                const std::vector<std::string>& names, double scale, const std::string& unit) {
  summary << "scale: " << FormatNumber(scale, 6) << " per " << unit << " (" << names[known.a]
          << " and " << names[known.b] << " are " << FormatNumber(known.distance) << " apart)\n";
}

KnownDistance ParseKnownDistance(const std::string& text, const std::vector<std::string>& names,
                                 const std::string& input) {
  const std::string flag = "option --known-distance " + text + ": ";
  const size_t first = text.find(','), last = text.rfind(',');
  if (first == std::string::npos || first == last) {
    throw UsageError(flag + "expected A,B,D (two sensors and their distance)");
  }
  const std::string a = text.substr(0, first), b = text.substr(first + 1, last - first - 1);
  KnownDistance known;
  for (const auto& [name, index] : {std::pair{a, &known.a}, std::pair{b, &known.b}}) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw UsageError(flag + "no sensor '" + name + "' in the " + input);
    *index = static_cast<int>(it - names.begin());
  }
  if (known.a == known.b) throw UsageError(flag + "needs two different sensors");
  const std::string d = text.substr(last + 1);
  size_t used = 0;
  try {
    known.distance = std::stod(d, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != d.size() || d.empty() || !(known.distance > 0.0) || !std::isfinite(known.distance)) {
    throw UsageError(flag + "the distance must be a number > 0");
  }
  return known;
}

double ApplyKnownDistance(const KnownDistance& known, const std::string& text,
                          const std::vector<std::string>& names, const std::vector<int>& unmeasured,
                          const std::string& input, Matrix* positions) {
  for (int sensor : {known.a, known.b}) {
    if (std::find(unmeasured.begin(), unmeasured.end(), sensor) != unmeasured.end()) {
      throw InputError(input, 0, 0,
                       "--known-distance " + text + ": sensor '" + names[sensor] +
                           "' was never measured, so there is no scale");
    }
  }
  double scale = 1.0;
  try {
    scale = KnownDistanceScale(*positions, known.a, known.b, known.distance);
  } catch (const std::invalid_argument& e) {
    throw InputError(input, 0, 0,
                     "--known-distance " + text + ": " + e.what() + ", so there is no scale");
  }
  for (double& v : positions->data) v *= scale;
  return scale;
}

PositionsFormat ResolveOutputFormat(const EstimateOutputArgs& outputs, const PositionsUnits& units,
                                    bool arrivals) {
  PositionsFormat format = PositionsFormat::kCsv;
  std::string flag;
  if (!outputs.format.empty()) {
    format = RequireChoice(kPositionsFormatNames, "--output-format", outputs.format);
    flag = "option --output-format " + outputs.format;
  } else if (!outputs.positions.empty() && outputs.positions != "-") {
    const auto by_extension = PositionsFormatForPath(outputs.positions);
    if (!by_extension) {
      throw UsageError("option -o " + outputs.positions +
                       ": unknown extension; use .csv, .json, .yaml, .urdf or .cfg (ODAS), or "
                       "name the format with --output-format");
    }
    format = *by_extension;
    flag = "option -o " + outputs.positions;
  }
  if (FormatIsMetric(format) && !units.metres) {
    throw UsageError(
        flag + ": " + PositionsFormatName(format) +
        " positions are in metres, but these would be in " + units.name +
        ": give --known-distance A,B,D (D in metres)" +
        (arrivals ? " or, with a model, --model far-field|point-source|auto --speed C (m/s)" : ""));
  }
  return format;
}

void WriteHistoryHeader(std::ostream& out, const std::string& first_columns, bool with_errors,
                        const std::vector<std::string>& names, int dim) {
  static const char* kAxes[] = {"x", "y", "z"};
  out << first_columns;
  if (with_errors) out << ",relative_error,procrustes_error";
  for (const std::string& name : names) {
    for (int c = 0; c < dim; ++c) out << ',' << name << '_' << kAxes[c];
  }
  out << '\n';
}

void WriteHistoryCells(std::ostream& out, const SchemaErrors* errors, const Matrix& positions) {
  if (errors) {
    out << ',' << (errors->valid ? FormatNumber(errors->relative, 6) : "") << ','
        << (errors->valid ? FormatNumber(errors->procrustes, 6) : "");
  }
  for (double v : positions.data) out << ',' << FormatNumber(v);
  out << '\n';
}

void CheckOutputNames(const EstimateOutputArgs& paths, PositionsFormat format,
                      const std::vector<std::string>& names, const std::string& input) {
  if (paths.positions.empty()) return;
  if (auto problem = PositionsNamesProblem(format, names, paths.parent_frame)) {
    if (problem->rfind("the parent frame", 0) == 0) {
      throw UsageError("option --parent-frame " + ShownName(paths.parent_frame) + ": " + *problem);
    }
    throw InputError(input, 0, 0, *problem);
  }
}

EstimateOutputs OpenEstimateOutputs(const EstimateOutputArgs& paths) {
  EstimateOutputs outputs;
  auto add = [&](const std::string& path) {
    return path.empty() ? nullptr : &outputs.set.AddFile(path);
  };
  // the folder first: of all outputs the likeliest to be refused
  if (!paths.report.empty()) outputs.report = &outputs.set.AddFolder(paths.report);
  outputs.positions = add(paths.positions);
  outputs.history = add(paths.history);
  outputs.state = add(paths.save_state);
  outputs.plot = add(paths.plot);
  outputs.parts = add(paths.parts);
  outputs.diagnostics = add(paths.diagnostics);
  outputs.sources = add(paths.sources);
  return outputs;
}

void WriteEstimatePictures(const report::EstimateReportData& data, EstimateOutputs& outputs) {
  if (outputs.plot) outputs.plot->stream() << report::RenderLayoutPlot(outputs.plot->path(), data);
  if (outputs.report) report::WriteEstimateReport(outputs.report->staging(), data);
}

void WriteEstimatePositions(const std::string& parent_frame, PositionsFormat format,
                            const std::vector<std::string>& names, const Matrix& positions,
                            const PositionsUnits& units, const std::string& frame,
                            EstimateOutputs& outputs, const std::vector<std::string>& parts) {
  if (!outputs.positions) return;
  if (!parts.empty()) {  // CSV only (checked before the work)
    WritePositionsCsv(outputs.positions->stream(), names, positions, "part", parts);
    return;
  }
  PositionsDocument document;
  document.names = names;
  document.positions = positions;
  document.units = units;
  document.parent_frame = parent_frame;
  document.frame = frame;
  WritePositions(outputs.positions->stream(), format, document);
}

int CommitEstimateOutputs(const EstimateOutputArgs& paths, EstimateOutputs& outputs,
                          std::ostream& summary, const std::string& resumed,
                          const std::vector<std::string>& names, const Matrix& positions,
                          const std::vector<std::string>& parts) {
  outputs.set.CommitAll();
  if (outputs.plot) summary << "plot written to " << paths.plot << "\n";
  if (outputs.report) summary << "report: " << paths.report << "/report.html\n";
  summary << resumed;
  if (outputs.state) summary << "state saved to " << paths.save_state << "\n";
  if (outputs.parts) summary << "parts written to " << paths.parts << "\n";
  if (outputs.diagnostics) summary << "diagnostics written to " << paths.diagnostics << "\n";
  if (outputs.sources) summary << "sources written to " << paths.sources << "\n";
  if (!outputs.positions) {
    summary << "positions:\n";
    WritePositionsCsv(summary, names, positions, parts.empty() ? "" : "part", parts);
  } else if (paths.positions != "-") {
    summary << "positions written to " << paths.positions << "\n";
  }
  return 0;
}

}  // namespace bodyschema::cli
