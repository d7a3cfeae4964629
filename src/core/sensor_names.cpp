// The rules of sensor names (sensor_names.hpp).
#include "bodyschema/sensor_names.hpp"

#include <unordered_map>

namespace bodyschema {
namespace {

// The length of the UTF-8 sequence at `at`, or 0 where it is not one
// (overlong forms, surrogates and values past U+10FFFF included).
size_t Utf8SequenceLength(const std::string& text, size_t at) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(at);
  if (lead < 0x80) return 1;
  size_t length = 0;
  unsigned value = 0;
  if (lead >= 0xc2 && lead <= 0xdf) {
    length = 2, value = lead & 0x1f;
  } else if (lead >= 0xe0 && lead <= 0xef) {
    length = 3, value = lead & 0x0f;
  } else if (lead >= 0xf0 && lead <= 0xf4) {
    length = 4, value = lead & 0x07;
  } else {
    return 0;
  }
  if (at + length > text.size()) return 0;
  for (size_t k = 1; k < length; ++k) {
    if ((byte(at + k) & 0xc0) != 0x80) return 0;
    value = (value << 6) | (byte(at + k) & 0x3f);
  }
  const unsigned smallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (value < smallest[length] || value > 0x10ffff || (value >= 0xd800 && value <= 0xdfff)) {
    return 0;
  }
  return length;
}

}  // namespace

std::optional<std::string> SensorNameProblem(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name[0] == '#') return "begins with '#' (a comment in CSV)";
  for (size_t at = 0; at < name.size();) {
    const unsigned char c = static_cast<unsigned char>(name[at]);
    if (c == ',') return "holds a comma (the CSV separator)";
    if (c == '\t') return "holds a tab (fields are separated by commas only)";
    if (c < 0x20 || c == 0x7f) return "holds a control character";
    const size_t length = Utf8SequenceLength(name, at);
    if (length == 0) return "is not valid UTF-8";
    at += length;
  }
  return std::nullopt;
}

std::optional<std::string> SensorNamesProblem(const std::vector<std::string>& names) {
  std::unordered_map<std::string, size_t> seen;
  for (size_t k = 0; k < names.size(); ++k) {
    const std::string which =
        "sensor " + std::to_string(k + 1) + " ('" + ShownName(names[k]) + "') ";
    if (auto problem = SensorNameProblem(names[k])) return which + *problem;
    const auto [it, inserted] = seen.emplace(names[k], k);
    if (!inserted) return which + "has the name of sensor " + std::to_string(it->second + 1);
  }
  return std::nullopt;
}

std::string ShownName(const std::string& name) {
  static const char* kHex = "0123456789abcdef";
  constexpr size_t kShown = 40;
  std::string shown;
  for (size_t k = 0; k < name.size() && k < kShown;) {
    const unsigned char c = static_cast<unsigned char>(name[k]);
    const size_t length = Utf8SequenceLength(name, k);
    if (c < 0x20 || c == 0x7f || length == 0) {
      shown += "\\x";
      shown += kHex[c >> 4];
      shown += kHex[c & 15];
      ++k;
    } else {
      shown.append(name, k, length);
      k += length;
    }
  }
  return name.size() > kShown ? shown + "..." : shown;
}

}  // namespace bodyschema
