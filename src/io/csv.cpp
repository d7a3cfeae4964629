// Recording and positions CSV files.
#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "bodyschema/io.hpp"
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

RecordingReader::RecordingReader(std::istream& in, std::string name)
    : in_(in), name_(std::move(name)) {
  ReadHeader();
}

RecordingReader::RecordingReader(const std::string& path)
    : owned_(OpenInput(path)), in_(owned_ ? *owned_ : std::cin), name_(InputName(path)) {
  ReadHeader();
}

void RecordingReader::ReadHeader() {
  std::string line;
  if (!NextDataLine(in_, &line, &line_number_, name_)) {
    throw InputError(name_, 0, 0, "empty file: expected a header row of sensor names");
  }
  const std::vector<std::string> header = Cells(line, name_, line_number_);
  RejectQuotedHeader(header, name_, line_number_);
  has_time_ = header[0] == "t" || header[0] == "T" || header[0] == "time" || header[0] == "Time";
  const size_t first_sensor = has_time_ ? 1 : 0;
  sensor_names_.assign(header.begin() + first_sensor, header.end());
  if (sensor_names_.empty()) {
    throw InputError(name_, line_number_, 0, "the header names no sensor column");
  }
  CheckNames(sensor_names_, first_sensor, name_, line_number_);
  columns_ = header.size();
}

RecordingReader::~RecordingReader() = default;

bool RecordingReader::Next(std::vector<double>* values, double* time) {
  if (!NextDataLine(in_, &line_, &line_number_, name_)) {
    if (in_.bad()) throw InputError(name_, line_number_, 0, "read error");
    if (samples_ == 0) {
      throw InputError(name_, line_number_, 0, "header only: the file has no samples");
    }
    return false;
  }
  const std::vector<std::string> cells = Cells(line_, name_, line_number_);
  CheckCellCount(cells, columns_, name_, line_number_);
  const size_t first_sensor = has_time_ ? 1 : 0;
  if (has_time_) {
    const double t = ParseCell(cells[0], name_, line_number_, 1, "time");
    if (samples_ > 0 && !(t > last_time_)) {
      throw InputError(name_, line_number_, 1, "time " + Echo(cells[0]) + " does not increase");
    }
    last_time_ = t;
    if (time) *time = t;
  }
  values->resize(sensor_names_.size());
  for (size_t s = 0; s < sensor_names_.size(); ++s) {
    const int column = static_cast<int>(first_sensor + s + 1);
    (*values)[s] = ParseCell(cells[first_sensor + s], name_, line_number_, column,
                             "sensor " + sensor_names_[s]);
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
      throw InputError(name, line_number, 1, "sensor name '" + ShownName(cells[0]) + "' " + *problem);
    }
    try {
      CheckNames(table.names, 0, name, line_number);
    } catch (const InputError&) {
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
