// One table per enum gives its names on the command line, in files and in
// Python, its parser, and the list of choices that messages and --help quote,
// so a new value is added in one place.
//
// Example:
//   inline constexpr EnumName<Colour> kColourNames[] = {{Colour::kRed, "red"},
//                                                       {Colour::kBlue, "blue"}};
//   ParseEnum(kColourNames, "blue")  // Colour::kBlue; std::nullopt for "green"
//   EnumChoices(kColourNames)        // "red or blue"
#ifndef BODYSCHEMA_ENUM_TABLE_HPP_
#define BODYSCHEMA_ENUM_TABLE_HPP_

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bodyschema {

template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

// The value named `name` exactly (case matters), or nullopt.
template <typename Enum, size_t N>
std::optional<Enum> ParseEnum(const EnumName<Enum> (&table)[N], std::string_view name) {
  for (const EnumName<Enum>& entry : table) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

// The name of `value`; "" for a value the table lacks (none should).
template <typename Enum, size_t N>
const char* EnumNameOf(const EnumName<Enum> (&table)[N], Enum value) {
  for (const EnumName<Enum>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "";
}

// The names, in the table's order (the choices "did you mean" picks from).
template <typename Enum, size_t N>
std::vector<std::string> EnumNames(const EnumName<Enum> (&table)[N]) {
  std::vector<std::string> names;
  for (const EnumName<Enum>& entry : table) names.push_back(entry.name);
  return names;
}

// "a, b or c", in the table's order.
template <typename Enum, size_t N>
std::string EnumChoices(const EnumName<Enum> (&table)[N]) {
  std::string text;
  for (size_t k = 0; k < N; ++k) {
    text += k == 0 ? "" : k + 1 == N ? " or " : ", ";
    text += table[k].name;
  }
  return text;
}

}  // namespace bodyschema

#endif  // BODYSCHEMA_ENUM_TABLE_HPP_
