// Sensor positions as CSV, JSON, YAML, URDF or an ODAS mics block.
#include "bodyschema/positions_formats.hpp"

#include <ostream>
#include <stdexcept>

#include "bodyschema/format.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/sensor_names.hpp"

namespace bodyschema {

namespace {

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The position padded to 3D (URDF and ODAS have no 2D form).
double Coordinate(const Matrix& positions, int row, int axis) {
  return axis < positions.cols ? positions(row, axis) : 0.0;
}

std::string Frame(const PositionsDocument& d) {
  const std::string frame = d.frame.empty()
                                ? "the schema's own: origin at the sensors' centroid, axes of the "
                                  "estimate, up to a rotation and a mirror image"
                                : d.frame;
  return frame + "; " + std::to_string(d.positions.cols) + "D";
}

void WriteJson(std::ostream& out, const PositionsDocument& d) {
  out << "{\n  \"units\": " << JsonString(d.units.name) << ",\n  \"metres\": "
      << (d.units.metres ? "true" : "false") << ",\n  \"dimensions\": " << d.positions.cols
      << ",\n  \"frame\": " << JsonString(Frame(d)) << ",\n  \"sensors\": [";
  for (int r = 0; r < d.positions.rows; ++r) {
    out << (r ? ",\n" : "\n") << "    {\"name\": " << JsonString(d.names[r]) << ", \"position\": [";
    for (int c = 0; c < d.positions.cols; ++c) {
      out << (c ? ", " : "") << FormatNumber(d.positions(r, c));
    }
    out << "]}";
  }
  out << "\n  ]\n}\n";
}

void WriteYaml(std::ostream& out, const PositionsDocument& d) {
  out << "units: " << JsonString(d.units.name) << "\nmetres: " << (d.units.metres ? "true" : "false")
      << "\ndimensions: " << d.positions.cols << "\nframe: " << JsonString(Frame(d))
      << "\nsensors:\n";
  for (int r = 0; r < d.positions.rows; ++r) {
    out << "  - name: " << JsonString(d.names[r]) << "\n    position: [";
    for (int c = 0; c < d.positions.cols; ++c) {
      out << (c ? ", " : "") << FormatNumber(d.positions(r, c));
    }
    out << "]\n";
  }
}

// One link per sensor, fixed to the parent at its position (REP-103: metres).
void WriteUrdf(std::ostream& out, const PositionsDocument& d) {
  out << "<?xml version=\"1.0\"?>\n<!-- sensor positions from bodyschema, in metres; frame: "
      << EscapeXml(Frame(d)) << " -->\n<robot name=\"" << EscapeXml(d.robot_name) << "\">\n"
      << "  <link name=\"" << EscapeXml(d.parent_frame) << "\"/>\n";
  for (int r = 0; r < d.positions.rows; ++r) {
    const std::string link = EscapeXml(d.names[r]);
    out << "  <link name=\"" << link << "\"/>\n  <joint name=\"" << link
        << "_joint\" type=\"fixed\">\n    <parent link=\"" << EscapeXml(d.parent_frame)
        << "\"/>\n    <child link=\"" << link << "\"/>\n    <origin xyz=\"";
    for (int c = 0; c < 3; ++c) out << (c ? " " : "") << FormatNumber(Coordinate(d.positions, r, c));
    out << "\" rpy=\"0 0 0\"/>\n  </joint>\n";
  }
  out << "</robot>\n";
}

// The `mics` setting of an ODAS configuration (libconfig syntax).
void WriteOdas(std::ostream& out, const PositionsDocument& d) {
  out << "# ODAS microphone positions from bodyschema, in metres; frame: " << Frame(d)
      << ".\n# direction and angle are ODAS's directivity, not estimated: omnidirectional "
         "defaults.\nmics = (\n";
  for (int r = 0; r < d.positions.rows; ++r) {
    out << "    # " << d.names[r] << "\n    {\n        mu = ( ";
    for (int c = 0; c < 3; ++c) out << (c ? ", " : "") << FormatNumber(Coordinate(d.positions, r, c));
    out << " );\n        sigma2 = ( 0.0, 0.0, 0.0 );\n        direction = ( 0.0, 0.0, 1.0 );\n"
           "        angle = ( 80.0, 90.0 );\n    }"
        << (r + 1 < d.positions.rows ? "," : "") << "\n";
  }
  out << ");\n";
}

}  // namespace

bool ParsePositionsFormat(const std::string& name, PositionsFormat* format) {
  const auto parsed = ParseEnum(kPositionsFormatNames, name);
  if (parsed) *format = *parsed;
  return parsed.has_value();
}

std::string PositionsFormatName(PositionsFormat format) {
  return EnumNameOf(kPositionsFormatNames, format);
}

std::optional<PositionsFormat> PositionsFormatForPath(const std::string& path) {
  const size_t slash = path.rfind('/');
  const std::string file = slash == std::string::npos ? path : path.substr(slash + 1);
  if (file.find('.') == std::string::npos && file != "-") return PositionsFormat::kCsv;
  if (EndsWith(path, ".csv")) return PositionsFormat::kCsv;
  if (EndsWith(path, ".json")) return PositionsFormat::kJson;
  if (EndsWith(path, ".yaml") || EndsWith(path, ".yml")) return PositionsFormat::kYaml;
  if (EndsWith(path, ".urdf")) return PositionsFormat::kUrdf;
  if (EndsWith(path, ".cfg")) return PositionsFormat::kOdas;
  return std::nullopt;
}

bool FormatIsMetric(PositionsFormat format) {
  return format == PositionsFormat::kUrdf || format == PositionsFormat::kOdas;
}

std::optional<std::string> PositionsNamesProblem(PositionsFormat format,
                                                 const std::vector<std::string>& names,
                                                 const std::string& parent_frame) {
  if (auto problem = SensorNamesProblem(names)) return problem;
  if (format != PositionsFormat::kUrdf) return std::nullopt;
  const std::string frame = "the parent frame '" + ShownName(parent_frame) + "' ";
  if (auto problem = SensorNameProblem(parent_frame)) return frame + *problem;
  for (size_t k = 0; k < names.size(); ++k) {
    if (names[k] == parent_frame) {
      return frame + "is also sensor " + std::to_string(k + 1) +
             "'s name, and a URDF link cannot be its own parent";
    }
  }
  return std::nullopt;
}

void WritePositions(std::ostream& out, PositionsFormat format, const PositionsDocument& document) {
  if (FormatIsMetric(format) && !document.units.metres) {
    throw std::invalid_argument(PositionsFormatName(format) + " positions are in metres, but these are in " +
                                document.units.name);
  }
  if (auto problem = PositionsNamesProblem(format, document.names, document.parent_frame)) {
    throw std::invalid_argument(*problem);
  }
  switch (format) {
    case PositionsFormat::kCsv: WritePositionsCsv(out, document.names, document.positions); break;
    case PositionsFormat::kJson: WriteJson(out, document); break;
    case PositionsFormat::kYaml: WriteYaml(out, document); break;
    case PositionsFormat::kUrdf: WriteUrdf(out, document); break;
    case PositionsFormat::kOdas: WriteOdas(out, document); break;
  }
}

}  // namespace bodyschema
