// The rules of sensor names: what every output can hold and read back is
// allowed, anything else is refused with the reason, and messages show a name
// without its control bytes. The UTF-8 check against a slow reference.
#include "bodyschema/sensor_names.hpp"

#include <gtest/gtest.h>

#include <random>

namespace bodyschema {
namespace {

TEST(SensorNames, WhatEveryOutputCanHoldIsAllowed) {
  for (const std::string name : {"light0", "front_left", "a b", "a\"b", "x/y", "mic #3",
                                 "caf\xc3\xa9", "\xe6\x97\xa5\xe6\x9c\xac", "\xf0\x9f\xa4\x96",
                                 "<link>", "&amp;", "-"}) {
    EXPECT_EQ(SensorNameProblem(name), std::nullopt) << name;
  }
}

TEST(SensorNames, WhatWouldBreakAnOutputIsRefusedWithTheReason) {
  const std::pair<std::string, std::string> refused[] = {
      {"", "is empty"},
      {"#b", "begins with '#' (a comment in CSV)"},
      {"a,b", "holds a comma (the CSV separator)"},
      {"a\tb", "holds a tab (fields are separated by commas only)"},
      {"a\nb", "holds a control character"},
      {std::string("a\0b", 3), "holds a control character"},
      {"a\x7f", "holds a control character"},
      {"\xff", "is not valid UTF-8"},
      {"\xc0\xaf", "is not valid UTF-8"},          // an overlong '/'
      {"\xed\xa0\x80", "is not valid UTF-8"},      // a surrogate
      {"\xf4\x90\x80\x80", "is not valid UTF-8"},  // past U+10FFFF
      {"ab\xe2\x82", "is not valid UTF-8"},        // cut short
  };
  for (const auto& [name, reason] : refused) {
    EXPECT_EQ(SensorNameProblem(name), reason) << ShownName(name);
  }
}

// Valid UTF-8 by its definition: decode every code point, then check it.
bool ReferenceValidUtf8(const std::string& text) {
  size_t k = 0;
  while (k < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[k]);
    int extra = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    if (extra < 0 || k + extra + 1 > text.size()) return false;  // no lead byte, or cut short
    unsigned value = extra == 0 ? c : c & (0x3f >> extra);
    for (int e = 1; e <= extra; ++e) {
      const unsigned char d = static_cast<unsigned char>(text[k + e]);
      if ((d & 0xc0) != 0x80) return false;
      value = (value << 6) | (d & 0x3f);
    }
    const unsigned minimum[] = {0, 0x80, 0x800, 0x10000};
    if (value < minimum[extra] || value > 0x10ffff || (value >= 0xd800 && value <= 0xdfff)) {
      return false;
    }
    k += extra + 1;
  }
  return true;
}

TEST(SensorNames, TheUtf8CheckAgreesWithItsDefinitionOnRandomBytes) {
  std::mt19937 random(7);
  for (int trial = 0; trial < 200000; ++trial) {
    std::string name = "s";
    const int length = 1 + static_cast<int>(random() % 5);
    for (int k = 0; k < length; ++k) {
      // bytes that are neither control characters nor commas, '#' nor tabs
      name += static_cast<char>(0x80 + random() % 0x80);
      if (random() % 3 == 0) name += 'x';
    }
    const bool valid = ReferenceValidUtf8(name);
    EXPECT_EQ(SensorNameProblem(name) == std::nullopt, valid) << ShownName(name);
  }
}

TEST(SensorNames, ListsNameTheFirstProblemAndDuplicates) {
  EXPECT_EQ(SensorNamesProblem({"a", "b"}), std::nullopt);
  EXPECT_EQ(SensorNamesProblem({"a", "b", "a"}), "sensor 3 ('a') has the name of sensor 1");
  EXPECT_EQ(SensorNamesProblem({"a", "b,c"}),
            "sensor 2 ('b,c') holds a comma (the CSV separator)");
  EXPECT_EQ(SensorNamesProblem({"a\nb"}), "sensor 1 ('a\\x0ab') holds a control character");
}

TEST(SensorNames, ShownNamesHaveNoControlBytesAndAreShort) {
  EXPECT_EQ(ShownName("a\tb"), "a\\x09b");
  EXPECT_EQ(ShownName("caf\xc3\xa9"), "caf\xc3\xa9");
  EXPECT_EQ(ShownName("\xff" "a"), "\\xffa");
  EXPECT_EQ(ShownName(std::string(50, 'x')), std::string(40, 'x') + "...");
}

}  // namespace
}  // namespace bodyschema
