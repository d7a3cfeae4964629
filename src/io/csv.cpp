// Recording and positions CSV files.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "bodyschema/io.hpp"
#include "bodyschema/nearest_name.hpp"
#include "bodyschema/sensor_names.hpp"
#include "io/csv_cells.hpp"

namespace bodyschema {

namespace {

using namespace csv;

template <typename Reader>
auto WithFile(const std::string& path, Reader reader) {
  const std::unique_ptr<std::istream> owned = OpenInput(path);
  return reader(owned ? *owned : std::cin, InputName(path));
}

}  // namespace

bool IsTimeColumnName(const std::string& name) {
  return name == "t" || name == "T" || name == "time" || name == "Time";
}

RecordingReader::RecordingReader(std::istream& in, std::string name, const TimeColumnChoice& time)
    : in_(in), name_(std::move(name)) {
  ReadHeader(time);
}

RecordingReader::RecordingReader(const std::string& path, const TimeColumnChoice& time)
    : owned_(OpenInput(path)), in_(owned_ ? *owned_ : std::cin), name_(InputName(path)) {
  ReadHeader(time);
}

void RecordingReader::ReadHeader(const TimeColumnChoice& time) {
  std::string line;
  if (!NextDataLine(in_, &line, &line_number_, name_)) {
    throw InputError(name_, 0, 0, "empty file: expected a header row of sensor names");
  }
  const std::vector<std::string> header = Cells(line, name_, line_number_);
  RejectQuotedHeader(header, name_, line_number_);
  switch (time.mode) {
    case TimeColumnChoice::Mode::kAuto:
      if (IsTimeColumnName(header[0])) time_column_ = 0;
      break;
    case TimeColumnChoice::Mode::kNamed:
      for (size_t c = 0; c < header.size() && time_column_ == kNoColumn; ++c) {
        if (header[c] == time.name) time_column_ = c;
      }
      if (time_column_ == kNoColumn) {
        throw InputError(name_, line_number_, 0,
                         "no column named '" + ShownName(time.name) +
                             "' for the time (--time-column)" +
                             DidYouMean(time.name, header));
      }
      break;
    case TimeColumnChoice::Mode::kNone:
      break;
  }
  for (size_t c = 0; c < header.size(); ++c) {
    if (c == time_column_) continue;
    sensor_names_.push_back(header[c]);
    sensor_columns_.push_back(c);
  }
  if (time_column_ != kNoColumn) time_name_ = header[time_column_];
  if (sensor_names_.empty()) {
    throw InputError(name_, line_number_, 0, "the header names no sensor column");
  }
  // the time's name among the sensors' (a column "t" twice is one too many)
  CheckNames(header, 0, name_, line_number_);
  columns_ = header.size();
  last_values_.assign(sensor_names_.size(), 0.0);
  increasing_.assign(sensor_names_.size(), 1);
}

RecordingReader::~RecordingReader() = default;

void RecordingReader::CheckTimeStep(double step, int64_t line) {
  if (std::abs(step - time_steps_.nominal) <= 0.5 * time_steps_.nominal) return;
  ++time_steps_.irregular;
  if (time_steps_.lines.size() < 5) {
    time_steps_.lines.push_back(line);
    time_steps_.steps.push_back(step);
  }
}

void RecordingReader::AddTimeStep(double step) {
  constexpr size_t kNominalFrom = 64;
  if (time_steps_.nominal > 0.0) return CheckTimeStep(step, line_number_);
  if (step > 0.0) early_steps_.emplace_back(step, line_number_);
  if (early_steps_.size() < kNominalFrom && step >= 0.0) return;
  // the median of the first steps (called with a negative step at the end)
  if (early_steps_.empty()) return;
  std::vector<double> sorted;
  for (const auto& [s, unused] : early_steps_) sorted.push_back(s);
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  time_steps_.nominal = sorted[sorted.size() / 2];
  for (const auto& [s, at] : early_steps_) CheckTimeStep(s, at);
  early_steps_.clear();
}

std::vector<int> RecordingReader::IncreasingSensors() const {
  std::vector<int> sensors;
  if (samples_ < 3) return sensors;
  for (size_t s = 0; s < increasing_.size(); ++s) {
    if (increasing_[s]) sensors.push_back(static_cast<int>(s));
  }
  return sensors;
}

bool RecordingReader::Next(std::vector<double>* values, double* time) {
  if (!NextDataLine(in_, &line_, &line_number_, name_)) {
    if (in_.bad()) throw InputError(name_, line_number_, 0, "read error");
    if (samples_ == 0) {
      throw InputError(name_, line_number_, 0, "header only: the file has no samples");
    }
    // settles the nominal step of a recording of fewer than 65 samples
    if (has_time() && time_steps_.nominal == 0.0) AddTimeStep(-1.0);
    return false;
  }
  const std::vector<std::string> cells = Cells(line_, name_, line_number_);
  CheckCellCount(cells, columns_, name_, line_number_);
  if (has_time()) {
    const double t = ParseCell(cells[time_column_], name_, line_number_,
                               static_cast<int>(time_column_ + 1), "time");
    if (samples_ > 0 && !(t > last_time_)) {
      throw InputError(name_, line_number_, static_cast<int>(time_column_ + 1),
                       "time " + Echo(cells[time_column_]) + " does not increase");
    }
    if (samples_ > 0) AddTimeStep(t - last_time_);
    last_time_ = t;
    if (time) *time = t;
  }
  values->resize(sensor_names_.size());
  for (size_t s = 0; s < sensor_names_.size(); ++s) {
    const size_t c = sensor_columns_[s];
    const double v = ParseCell(cells[c], name_, line_number_, static_cast<int>(c + 1),
                               "sensor " + sensor_names_[s]);
    if (samples_ > 0 && !(v > last_values_[s])) increasing_[s] = 0;
    last_values_[s] = v;
    (*values)[s] = v;
  }
  ++samples_;
  return true;
}

namespace {

// Every row of a reader, held in memory.
Recording ReadAll(RecordingReader& reader) {
  Recording recording;
  recording.sensor_names = reader.sensor_names();
  recording.has_time = reader.has_time();
  std::vector<double> row;
  double t = 0.0;
  while (reader.Next(&row, &t)) {
    if (recording.has_time) recording.time.push_back(t);
    recording.samples.insert(recording.samples.end(), row.begin(), row.end());
  }
  return recording;
}

}  // namespace

Recording ReadRecordingCsv(std::istream& in, const std::string& name) {
  RecordingReader reader(in, name);
  return ReadAll(reader);
}

Recording ReadRecordingCsv(const std::string& path) {
  RecordingReader reader(path);  // opens the file, or standard input for "-"
  return ReadAll(reader);
}

SensorPositions ReadPositionsCsv(std::istream& in, const std::string& name) {
  std::string line;
  int64_t line_number = 0;
  if (!NextDataLine(in, &line, &line_number, name)) {
    throw InputError(name, 0, 0, "empty file: expected the header sensor,x,y[,z]");
  }
  const std::vector<std::string> header = Cells(line, name, line_number);
  RejectQuotedHeader(header, name, line_number);
  static const char* kAxes[] = {"x", "y", "z"};
  SensorPositions table;
  const bool labelled = header.size() >= 3 && (header.back() == "body" || header.back() == "part");
  if (labelled) table.label_column = header.back();
  const size_t axes = header.size() - (labelled ? 1 : 0);
  bool header_ok = axes >= 2 && axes <= 4 && header[0] == "sensor";
  for (size_t c = 1; header_ok && c < axes; ++c) header_ok = header[c] == kAxes[c - 1];
  if (!header_ok) {
    throw InputError(name, line_number, 0,
                     "expected the header sensor,x,y or sensor,x,y,z (and optionally ,body or "
                     ",part)");
  }
  const int dim = static_cast<int>(axes) - 1;
  std::vector<double> coordinates;
  std::unordered_set<std::string> seen;
  while (NextDataLine(in, &line, &line_number, name)) {
    const std::vector<std::string> cells = Cells(line, name, line_number);
    CheckCellCount(cells, header.size(), name, line_number);
    table.names.push_back(cells[0]);
    table.lines.push_back(line_number);
    for (int c = 0; c < dim; ++c) {
      coordinates.push_back(ParseCell(cells[c + 1], name, line_number, c + 2,
                                      "sensor " + Echo(cells[0]) + " " + header[c + 1]));
    }
    if (labelled) {
      if (cells.back().empty()) {
        throw InputError(name, line_number, static_cast<int>(cells.size()),
                         "sensor '" + Echo(cells[0]) + "' has an empty " + table.label_column);
      }
      table.labels.push_back(cells.back());
    }
    if (auto problem = SensorNameProblem(cells[0])) {
      throw InputError(name, line_number, 1,
                       "sensor name '" + ShownName(cells[0]) + "' " + *problem);
    }
    if (!seen.insert(cells[0]).second) {
      throw InputError(name, line_number, 1, "sensor '" + Echo(cells[0]) + "' is listed twice");
    }
  }
  if (table.names.empty()) throw InputError(name, line_number, 0, "header only: no sensors");
  table.positions = Matrix(static_cast<int>(table.names.size()), dim);
  table.positions.data = std::move(coordinates);
  return table;
}

SensorPositions ReadPositionsCsv(const std::string& path) {
  return WithFile(path, [](std::istream& in, const std::string& name) {
    return ReadPositionsCsv(in, name);
  });
}

Matrix MatchPositions(const SensorPositions& table, const std::vector<std::string>& sensor_names,
                      const std::string& file) {
  std::unordered_map<std::string, int> row_of;
  for (size_t r = 0; r < table.names.size(); ++r) row_of[table.names[r]] = static_cast<int>(r);
  const std::unordered_set<std::string> wanted(sensor_names.begin(), sensor_names.end());
  for (size_t r = 0; r < table.names.size(); ++r) {
    if (!wanted.count(table.names[r])) {
      throw InputError(file, table.lines[r], 1,
                       "sensor '" + Echo(table.names[r]) + "' is not in the recording");
    }
  }
  Matrix out(static_cast<int>(sensor_names.size()), table.positions.cols);
  for (size_t s = 0; s < sensor_names.size(); ++s) {
    const auto it = row_of.find(sensor_names[s]);
    if (it == row_of.end()) {
      throw InputError(file, 0, 0, "sensor '" + Echo(sensor_names[s]) + "' of the recording is missing");
    }
    for (int c = 0; c < out.cols; ++c) out(static_cast<int>(s), c) = table.positions(it->second, c);
  }
  return out;
}

void WritePositionsCsv(std::ostream& out, const std::vector<std::string>& names,
                       const Matrix& positions) {
  WritePositionsCsv(out, names, positions, "", {});
}

void WritePositionsCsv(std::ostream& out, const std::vector<std::string>& names,
                       const Matrix& positions, const std::string& label_column,
                       const std::vector<std::string>& labels) {
  static const char* kAxes[] = {"x", "y", "z"};
  out << "sensor";
  for (int c = 0; c < positions.cols; ++c) out << ',' << kAxes[c];
  if (!label_column.empty()) out << ',' << label_column;
  out << '\n';
  for (int r = 0; r < positions.rows; ++r) {
    out << names[r];
    for (int c = 0; c < positions.cols; ++c) out << ',' << FormatNumber(positions(r, c));
    if (!label_column.empty()) out << ',' << labels[static_cast<size_t>(r)];
    out << '\n';
  }
}

std::vector<std::string> MatchLabels(const SensorPositions& table,
                                     const std::vector<std::string>& sensor_names) {
  if (table.labels.empty()) return {};
  std::unordered_map<std::string, size_t> row_of;
  for (size_t r = 0; r < table.names.size(); ++r) row_of[table.names[r]] = r;
  std::vector<std::string> out;
  for (const std::string& name : sensor_names) out.push_back(table.labels[row_of.at(name)]);
  return out;
}

}  // namespace bodyschema
