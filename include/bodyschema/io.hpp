// File formats: recordings and sensor-position tables (CSV).
//
// Recording CSV: lines starting with '#' are comments and blank lines are
// skipped; a UTF-8 byte-order mark is dropped. The first other line is the
// header (unquoted: a quoted cell is an error). An optional first column
// named `t`, `T`, `time` or `Time` holds the time in seconds (strictly
// increasing); every other column is one sensor, named by its header cell.
// Then one row per sample, every cell a finite decimal number. Lines are at
// most kMaxLineBytes and cells kMaxCellBytes long; error messages quote at
// most 40 bytes of a cell.
//
// Arrival-time CSV: see ArrivalReader.
//
// Positions CSV: header `sensor,x,y` or `sensor,x,y,z` (`sensor,x` for 1D
// estimates), then one row per
// sensor: its name and coordinates (metres for truth files; arbitrary units
// for estimates).
#ifndef BODYSCHEMA_IO_HPP_
#define BODYSCHEMA_IO_HPP_

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "bodyschema/error.hpp"
#include "bodyschema/format.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

inline constexpr size_t kMaxLineBytes = size_t{1} << 22;  // 4 MiB
inline constexpr size_t kMaxCellBytes = 4096;

struct Recording {
  std::vector<std::string> sensor_names;
  bool has_time = false;
  std::vector<double> time;     // seconds, one per sample (when has_time)
  std::vector<double> samples;  // row-major: samples[row * num_sensors + s]
  int num_sensors() const { return static_cast<int>(sensor_names.size()); }
  int64_t num_samples() const {
    return sensor_names.empty() ? 0 : static_cast<int64_t>(samples.size() / sensor_names.size());
  }
};

// Reads a recording row by row, so memory does not grow with its length:
// the header when constructed, then one sample per Next(). The same format
// and the same errors as ReadRecordingCsv (which is built on it).
// True for the names a recording's first column takes as the time without
// --time-column: t, T, time or Time.
bool IsTimeColumnName(const std::string& name);

// Which column of a recording holds the time (any unit; it must increase).
struct TimeColumnChoice {
  enum class Mode {
    kAuto,   // the first column, when it is named t, T, time or Time
    kNamed,  // the column named `name`, wherever it is
    kNone,   // none: every column is a sensor
  };
  Mode mode = Mode::kAuto;
  std::string name;
};

// How regular the time column's steps are: the nominal step is the median
// of the first 64; a step more than half of it away from it is irregular
// (rows dropped, or a pause in the logging).
struct TimeSteps {
  double nominal = 0.0;            // 0 before two samples
  int64_t irregular = 0;           // steps far from the nominal one
  std::vector<int64_t> lines;      // the first 5 of them: the line of the step's later row
  std::vector<double> steps;       // and their sizes
};

class RecordingReader {
 public:
  // `path` "-" reads std::cin. Throws InputError (a missing file, a bad
  // header, a --time-column the header lacks).
  explicit RecordingReader(const std::string& path, const TimeColumnChoice& time = {});
  RecordingReader(std::istream& in, std::string name, const TimeColumnChoice& time = {});
  ~RecordingReader();
  RecordingReader(const RecordingReader&) = delete;

  const std::string& name() const { return name_; }  // "<stdin>" for "-"
  const std::vector<std::string>& sensor_names() const { return sensor_names_; }
  int num_sensors() const { return static_cast<int>(sensor_names_.size()); }
  bool has_time() const { return time_column_ != kNoColumn; }
  const std::string& time_name() const { return time_name_; }  // "" without one
  int64_t samples_read() const { return samples_; }
  // The time column's steps so far (complete once Next() returned false).
  const TimeSteps& time_steps() const { return time_steps_; }
  // The sensors whose values rose at every sample (at least 3 samples):
  // without a time column, likely a time by another name.
  std::vector<int> IncreasingSensors() const;

  // The next sample's values (num_sensors) and time (when has_time); false at
  // the end. Throws InputError for a bad row, or at the end when there was no
  // sample at all.
  bool Next(std::vector<double>* values, double* time = nullptr);

 private:
  static constexpr size_t kNoColumn = static_cast<size_t>(-1);
  void ReadHeader(const TimeColumnChoice& time);
  void AddTimeStep(double step);
  void CheckTimeStep(double step, int64_t line);
  std::unique_ptr<std::istream> owned_;
  std::istream& in_;
  std::string name_;
  std::vector<std::string> sensor_names_;
  std::vector<size_t> sensor_columns_;  // each sensor's column, from 0
  size_t time_column_ = kNoColumn;
  std::string time_name_;
  size_t columns_ = 0;
  int64_t line_number_ = 0, samples_ = 0;
  double last_time_ = 0.0;
  std::string line_;
  TimeSteps time_steps_;
  std::vector<std::pair<double, int64_t>> early_steps_;  // until the nominal step is known
  std::vector<double> last_values_;
  std::vector<uint8_t> increasing_;
};

