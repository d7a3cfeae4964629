// The cells of CSV lines (csv_cells.hpp).
#include "io/csv_cells.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <unordered_map>

#include "bodyschema/error.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/sensor_names.hpp"

namespace bodyschema::csv {

std::unique_ptr<std::istream> OpenInput(const std::string& path) {
  if (path == "-") return nullptr;
  auto in = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*in) throw InputError(path, 0, 0, "cannot open file");
  return in;
}

std::string InputName(const std::string& path) { return path == "-" ? "<stdin>" : path; }

std::string Trim(std::string_view s) {
  size_t begin = 0, end = s.size();
  while (begin < end && (s[begin] == ' ' || s[begin] == '\t')) ++begin;
  while (end > begin && (s[end - 1] == ' ' || s[end - 1] == '\t' || s[end - 1] == '\r')) --end;
  return std::string(s.substr(begin, end - begin));
}


namespace {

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

}  // namespace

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

std::string Echo(const std::string& cell) {
  constexpr size_t kShown = 40;
  return cell.size() <= kShown ? cell : cell.substr(0, kShown) + "...";
}

namespace {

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

}  // namespace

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
                 const std::string& what, const char* gap_hint) {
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
    // a file of another separator reads as one cell per line
    const bool other_separator = cell.find(';') != std::string::npos ||
                                 cell.find('\t') != std::string::npos;
    throw InputError(file, line, column,
                     "'" + Echo(cell) + "' is not a number (" + what + ")" +
                         (other_separator ? "; fields are separated by commas only" : ""));
  }
  if (!std::isfinite(value)) {
    throw InputError(file, line, column,
                     "'" + Echo(cell) + "' is NaN or infinite; " + gap_hint + " (" + what + ")");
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
    if (names[k].empty()) {
      throw InputError(file, line, column,
                       k + 1 == names.size() && k > 0
                           ? "empty sensor name in the header (a comma at the end of the line?)"
                           : "empty sensor name in the header");
    }
    if (auto problem = SensorNameProblem(names[k])) {
      throw InputError(file, line, column, "sensor name '" + ShownName(names[k]) + "' " + *problem);
    }
    const auto [it, inserted] = seen.emplace(names[k], column);
    if (!inserted) {
      throw InputError(file, line, column,
                       "duplicate sensor name '" + Echo(names[k]) + "' (also column " +
                           std::to_string(it->second) + ")");
    }
  }
}

}  // namespace bodyschema::csv
