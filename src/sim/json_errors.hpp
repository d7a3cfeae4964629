// JSON that does not parse, as the InputError every file of bodyschema's
// gives: the file, then the line and column of the offending byte.
#ifndef BODYSCHEMA_SRC_SIM_JSON_ERRORS_HPP_
#define BODYSCHEMA_SRC_SIM_JSON_ERRORS_HPP_

#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "bodyschema/error.hpp"

namespace bodyschema {

// 1-based line and column of a byte offset.
inline std::pair<int, int> LineColumn(const std::string& text, size_t offset) {
  int line = 1, column = 1;
  for (size_t k = 0; k < offset && k < text.size(); ++k) {
    if (text[k] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

// "FILE:LINE:COLUMN: invalid JSON: syntax error ..." for a parse error of `text`.
inline InputError JsonSyntaxError(const std::string& file, const std::string& text,
                                  const nlohmann::json::parse_error& e) {
  const auto [line, column] = LineColumn(text, e.byte > 0 ? e.byte - 1 : 0);
  std::string message = e.what();
  if (const size_t at = message.find("syntax error"); at != std::string::npos) {
    message = message.substr(at);
  }
  return InputError(file, line, column, "invalid JSON: " + message);
}

}  // namespace bodyschema

#endif  // BODYSCHEMA_SRC_SIM_JSON_ERRORS_HPP_
