// Sensor positions in the formats other tools read: CSV (the
// default), JSON, YAML, URDF and an ODAS `mics` block. docs/cli.md shows each.
//
// Frame: the schema's own, the one the estimate came out in: origin at the
// sensors' centroid, axes of the estimate (classical MDS: principal axes),
// known only up to a rotation and a mirror image. It is not the robot's
// base frame; URDF and ODAS users place it with one transform of their own.
#ifndef BODYSCHEMA_POSITIONS_FORMATS_HPP_
#define BODYSCHEMA_POSITIONS_FORMATS_HPP_

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "bodyschema/enum_table.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

enum class PositionsFormat { kCsv, kJson, kYaml, kUrdf, kOdas };

inline constexpr EnumName<PositionsFormat> kPositionsFormatNames[] = {
    {PositionsFormat::kCsv, "csv"},   {PositionsFormat::kJson, "json"},
    {PositionsFormat::kYaml, "yaml"}, {PositionsFormat::kUrdf, "urdf"},
    {PositionsFormat::kOdas, "odas"}};
// "csv", "json", "yaml", "urdf" or "odas"; false for anything else.
bool ParsePositionsFormat(const std::string& name, PositionsFormat* format);
std::string PositionsFormatName(PositionsFormat format);
// By extension: .csv, .json, .yaml or .yml, .urdf, .cfg (an ODAS config);
// a name without any extension (/dev/null) is CSV, as before formats
// existed; nullopt for any other extension and for "-" (standard output).
std::optional<PositionsFormat> PositionsFormatForPath(const std::string& path);
// URDF and ODAS positions are metres by definition.
bool FormatIsMetric(PositionsFormat format);

// What the numbers are.
struct PositionsUnits {
  std::string name = "TDOA samples";  // "m" for metres
  bool metres = false;
};

struct PositionsDocument {
  std::vector<std::string> names;  // one per row of positions
  Matrix positions;                // sensors x 1..3; 2D and 1D get z (and y) = 0 in URDF, ODAS
  PositionsUnits units;
  std::string parent_frame = "base_link";  // URDF: the link the sensors hang from
  // the frame the positions are in, as a sentence; "" for the estimate's own
  // (origin at the centroid, principal axes, up to a rotation and a mirror image)
  std::string frame;
  std::string robot_name = "bodyschema";   // URDF: the robot element's name
};

// Why these names cannot be written in `format`, or nothing: a sensor name
// that sensor_names.hpp refuses, or for URDF a parent frame that is empty,
// refused by the same rules, or a sensor's name too (a link would be its own
// parent). Checked by WritePositions; callers check it before the work.
std::optional<std::string> PositionsNamesProblem(PositionsFormat format,
                                                 const std::vector<std::string>& names,
                                                 const std::string& parent_frame);

// Writes `document` in `format`, numbers with up to 9 significant digits.
// std::invalid_argument for a metric format (URDF, ODAS) of non-metric
// positions, and for PositionsNamesProblem's problems.
void WritePositions(std::ostream& out, PositionsFormat format, const PositionsDocument& document);

}  // namespace bodyschema

#endif  // BODYSCHEMA_POSITIONS_FORMATS_HPP_