// Reads a whole recording. `path` "-" reads `std::cin`. Throws InputError.
// num_samples() >= 1.
Recording ReadRecordingCsv(const std::string& path);
Recording ReadRecordingCsv(std::istream& in, const std::string& name);

// Arrival-time CSV (`estimate --format arrivals`): comments, blank lines, the
// byte-order mark and the limits as for recordings. The header names the
// sensors, after an optional first column `event` (a free-text label). Then
// one row per event: each cell the time at which that sensor saw the event
// (any unit, the same for all), or empty where it did not.
class ArrivalReader {
 public:
  // `path` "-" reads std::cin. Throws InputError (a missing file, a bad header).
  explicit ArrivalReader(const std::string& path);
  ArrivalReader(std::istream& in, std::string name);
  ~ArrivalReader();
  ArrivalReader(const ArrivalReader&) = delete;

  const std::string& name() const { return name_; }
  const std::vector<std::string>& sensor_names() const { return sensor_names_; }
  int num_sensors() const { return static_cast<int>(sensor_names_.size()); }
  bool has_event_column() const { return has_event_; }
  int64_t events_read() const { return events_; }
  int64_t line_number() const { return line_number_; }  // of the last row read
  int64_t header_line() const { return header_line_; }

  // The next event's times (num_sensors; NaN for an empty cell) and its label
  // (the `event` cell, else its 1-based row number); false at the end. Throws
  // InputError for a bad row, or at the end when there was no event at all.
  bool Next(std::vector<double>* times, std::string* event = nullptr);

 private:
  void ReadHeader();
  std::unique_ptr<std::istream> owned_;
  std::istream& in_;
  std::string name_;
  std::vector<std::string> sensor_names_;
  bool has_event_ = false;
  int64_t line_number_ = 0, header_line_ = 0, events_ = 0;
  std::string line_;
};

struct SensorPositions {
  std::vector<std::string> names;
  std::vector<int64_t> lines;  // the file line each sensor was read from
  Matrix positions;        // names.size() x (1, 2 or 3)
  // an optional last column `body` (simulate --truth of a robot of several
  // bodies) or `part` (estimate --parts -o): its name and one label per
  // sensor; "" and empty without one
  std::string label_column;
  std::vector<std::string> labels;
};

// Reads a positions table. Throws InputError.
SensorPositions ReadPositionsCsv(const std::string& path);
SensorPositions ReadPositionsCsv(std::istream& in, const std::string& name);

// Reorders `table` to follow `sensor_names`. Throws InputError naming the
// file if a sensor is missing from the table or the table names one the
// recording does not have.
Matrix MatchPositions(const SensorPositions& table,
                      const std::vector<std::string>& sensor_names,
                      const std::string& file);

// Writes the header and one `name,x[,y[,z]]` row per sensor, 9 significant
// digits.
void WritePositionsCsv(std::ostream& out, const std::vector<std::string>& names,
                       const Matrix& positions);
// The same with a last column `label_column` ("body" or "part"), one label per
// sensor.
void WritePositionsCsv(std::ostream& out, const std::vector<std::string>& names,
                       const Matrix& positions, const std::string& label_column,
                       const std::vector<std::string>& labels);
// The labels of `table` in the order of `sensor_names` (which MatchPositions
// has checked); empty when the table has none.
std::vector<std::string> MatchLabels(const SensorPositions& table,
                                     const std::vector<std::string>& sensor_names);

// Writes a recording: the header `t,<names>`, then one row per sample, the
// time with up to 9 significant digits and each reading with kReadingDigits
// (format.hpp). `simulate` writes its recordings with it, and the experiment
// feeds its estimator QuantiseReading(reading), the value such a file
// holds, so the two cannot drift apart.
class RecordingWriter {
 public:
  // Writes the header.
  RecordingWriter(std::ostream& out, const std::vector<std::string>& sensor_names);
  // One row: the time (s) and one reading per sensor.
  void WriteRow(double time, std::span<const double> readings);

  // The text of one reading in a recording, and the value it reads back as.
  static std::string FormatReading(double reading);
  static double QuantiseReading(double reading);

 private:
  std::ostream& out_;
  size_t num_sensors_;
  std::string line_;
};

}  // namespace bodyschema

#endif  // BODYSCHEMA_IO_HPP_
