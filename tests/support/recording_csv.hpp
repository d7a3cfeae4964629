// Recordings and positions tables as CSV text, for end-to-end tests: one
// writer, so every test feeds the binary the same format.
#ifndef BODYSCHEMA_TESTS_SUPPORT_RECORDING_CSV_HPP_
#define BODYSCHEMA_TESTS_SUPPORT_RECORDING_CSV_HPP_

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "bodyschema/format.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema::testing {

// "<prefix><first>", "<prefix><first + 1>", ... (n names).
inline std::vector<std::string> SensorNames(int n, const std::string& prefix = "s", int first = 1) {
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back(prefix + std::to_string(first + i));
  return names;
}

// Rows [begin, end) of row-major samples (names.size() per row) as a
// recording: a time column of row x time_step (none when time_step is 0),
// each value with up to `digits` significant digits.
inline std::string RecordingCsv(const std::vector<std::string>& names,
                                const std::vector<double>& rows, double time_step = 0.064,
                                int digits = 9, size_t begin = 0, size_t end = SIZE_MAX) {
  const size_t n = names.size();
  end = std::min(end, rows.size() / n);
  std::ostringstream out;
  if (time_step != 0.0) out << "t,";
  for (size_t i = 0; i < n; ++i) out << (i ? "," : "") << names[i];
  out << "\n";
  for (size_t t = begin; t < end; ++t) {
    if (time_step != 0.0) out << FormatNumber(static_cast<double>(t) * time_step) << ",";
    for (size_t i = 0; i < n; ++i) out << (i ? "," : "") << FormatNumber(rows[t * n + i], digits);
    out << "\n";
  }
  return out.str();
}

// A positions table (sensor,x,y[,z]), as `estimate -o` writes one.
inline std::string PositionsCsv(const std::vector<std::string>& names, const Matrix& positions) {
  std::ostringstream out;
  WritePositionsCsv(out, names, positions);
  return out.str();
}

}  // namespace bodyschema::testing

#endif  // BODYSCHEMA_TESTS_SUPPORT_RECORDING_CSV_HPP_
