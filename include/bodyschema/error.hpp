// The two errors bodyschema throws at its edges: bad input (a file, a stream,
// a scenario) and a bad option. Shared by every component.
#ifndef BODYSCHEMA_ERROR_HPP_
#define BODYSCHEMA_ERROR_HPP_

#include <cstdint>
#include <stdexcept>
#include <string>

namespace bodyschema {

// Bad input at the edge of the program. what() is one line:
// "FILE:LINE:COLUMN: message", or "FILE:LINE: message", or "FILE: message".
// Lines and columns count from 1 (0 = not known); a CSV column is a field.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int64_t line, int column, const std::string& message);
  const std::string& file() const { return file_; }
  int64_t line() const { return line_; }
  int column() const { return column_; }

 private:
  std::string file_;
  int64_t line_;
  int column_;
};

// An option that breaks a constraint. `field()` is the option's name as
// spelled in its options struct (EstimatorOptions: "window", "max_lag",
// "stride", "rate", "dim", or "num_sensors" for a check against the data);
// what() is a sentence naming the value and the constraint, e.g.
// "window 1 must be >= 2".
class OptionError : public std::invalid_argument {
 public:
  OptionError(std::string field, const std::string& message)
      : std::invalid_argument(message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace bodyschema

#endif  // BODYSCHEMA_ERROR_HPP_
