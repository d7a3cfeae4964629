// A command-line option whose value is one of an enum's names: parsed by the
// enum's table, refused with the table's list of choices.
#ifndef BODYSCHEMA_SRC_CLI_CHOICES_HPP_
#define BODYSCHEMA_SRC_CLI_CHOICES_HPP_

#include <optional>
#include <string>

#include "bodyschema/enum_table.hpp"
#include "bodyschema/nearest_name.hpp"
#include "cli/commands.hpp"

namespace bodyschema::cli {

// "option --method robst: must be paper or robust (did you mean 'robust'?)"
template <typename Enum, size_t N>
UsageError UnknownChoice(const EnumName<Enum> (&table)[N], const std::string& flag,
                         const std::string& text) {
  return UsageError("option " + flag + " " + text + ": must be " + EnumChoices(table) +
                    DidYouMean(text, EnumNames(table)));
}

// nullopt for an empty `text` (the option not given); throws UnknownChoice's
// UsageError for a name the table lacks.
template <typename Enum, size_t N>
std::optional<Enum> ParseChoice(const EnumName<Enum> (&table)[N], const std::string& flag,
                                const std::string& text) {
  if (text.empty()) return std::nullopt;
  const std::optional<Enum> parsed = ParseEnum(table, text);
  if (!parsed) throw UnknownChoice(table, flag, text);
  return parsed;
}

// The same for an option that always has a value (its default): an empty
// `text` is refused too.
template <typename Enum, size_t N>
Enum RequireChoice(const EnumName<Enum> (&table)[N], const std::string& flag,
                   const std::string& text) {
  const std::optional<Enum> parsed = ParseEnum(table, text);
  if (!parsed) throw UnknownChoice(table, flag, text);
  return *parsed;
}

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_CHOICES_HPP_
