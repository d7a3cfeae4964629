// Integer options for CLI11, parsed by hand. Included by main.cpp only (the
// one translation unit that includes CLI11).
#ifndef BODYSCHEMA_SRC_CLI_INTEGER_OPTIONS_HPP_
#define BODYSCHEMA_SRC_CLI_INTEGER_OPTIONS_HPP_

#include <CLI/CLI.hpp>
#include <functional>
#include <limits>
#include <list>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "cli/commands.hpp"
#include "cli/whole_integer.hpp"

namespace bodyschema::cli {

// `text` as a T, or UsageError naming the option: the whole text must be an
// integer within T's range (out-of-range values are refused, never clamped).
template <typename T>
T ParseInteger(const std::string& flag, const std::string& text) {
  const std::optional<T> value = WholeInteger<T>(text.rfind('+', 0) == 0 ? text.substr(1) : text);
  if (!value) {
    const std::string shown = text.size() <= 40 ? text : text.substr(0, 40) + "...";
    throw UsageError("option " + flag + " " + shown + ": not an integer in " +
                     std::to_string(std::numeric_limits<T>::min()) + ".." +
                     std::to_string(std::numeric_limits<T>::max()));
  }
  return *value;
}

// Integer options are taken as text and parsed by ParseInteger after CLI11 is
// done: CLI11 2.1 clamps out-of-range integers (99999999999999999999 becomes
// INT64_MAX) and wraps negative ones into unsigned (-1 becomes 2^64 - 1).
class IntegerOptions {
  template <typename T>
  struct ValueOf {
    using type = T;
  };
  template <typename T>
  struct ValueOf<std::optional<T>> {
    using type = T;
  };
  template <typename T>
  using Value = typename ValueOf<T>::type;

 public:
  // `target` is an integer (its value shown as the default) or an optional one.
  template <typename Target>
  CLI::Option* Add(CLI::App* command, const std::string& names, Target* target,
                   const std::string& help) {
    std::string& text = texts_.emplace_back();
    const std::string flag = names.substr(0, names.find(','));
    parsers_.push_back([&text, flag, target] {
      if (!text.empty()) *target = ParseInteger<Value<Target>>(flag, text);
    });
    CLI::Option* option = command->add_option(names, text, help)->type_name("INT");
    if constexpr (std::is_integral_v<Target>) option->default_str(std::to_string(*target));
    return option;
  }
  // Throws UsageError on the first bad value.
  void ParseAll() const {
    for (const auto& parse : parsers_) parse();
  }

 private:
  std::list<std::string> texts_;  // stable addresses for CLI11
  std::vector<std::function<void()>> parsers_;
};

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_INTEGER_OPTIONS_HPP_
