// Number formatting and the error type every component shares.
#include "bodyschema/format.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <random>

#include "bodyschema/error.hpp"

namespace bodyschema {
namespace {

TEST(FormatNumber, ShortestFormWithTheGivenDigits) {
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_EQ(FormatNumber(0.25), "0.25");
  EXPECT_EQ(FormatNumber(1e-7), "1e-07");
  EXPECT_EQ(FormatNumber(12345.0), "12345");
  EXPECT_EQ(FormatNumber(2.0 / 3.0, 6), "0.666667");
  EXPECT_EQ(FormatNumber(-1.23456789012, 9), "-1.23456789");
}

// RoundToDigits(v, d) is by definition what FormatNumber(v, d) reads back as:
// checked against the standard library's parser on random values.
TEST(RoundToDigits, IsWhatTheFormattedTextReadsBackAs) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  for (int k = 0; k < 2000; ++k) {
    const double v = mantissa(rng) * std::pow(10.0, exponent(rng));
    for (int digits : {3, kReadingDigits, 9}) {
      const std::string text = FormatNumber(v, digits);
      double parsed = 0.0;
      std::from_chars(text.data(), text.data() + text.size(), parsed);
      EXPECT_EQ(RoundToDigits(v, digits), parsed) << text;
      EXPECT_LE(std::abs(parsed - v), std::abs(v) * std::pow(10.0, 1 - digits)) << text;
    }
  }
}

TEST(InputError, NamesFileLineAndColumnAsKnown) {
  EXPECT_STREQ(InputError("a.csv", 3, 4, "bad").what(), "a.csv:3:4: bad");
  EXPECT_STREQ(InputError("a.csv", 3, 0, "bad").what(), "a.csv:3: bad");
  EXPECT_STREQ(InputError("a.csv", 0, 0, "bad").what(), "a.csv: bad");
  const InputError e("f", 7, 2, "m");
  EXPECT_EQ(e.file(), "f");
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.column(), 2);
}

TEST(OptionError, CarriesTheFieldAndTheSentence) {
  const OptionError e("window", "window 1 must be >= 2");
  EXPECT_EQ(e.field(), "window");
  EXPECT_STREQ(e.what(), "window 1 must be >= 2");
}

}  // namespace
}  // namespace bodyschema

namespace bodyschema {
namespace {

TEST(EscapeXml, EscapesTheFiveSpecialCharacters) {
  EXPECT_EQ(EscapeXml("a\"b&c<d>e'f"), "a&quot;b&amp;c&lt;d&gt;e&apos;f");
  EXPECT_EQ(EscapeXml("plain/path.xml"), "plain/path.xml");
}

}  // namespace
}  // namespace bodyschema
