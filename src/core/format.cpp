#include "bodyschema/format.hpp"

#include <charconv>
#include <system_error>

namespace bodyschema {

std::string FormatNumber(double value, int digits) {
  if (value == 0.0) return "0";  // also folds -0
  char buffer[64];
  const auto [ptr, ec] =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, digits);
  if (ec != std::errc()) return "0";
  return std::string(buffer, ptr);
}

double RoundToDigits(double value, int digits) {
  const std::string text = FormatNumber(value, digits);
  double out = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), out);
  return out;
}

std::string EscapeXml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace bodyschema
