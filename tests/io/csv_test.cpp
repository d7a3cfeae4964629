// Recording and positions CSV: what is accepted, and where errors point.
#include <gtest/gtest.h>

#include <sstream>

#include "bodyschema/io.hpp"

namespace bodyschema {
namespace {

Recording ParseRecording(const std::string& text) {
  std::istringstream in(text);
  return ReadRecordingCsv(in, "rec.csv");
}

// The one-line message for bad `text`, or "" if it parsed.
std::string RecordingErrorOf(const std::string& text) {
  try {
    ParseRecording(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RecordingCsv, ReadsTimeColumnCommentsAndBlankLines) {
  const Recording r = ParseRecording(
      "# a comment\n"
      "time,left,right\r\n"
      "0.0, 1.5 ,2\n"
      "\n"
      "# another\n"
      "0.064,+3,-4e-1\n");
  ASSERT_TRUE(r.has_time);
  EXPECT_EQ(r.sensor_names, (std::vector<std::string>{"left", "right"}));
  EXPECT_EQ(r.num_samples(), 2);
  EXPECT_EQ(r.time, (std::vector<double>{0.0, 0.064}));
  EXPECT_EQ(r.samples, (std::vector<double>{1.5, 2.0, 3.0, -0.4}));
}

TEST(RecordingCsv, WithoutTimeEveryColumnIsASensor) {
  const Recording r = ParseRecording("a,b,c\n1,2,3\n");
  EXPECT_FALSE(r.has_time);
  EXPECT_EQ(r.num_sensors(), 3);
  EXPECT_EQ(ParseRecording("t,a\n0,1\n").num_sensors(), 1);
}

TEST(RecordingCsv, ErrorsNameFileLineAndColumn) {
  struct Case {
    std::string text;
    std::string message;
  };
  const Case cases[] = {
      {"", "rec.csv: empty file"},
      {"# only a comment\n\n", "rec.csv: empty file"},
      {"t,a,b\n", "rec.csv:1: header only"},
      {"t\n0\n", "rec.csv:1: the header names no sensor column"},
      {"t,a,b\n0,1,2\n1,3\n", "rec.csv:3: too few cells: 2 where the header has 3"},
      {"t,a,b\n0,1,2,5\n", "rec.csv:2: too many cells: 4 where the header has 3"},
      {"t,a,b\n0,1,x2\n", "rec.csv:2:3: 'x2' is not a number (sensor b)"},
      {"t,a,b\n0,1,2\n1,,2\n", "rec.csv:3:2: empty cell (sensor a)"},
      {"t,a,b\n0,nan,2\n", "rec.csv:2:2: 'nan' is NaN or infinite"},
      {"t,a,b\n0,1,-inf\n", "rec.csv:2:3: '-inf' is NaN or infinite"},
      {"t,a,b\n0,1,1e999\n", "rec.csv:2:3: number '1e999' is out of range"},
      {"t,a,a\n", "rec.csv:1:3: duplicate sensor name 'a' (also column 2)"},
      {"t,a,\n", "rec.csv:1:3: empty sensor name"},
      {"t,a\n0,1\n0,2\n", "rec.csv:3:1: time 0 does not increase"},
      {"t,a\nzero,1\n", "rec.csv:2:1: 'zero' is not a number (time)"},
  };
  for (const Case& c : cases) {
    const std::string message = RecordingErrorOf(c.text);
    EXPECT_EQ(message.rfind(c.message, 0), 0u) << "input:\n" << c.text << "got: " << message;
  }
}

TEST(RecordingCsv, MissingFileIsAnInputError) {
  try {
    ReadRecordingCsv("/nonexistent/dir/rec.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/dir/rec.csv: cannot open file");
  }
}

TEST(PositionsCsv, ReadsAndMatchesByName) {
  std::istringstream in("sensor,x,y\nb,1,2\na,3,4\n");
  const SensorPositions table = ReadPositionsCsv(in, "truth.csv");
  EXPECT_EQ(table.lines, (std::vector<int64_t>{2, 3}));
  const Matrix m = MatchPositions(table, {"a", "b"}, "truth.csv");
  EXPECT_EQ(m.data, (std::vector<double>{3, 4, 1, 2}));
}

TEST(PositionsCsv, Errors) {
  auto error_of = [](const std::string& text, const std::vector<std::string>& names) {
    try {
      std::istringstream in(text);
      MatchPositions(ReadPositionsCsv(in, "truth.csv"), names, "truth.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of("sensor,x,y\na,1,2\n", {"a", "b"}),
            "truth.csv: sensor 'b' of the recording is missing");
  EXPECT_EQ(error_of("sensor,x,y\na,1,2\nb,0,0\nc,5,5\n", {"a", "b"}),
            "truth.csv:4:1: sensor 'c' is not in the recording");
  EXPECT_EQ(error_of("name,x,y\n", {"a"}),
            "truth.csv:1: expected the header sensor,x,y or sensor,x,y,z (and optionally ,body or "
            ",part)");
  EXPECT_EQ(error_of("sensor,body\na,head\n", {"a"}),
            "truth.csv:1: expected the header sensor,x,y or sensor,x,y,z (and optionally ,body or "
            ",part)");
  EXPECT_EQ(error_of("sensor,x,y,body\na,1,2,head\nb,3,4,\n", {"a", "b"}),
            "truth.csv:3:4: sensor 'b' has an empty body");
  EXPECT_EQ(error_of("sensor,x,y,z,body\na,1,2,3\n", {"a"}),
            "truth.csv:2: too few cells: 4 where the header has 5");
  EXPECT_EQ(error_of("sensor,x,y\na,1,2\na,3,4\n", {"a"}),
            "truth.csv:3:1: sensor 'a' is listed twice");
  EXPECT_EQ(error_of("sensor,x,y\na,1,q\n", {"a"}),
            "truth.csv:2:3: 'q' is not a number (sensor a y)");
  EXPECT_EQ(error_of("sensor,x,y,z\na,1,2\n", {"a"}),
            "truth.csv:2: too few cells: 3 where the header has 4");
  EXPECT_EQ(error_of("sensor,x,y\n", {"a"}), "truth.csv:1: header only: no sensors");
}

TEST(PositionsCsv, WriteThenReadRoundTrips) {
  Matrix p(2, 3);
  p.data = {0.1, -2.5, 1e-7, 3.0, 0.0, -0.0};
  std::ostringstream out;
  WritePositionsCsv(out, {"s1", "s2"}, p);
  EXPECT_EQ(out.str(), "sensor,x,y,z\ns1,0.1,-2.5,1e-07\ns2,3,0,0\n");
  std::istringstream in(out.str());
  const SensorPositions table = ReadPositionsCsv(in, "p.csv");
  EXPECT_EQ(table.positions.data, (std::vector<double>{0.1, -2.5, 1e-7, 3.0, 0.0, 0.0}));
  EXPECT_EQ(table.label_column, "");
  EXPECT_TRUE(table.labels.empty());
}

// A last column of bodies (a truth) or parts (an estimate): kept as labels,
// matched to the recording's order like the positions.
TEST(PositionsCsv, ABodyOrPartColumnIsReadAsLabels) {
  for (const std::string column : {"body", "part"}) {
    Matrix p(2, 2);
    p.data = {1, 2, 3, 4};
    std::ostringstream out;
    WritePositionsCsv(out, {"s1", "s2"}, p, column, {"torso", "head"});
    EXPECT_EQ(out.str(), "sensor,x,y," + column + "\ns1,1,2,torso\ns2,3,4,head\n");
    std::istringstream in(out.str());
    const SensorPositions table = ReadPositionsCsv(in, "t.csv");
    EXPECT_EQ(table.label_column, column);
    EXPECT_EQ(table.positions.data, p.data);
    EXPECT_EQ(MatchLabels(table, {"s2", "s1"}), (std::vector<std::string>{"head", "torso"}));
    EXPECT_EQ(MatchPositions(table, {"s2", "s1"}, "t.csv").data, (std::vector<double>{3, 4, 1, 2}));
  }
}

}  // namespace
}  // namespace bodyschema
