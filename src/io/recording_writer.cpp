// The recording writer: one place that decides what a reading looks like in
// a file.
#include <ostream>
#include <stdexcept>

#include "bodyschema/io.hpp"
#include "bodyschema/sensor_names.hpp"

namespace bodyschema {

RecordingWriter::RecordingWriter(std::ostream& out, const std::vector<std::string>& sensor_names)
    : out_(out), num_sensors_(sensor_names.size()) {
  if (auto problem = SensorNamesProblem(sensor_names)) {
    throw std::invalid_argument("RecordingWriter: " + *problem);
  }
  for (const std::string& name : sensor_names) {
    if (IsTimeColumnName(name)) {
      throw std::invalid_argument("RecordingWriter: a sensor named '" + name +
                                  "' would read back as the time column");
    }
  }
  out_ << "t";
  for (const std::string& name : sensor_names) out_ << ',' << name;
  out_ << '\n';
}

void RecordingWriter::WriteRow(double time, std::span<const double> readings) {
  if (readings.size() != num_sensors_) {
    throw std::invalid_argument("RecordingWriter: expected " + std::to_string(num_sensors_) +
                                " readings, got " + std::to_string(readings.size()));
  }
  line_ = FormatNumber(time);
  for (double v : readings) line_ += ',' + FormatReading(v);
  line_ += '\n';
  out_ << line_;
}

std::string RecordingWriter::FormatReading(double reading) {
  return FormatNumber(reading, kReadingDigits);
}

double RecordingWriter::QuantiseReading(double reading) {
  return RoundToDigits(reading, kReadingDigits);
}

}  // namespace bodyschema
