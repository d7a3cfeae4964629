// Recording and positions CSV files.
#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "bodyschema/io.hpp"

namespace bodyschema {

namespace {

std::string Trim(std::string_view s) {
  size_t begin = 0, end = s.size();
  while (begin < end && (s[begin] == ' ' || s[begin] == '\t')) ++begin;
  while (end > begin && (s[end - 1] == ' ' || s[end - 1] == '\t' || s[end - 1] == '\r')) --end;
  return std::string(s.substr(begin, end - begin));
}

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    if (comma == std::string::npos) {
      cells.push_back(Trim(std::string_view(line).substr(start)));
      return cells;
    }
    cells.push_back(Trim(std::string_view(line).substr(start, comma - start)));
    start = comma + 1;
  }
}

// One line (without its '\n') of at most kMaxLineBytes; false at the end of
// the input. A longer line is an error, so endless input without a newline
// (/dev/zero) cannot eat the memory.
bool ReadLine(std::istream& in, std::string* line, const std::string& file, int64_t line_number) {
  line->clear();
  std::streambuf* buffer = in.rdbuf();
  for (int c = buffer->sbumpc();; c = buffer->sbumpc()) {
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      return !line->empty();
    }
    if (c == '\n') return true;
    if (line->size() >= kMaxLineBytes) {
      throw InputError(file, line_number, 0,
                       "line longer than " + std::to_string(kMaxLineBytes) + " bytes");
    }
    line->push_back(static_cast<char>(c));
  }
}

// Reads the next line that is neither blank nor a comment. A UTF-8 byte-order
// mark at the start of the file is dropped.
bool NextDataLine(std::istream& in, std::string* line, int64_t* line_number,
                  const std::string& file) {
  while (ReadLine(in, line, file, *line_number + 1)) {
    ++*line_number;
    if (*line_number == 1 && line->rfind("\xEF\xBB\xBF", 0) == 0) line->erase(0, 3);
    const std::string trimmed = Trim(*line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    return true;
  }
  return false;
}

// A cell as an error message quotes it: at most 40 bytes of it.
std::string Echo(const std::string& cell) {
  constexpr size_t kShown = 40;
  return cell.size() <= kShown ? cell : cell.substr(0, kShown) + "...";
}

// Every cell at most kMaxCellBytes long.
void CheckCellLengths(const std::vector<std::string>& cells, const std::string& file,
                      int64_t line) {
  for (size_t k = 0; k < cells.size(); ++k) {
    if (cells[k].size() > kMaxCellBytes) {
      throw InputError(file, line, static_cast<int>(k + 1),
                       "cell longer than " + std::to_string(kMaxCellBytes) + " bytes ('" +
                           Echo(cells[k]) + "')");
    }
  }
}

// The cells of a data line, checked for their length.
std::vector<std::string> Cells(const std::string& line, const std::string& file, int64_t number) {
  std::vector<std::string> cells = SplitCells(line);
  CheckCellLengths(cells, file, number);
  return cells;
}

// A header cell in quotes: the reader does not unquote, so say so.
void RejectQuotedHeader(const std::vector<std::string>& header, const std::string& file,
                        int64_t line) {
  for (size_t k = 0; k < header.size(); ++k) {
    const std::string& cell = header[k];
    if (!cell.empty() && (cell.front() == '"' || cell.front() == '\'')) {
      throw InputError(file, line, static_cast<int>(k + 1),
                       "quoted header cell " + Echo(cell) + ": quoting is not supported");
    }
  }
}

// A finite decimal number, or InputError naming the place.
double ParseCell(const std::string& cell, const std::string& file, int64_t line, int column,
                 const std::string& what) {
  if (cell.empty()) throw InputError(file, line, column, "empty cell (" + what + ")");
  const char* begin = cell.data();
  const char* end = cell.data() + cell.size();
  if (*begin == '+') ++begin;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range) {
    throw InputError(file, line, column, "number '" + Echo(cell) + "' is out of range (" + what + ")");
  }
  if (ec != std::errc() || ptr != end) {
    throw InputError(file, line, column, "'" + Echo(cell) + "' is not a number (" + what + ")");
  }
  if (!std::isfinite(value)) {
    throw InputError(file, line, column,
                     "'" + Echo(cell) + "' is NaN or infinite; gaps are not supported (" + what + ")");
  }
  return value;
}

void CheckCellCount(const std::vector<std::string>& cells, size_t expected,
                    const std::string& file, int64_t line) {
  if (cells.size() != expected) {
    throw InputError(file, line, 0,
                     std::string(cells.size() < expected ? "too few" : "too many") + " cells: " +
                         std::to_string(cells.size()) + " where the header has " +
                         std::to_string(expected));
  }
}

void CheckNames(const std::vector<std::string>& names, size_t first_column,
                const std::string& file, int64_t line) {
  std::unordered_map<std::string, size_t> seen;
  for (size_t k = 0; k < names.size(); ++k) {
    const int column = static_cast<int>(first_column + k + 1);
    if (names[k].empty()) throw InputError(file, line, column, "empty sensor name in the header");
    const auto [it, inserted] = seen.emplace(names[k], column);
    if (!inserted) {
      throw InputError(file, line, column,
                       "duplicate sensor name '" + Echo(names[k]) + "' (also column " +
                           std::to_string(it->second) + ")");
    }
  }
}

template <typename Reader>
auto WithFile(const std::string& path, Reader reader) {
  if (path == "-") return reader(std::cin, std::string("<stdin>"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, "cannot open file");
  return reader(in, path);
}

}  // namespace

RecordingReader::RecordingReader(std::istream& in, std::string name)
    : in_(in), name_(std::move(name)) {
  ReadHeader();
}

RecordingReader::RecordingReader(const std::string& path)
    : owned_(path == "-" ? nullptr : std::make_unique<std::ifstream>(path, std::ios::binary)),
      in_(owned_ ? static_cast<std::istream&>(*owned_) : std::cin),
      name_(path == "-" ? "<stdin>" : path) {
  if (owned_ && !*owned_) throw InputError(path, 0, 0, "cannot open file");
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
  bool header_ok = header.size() >= 2 && header.size() <= 4 && header[0] == "sensor";
  for (size_t c = 1; header_ok && c < header.size(); ++c) header_ok = header[c] == kAxes[c - 1];
  if (!header_ok) {
    throw InputError(name, line_number, 0, "expected the header sensor,x,y or sensor,x,y,z");
  }
  const int dim = static_cast<int>(header.size()) - 1;
  SensorPositions table;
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
  static const char* kAxes[] = {"x", "y", "z"};
  out << "sensor";
  for (int c = 0; c < positions.cols; ++c) out << ',' << kAxes[c];
  out << '\n';
  for (int r = 0; r < positions.rows; ++r) {
    out << names[r];
    for (int c = 0; c < positions.cols; ++c) out << ',' << FormatNumber(positions(r, c));
    out << '\n';
  }
}

}  // namespace bodyschema
