// Arrival-time CSV files (io.hpp, ArrivalReader).
#include <cmath>
#include <iostream>
#include <limits>

#include "bodyschema/io.hpp"
#include "io/csv_cells.hpp"

namespace bodyschema {

ArrivalReader::ArrivalReader(std::istream& in, std::string name)
    : in_(in), name_(std::move(name)) {
  ReadHeader();
}

ArrivalReader::ArrivalReader(const std::string& path)
    : owned_(csv::OpenInput(path)), in_(owned_ ? *owned_ : std::cin), name_(csv::InputName(path)) {
  ReadHeader();
}

ArrivalReader::~ArrivalReader() = default;

void ArrivalReader::ReadHeader() {
  std::string line;
  if (!csv::NextDataLine(in_, &line, &line_number_, name_)) {
    throw InputError(name_, 0, 0, "empty file: expected a header row of sensor names");
  }
  const std::vector<std::string> header = csv::Cells(line, name_, line_number_);
  csv::RejectQuotedHeader(header, name_, line_number_);
  has_event_ = header[0] == "event";
  const size_t first_sensor = has_event_ ? 1 : 0;
  sensor_names_.assign(header.begin() + first_sensor, header.end());
  if (sensor_names_.size() < 2) {
    throw InputError(name_, line_number_, 0,
                     "the header names " + std::to_string(sensor_names_.size()) +
                         " sensor column(s); arrival times need at least two");
  }
  csv::CheckNames(sensor_names_, first_sensor, name_, line_number_);
  header_line_ = line_number_;
}

bool ArrivalReader::Next(std::vector<double>* times, std::string* event) {
  if (!csv::NextDataLine(in_, &line_, &line_number_, name_)) {
    if (in_.bad()) throw InputError(name_, line_number_, 0, "read error");
    if (events_ == 0) throw InputError(name_, line_number_, 0, "header only: the file has no events");
    return false;
  }
  const std::vector<std::string> cells = csv::Cells(line_, name_, line_number_);
  const size_t first_sensor = has_event_ ? 1 : 0;
  csv::CheckCellCount(cells, first_sensor + sensor_names_.size(), name_, line_number_);
  times->resize(sensor_names_.size());
  for (size_t s = 0; s < sensor_names_.size(); ++s) {
    const std::string& cell = cells[first_sensor + s];
    const int column = static_cast<int>(first_sensor + s + 1);
    (*times)[s] = cell.empty() ? std::numeric_limits<double>::quiet_NaN()
                               : csv::ParseCell(cell, name_, line_number_, column,
                                                "sensor " + sensor_names_[s],
                                                "leave the cell empty where a sensor did not "
                                                "see the event");
  }
  ++events_;
  if (event) *event = has_event_ ? cells[0] : std::to_string(events_);
  return true;
}

}  // namespace bodyschema
