// Hostile or odd input to the CSV readers: each case gets a clear one-line
// error, or is read as a person would expect.
#include <gtest/gtest.h>

#include <sstream>

#include "bodyschema/io.hpp"

namespace bodyschema {
namespace {

std::string HostileErrorOf(const std::string& text) {
  try {
    std::istringstream in(text);
    ReadRecordingCsv(in, "rec.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A stream that never ends and has no newline, like /dev/zero.
class EndlessStream : public std::streambuf {
 protected:
  int_type underflow() override {
    setg(buffer_, buffer_, buffer_ + sizeof buffer_);
    return 'x';
  }

 private:
  char buffer_[4096] = {};
};

TEST(HostileInput, EndlessLineIsRefusedWithoutEatingTheMemory) {
  EndlessStream endless;
  std::istream in(&endless);
  try {
    ReadRecordingCsv(in, "/dev/zero");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/dev/zero:1: line longer than " + std::to_string(kMaxLineBytes) + " bytes");
  }
}

TEST(HostileInput, HugeCellIsRefusedAndEchoedShort) {
  const std::string huge(1000000, '7');
  const std::string message = HostileErrorOf("a,b\n1," + huge + "x\n");
  EXPECT_EQ(message.rfind("rec.csv:2:2: cell longer than 4096 bytes ('7777", 0), 0u) << message;
  EXPECT_LT(message.size(), 120u);
  // a long non-number below the cell limit is echoed short too
  const std::string long_word(3000, 'q');
  const std::string message2 = HostileErrorOf("a,b\n1," + long_word + "\n");
  EXPECT_EQ(message2, "rec.csv:2:2: '" + std::string(40, 'q') + "...' is not a number (sensor b)");
}

TEST(HostileInput, ByteOrderMarkIsDropped) {
  std::istringstream in("\xEF\xBB\xBFt,a,b\n0,1,2\n1,3,4\n");
  const Recording r = ReadRecordingCsv(in, "bom.csv");
  EXPECT_TRUE(r.has_time);
  EXPECT_EQ(r.sensor_names, (std::vector<std::string>{"a", "b"}));
}

TEST(HostileInput, TimeColumnNamesAreTtimeAndTheirCapitals) {
  for (const char* name : {"t", "T", "time", "Time"}) {
    std::istringstream in(std::string(name) + ",a,b\n0,1,2\n1,3,4\n");
    const Recording r = ReadRecordingCsv(in, "rec.csv");
    EXPECT_TRUE(r.has_time) << name;
    EXPECT_EQ(r.num_sensors(), 2) << name;
  }
}

TEST(HostileInput, QuotedHeaderSaysQuotingIsNotSupported) {
  EXPECT_EQ(HostileErrorOf("\"t\",\"a\",\"b\"\n0,1,2\n"),
            "rec.csv:1:1: quoted header cell \"t\": quoting is not supported");
  EXPECT_EQ(HostileErrorOf("t,a,'b'\n0,1,2\n"),
            "rec.csv:1:3: quoted header cell 'b': quoting is not supported");
  std::istringstream positions("\"sensor\",x,y\na,1,2\n");
  EXPECT_THROW(ReadPositionsCsv(positions, "p.csv"), InputError);
}

TEST(HostileInput, ExtremeButFiniteNumbersAreRead) {
  std::istringstream in("a,b\n1e308,-1e308\n-1e308,1e308\n1e-300,4.9e-324\n");
  const Recording r = ReadRecordingCsv(in, "rec.csv");
  EXPECT_EQ(r.samples[0], 1e308);
  EXPECT_EQ(r.samples[5], 4.9e-324);
}

}  // namespace
}  // namespace bodyschema
