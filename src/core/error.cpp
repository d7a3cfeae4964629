#include "bodyschema/error.hpp"

namespace bodyschema {
namespace {

std::string Location(const std::string& file, int64_t line, int column) {
  std::string where = file;
  if (line > 0) where += ":" + std::to_string(line);
  if (line > 0 && column > 0) where += ":" + std::to_string(column);
  return where;
}

}  // namespace

InputError::InputError(const std::string& file, int64_t line, int column,
                       const std::string& message)
    : std::runtime_error(Location(file, line, column) + ": " + message),
      file_(file),
      line_(line),
      column_(column) {}

}  // namespace bodyschema
