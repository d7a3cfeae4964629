// The recording writer: what it writes reads back as QuantiseReading says.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "bodyschema/io.hpp"

namespace bodyschema {
namespace {

TEST(RecordingWriter, ReadsBackAsTheQuantisedReadings) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss(0.3, 0.4);
  const std::vector<std::string> names = {"light0", "light1", "light2"};
  std::ostringstream out;
  RecordingWriter writer(out, names);
  std::vector<std::vector<double>> rows;
  for (int k = 0; k < 200; ++k) {
    rows.push_back({gauss(rng), gauss(rng), k == 5 ? 0.0 : gauss(rng)});
    writer.WriteRow(0.064 * k, rows.back());
  }
  std::istringstream in(out.str());
  const Recording recording = ReadRecordingCsv(in, "written");
  EXPECT_EQ(out.str().substr(0, out.str().find('\n')), "t,light0,light1,light2");
  ASSERT_TRUE(recording.has_time);
  EXPECT_EQ(recording.sensor_names, names);
  ASSERT_EQ(recording.num_samples(), 200);
  for (int k = 0; k < 200; ++k) {
    EXPECT_EQ(recording.time[k], RoundToDigits(0.064 * k, 9));
    for (int s = 0; s < 3; ++s) {
      EXPECT_EQ(recording.samples[k * 3 + s], RecordingWriter::QuantiseReading(rows[k][s]));
    }
  }
  EXPECT_EQ(RecordingWriter::FormatReading(0.123456789), "0.123457");
}

TEST(RecordingWriter, RefusesARowOfTheWrongSize) {
  std::ostringstream out;
  RecordingWriter writer(out, {"a", "b"});
  const double row[3] = {1, 2, 3};
  EXPECT_THROW(writer.WriteRow(0.0, row), std::invalid_argument);
}

// A header that would not read back as the same sensors is refused.
TEST(RecordingWriter, RefusesNamesTheReaderWouldMisread) {
  std::ostringstream out;
  EXPECT_THROW(RecordingWriter(out, {"a", "b,c"}), std::invalid_argument);
  EXPECT_THROW(RecordingWriter(out, {"a", "a"}), std::invalid_argument);
  EXPECT_THROW(RecordingWriter(out, {"a", "time"}), std::invalid_argument);
  EXPECT_EQ(out.str(), "");
}

}  // namespace
}  // namespace bodyschema
