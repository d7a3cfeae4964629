// The state file: a round trip gives the very same state, and anything that is
// not a whole, intact file of this version is refused with a one-line error.
#include "bodyschema/state_file.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>

#include "bodyschema/error.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

SavedState SomeState() {
  const Matrix layout = testing::RandomLayout(5, 2, 81);
  EstimatorOptions options = EstimatorOptions::Khepera();
  options.rate = 0.0123;
  options.backend = LagSearchBackend::kReference;
  TdoaEstimator estimator(5, options);
  estimator.AddBlock(testing::SweepRecording(layout, 777, 4));
  return {estimator.state(), {"a", "b", "c", "d", "e"}};
}

void ExpectSameState(const EstimatorState& a, const EstimatorState& b) {
  EXPECT_EQ(a.options.window, b.options.window);
  EXPECT_EQ(a.options.max_lag, b.options.max_lag);
  EXPECT_EQ(a.options.stride, b.options.stride);
  EXPECT_EQ(a.options.rate, b.options.rate);
  EXPECT_EQ(a.options.dim, b.options.dim);
  EXPECT_EQ(a.options.backend, b.options.backend);
  EXPECT_EQ(a.options.mapper, b.options.mapper);
  EXPECT_EQ(a.num_sensors, b.num_sensors);
  EXPECT_EQ(a.ring, b.ring);
  EXPECT_EQ(a.ring_head, b.ring_head);
  EXPECT_EQ(a.samples_seen, b.samples_seen);
  EXPECT_EQ(a.updates, b.updates);
  EXPECT_EQ(a.tdoa_average, b.tdoa_average);
  EXPECT_EQ(a.correlation_average, b.correlation_average);
  EXPECT_EQ(a.valid_count, b.valid_count);
}

TEST(StateFile, RoundTripGivesTheSameStateAndTheSameBytes) {
  const SavedState saved = SomeState();
  const std::string bytes = SerializeState(saved);
  EXPECT_EQ(bytes.substr(0, 8), "BSSTATE\n");
  const SavedState back = ParseState(bytes, "s.bin");
  ExpectSameState(back.state, saved.state);
  EXPECT_EQ(back.sensor_names, saved.sensor_names);
  EXPECT_EQ(SerializeState(back), bytes);
  // and the estimator resumed from it goes on as the original
  TdoaEstimator resumed(back.state);
  EXPECT_EQ(resumed.Positions(), TdoaEstimator(saved.state).Positions());
}

TEST(StateFile, CandidatePairsComeBackAndTheEstimatorGoesOnAsBefore) {
  const Matrix layout = testing::RandomLayout(9, 2, 82);
  EstimatorOptions options = EstimatorOptions::Khepera();
  options.nearest_pairs = 3;
  TdoaEstimator estimator(9, options);
  const std::vector<double> rows = testing::SweepRecording(layout, 900, 5);
  estimator.AddBlock(std::span(rows).first(9 * 600));
  const SavedState saved{estimator.state(), {"a", "b", "c", "d", "e", "f", "g", "h", "i"}};
  ASSERT_GT(saved.state.candidate_count, 0);
  const SavedState back = ParseState(SerializeState(saved), "s.bin");
  EXPECT_EQ(back.state.options.nearest_pairs, 3);
  EXPECT_EQ(back.state.options.mapper, MapperKind::kSparseSmacof);
  EXPECT_EQ(back.state.candidate_first, saved.state.candidate_first);
  EXPECT_EQ(back.state.candidate_second, saved.state.candidate_second);
  EXPECT_EQ(back.state.candidate_count, saved.state.candidate_count);
  TdoaEstimator resumed(back.state);
  resumed.AddBlock(std::span(rows).subspan(9 * 600));
  estimator.AddBlock(std::span(rows).subspan(9 * 600));
  EXPECT_EQ(resumed.Positions(), estimator.Positions());
  EXPECT_EQ(SerializeState({resumed.state(), saved.sensor_names}),
            SerializeState({estimator.state(), saved.sensor_names}));
}

// The fused method's smoothing and its activity's window, each its own
// (version 8), come back, and the resumed estimator goes on as the original.
TEST(StateFile, TheSmoothingAndTheActivityWindowComeBackEachItsOwn) {
  const Matrix layout = testing::RandomLayout(6, 2, 83);
  EstimatorOptions options = EstimatorOptions::Khepera();
  options.method = EstimatorMethod::kFused;
  options.activity_window = 4;
  TdoaEstimator estimator(6, options);
  const std::vector<double> rows = testing::SweepRecording(layout, 900, 5);
  estimator.AddBlock(std::span(rows).first(6 * 600));
  const SavedState saved{estimator.state(), {"a", "b", "c", "d", "e", "f"}};
  const SavedState back = ParseState(SerializeState(saved), "s.bin");
  EXPECT_EQ(back.state.options.smoothing, 3);
  EXPECT_EQ(back.state.options.activity_window, 4);
  EXPECT_EQ(back.state.activity_count, saved.state.activity_count);
  TdoaEstimator resumed(back.state);
  resumed.AddBlock(std::span(rows).subspan(6 * 600));
  estimator.AddBlock(std::span(rows).subspan(6 * 600));
  EXPECT_EQ(SerializeState({resumed.state(), saved.sensor_names}),
            SerializeState({estimator.state(), saved.sensor_names}));
}

