// Number formatting shared by every output: deterministic, locale-independent.
#ifndef BODYSCHEMA_FORMAT_HPP_
#define BODYSCHEMA_FORMAT_HPP_

#include <string>

namespace bodyschema {

// `value` with up to `digits` significant digits in its shortest form
// ("0.25", "1e-07", "12345"); 0 and -0 both print "0".
std::string FormatNumber(double value, int digits = 9);

// The value FormatNumber(value, digits) reads back as.
double RoundToDigits(double value, int digits);

// `text` safe inside XML or HTML text and attribute values: & < > " ' as
// entities.
std::string EscapeXml(const std::string& text);

// `text` as a JSON (and YAML double-quoted) string literal, quotes included:
// " and \ escaped, control characters as \u00XX.
std::string JsonString(const std::string& text);

// Significant digits of the sensor readings in the recordings bodyschema
// writes (see RecordingWriter in io.hpp).
inline constexpr int kReadingDigits = 6;

}  // namespace bodyschema

#endif  // BODYSCHEMA_FORMAT_HPP_
