// What a sensor's name may be, checked once for every way in (a recording's
// header, an arrival table, a saved state, Python) so that every output
// (CSV, JSON, YAML, URDF, ODAS, the state file) can hold it and read it back.
#ifndef BODYSCHEMA_SENSOR_NAMES_HPP_
#define BODYSCHEMA_SENSOR_NAMES_HPP_

#include <optional>
#include <string>
#include <vector>

namespace bodyschema {

// Why `name` cannot name a sensor, or nothing: it is empty, is not valid
// UTF-8, holds a control character (a tab, a newline, NUL), holds a comma
// (the CSV separator), or begins with '#' (a CSV comment). Quotes, spaces
// inside, non-ASCII letters and path-like text are fine: every output
// escapes them.
std::optional<std::string> SensorNameProblem(const std::string& name);

// The first problem of a list of names, as "sensor 3 ('a,b') holds a comma
// (the CSV separator)" or "sensor 5 ('x') has the name of sensor 2", or
// nothing.
std::optional<std::string> SensorNamesProblem(const std::vector<std::string>& names);

// A name shown in a message: at most 40 bytes, control characters as \xNN.
std::string ShownName(const std::string& name);

}  // namespace bodyschema

#endif  // BODYSCHEMA_SENSOR_NAMES_HPP_