std::string StateErrorOf(const std::string& bytes) {
  try {
    ParseState(bytes, "s.bin");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StateFile, EveryTruncationAndEveryFlippedByteIsRefused) {
  const std::string bytes = SerializeState(SomeState());
  for (size_t length = 0; length < bytes.size(); length += 1 + length / 50) {
    const std::string message = StateErrorOf(bytes.substr(0, length));
    EXPECT_FALSE(message.empty()) << length;
    EXPECT_EQ(message.rfind("s.bin: ", 0), 0u) << message;
  }
  for (size_t at = 0; at < bytes.size(); at += 1 + at / 40) {
    std::string corrupted = bytes;
    corrupted[at] = static_cast<char>(corrupted[at] ^ 0x10);
    EXPECT_FALSE(StateErrorOf(corrupted).empty()) << at;
  }
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 1;
  EXPECT_EQ(StateErrorOf(flipped), "s.bin: corrupted state file (checksum mismatch)");
  EXPECT_EQ(StateErrorOf(bytes.substr(0, 30)), "s.bin: truncated state file");
  EXPECT_EQ(StateErrorOf(bytes + "x"), "s.bin: bad state file: bytes after the end");
  EXPECT_EQ(StateErrorOf("sensor,x,y\n"), "s.bin: not a bodyschema state file");
}

// A file of version 10 or older holds every array of its groups, those its
// method no longer writes too (tests/data/states/similarity-v5.state: the
// similarity method's eq. (7) averages and counts, zeros, and the lag
// statistics of body parts, which it no longer searches): they are dropped,
// and the state resumes.
TEST(StateFile, AnOlderFilesArraysTheMethodNoLongerWritesAreDropped) {
  std::ifstream in(std::string(BODYSCHEMA_SOURCE_DIR) + "/tests/data/states/similarity-v5.state",
                   std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(bytes[8], 5);
  const SavedState saved = ParseState(bytes, "s.bin");
  const EstimatorState& s = saved.state;
  for (const auto* dropped :
       {&s.tdoa_average, &s.correlation_average, &s.part_lag_mean, &s.part_lag_spread}) {
    EXPECT_TRUE(dropped->empty());
  }
  EXPECT_TRUE(s.valid_count.empty() && s.part_count.empty());
  const size_t nn = static_cast<size_t>(s.num_sensors) * static_cast<size_t>(s.num_sensors);
  EXPECT_EQ(s.similarity_products.size(), nn);
  EXPECT_EQ(s.part_similarity_count.size(), nn);  // version 9's, from zero
  EXPECT_NO_THROW(TdoaEstimator{s});
  // written again (version 11, none of them) it reads back the same
  const std::string again = SerializeState(saved);
  EXPECT_EQ(again[8], static_cast<char>(kStateFileVersion));
  EXPECT_EQ(SerializeState(ParseState(again, "s.bin")), again);
}

TEST(StateFile, AnotherVersionIsNamed) {
  std::string bytes = SerializeState(SomeState());
  bytes[8] = 1;  // the version's low byte
  EXPECT_EQ(StateErrorOf(bytes),
            "s.bin: state file version 1; this bodyschema reads versions 4 to 11");
}

std::string FileErrorOf(const std::string& path) {
  try {
    ReadStateFile(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The file reader reads the header, then no more than it announces: an
// endless device or a header that promises a terabyte ends at once, with
// the same messages as ParseState's.
TEST(StateFile, TheReaderNeverReadsPastWhatTheHeaderAnnounces) {
  EXPECT_EQ(FileErrorOf("/dev/zero"), "/dev/zero: not a bodyschema state file");
  const std::string bytes = SerializeState(SomeState());
  const std::string path = ::testing::TempDir() + "state_reader_test.bin";
  auto write = [&](const std::string& contents) {
    std::ofstream(path, std::ios::binary) << contents;
  };
  write(bytes);
  EXPECT_EQ(SerializeState(ReadStateFile(path)), bytes);
  write(bytes + "x");
  EXPECT_EQ(FileErrorOf(path), path + ": bad state file: bytes after the end");
  write(bytes.substr(0, bytes.size() - 1));
  EXPECT_EQ(FileErrorOf(path), path + ": truncated state file");
  std::string huge = bytes.substr(0, 40);
  for (int k = 0; k < 8; ++k) huge[12 + k] = k == 5 ? '\x01' : '\0';  // a length of 2^40
  write(huge);
  EXPECT_EQ(FileErrorOf(path), path + ": truncated state file");
  std::remove(path.c_str());
}

TEST(StateFile, NamesMustMatchTheSensorCount) {
  SavedState saved = SomeState();
  saved.sensor_names.pop_back();
  EXPECT_THROW(SerializeState(saved), std::invalid_argument);
}

}  // namespace
}  // namespace bodyschema
