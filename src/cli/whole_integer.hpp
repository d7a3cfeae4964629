// A command line's integers, parsed whole: the one rule every option and
// argument that takes an integer shares (integer_options.hpp, --shard,
// bench --pairs nearest K).
#ifndef BODYSCHEMA_SRC_CLI_WHOLE_INTEGER_HPP_
#define BODYSCHEMA_SRC_CLI_WHOLE_INTEGER_HPP_

#include <charconv>
#include <optional>
#include <string>
#include <system_error>

namespace bodyschema::cli {

// `text` as an Integer when all of it is one decimal integer within the
// type's range (no sign but '-', no spaces); else nullopt.
template <typename Integer>
std::optional<Integer> WholeInteger(const std::string& text) {
  Integer value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_WHOLE_INTEGER_HPP_
