// Saved state through the binary: stopping at step k and resuming on the rest
// of the recording gives the bytes of one uninterrupted run, and every kind of
// bad state file is a one-line error.
#include <gtest/gtest.h>

#include <sstream>

#include "bodyschema/io.hpp"
#include "support/recording_csv.hpp"
#include "support/run_command.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

using testing::CommandResult;
using testing::ReadFile;
using testing::RunCommand;
using testing::TempDir;
using testing::WriteFile;

using testing::kCli;

// rows [begin, end) of a 6-sensor sweep as a recording
std::string Rows(const std::vector<double>& rows, size_t begin, size_t end) {
  return testing::RecordingCsv({"a", "b", "c", "d", "e", "f"}, rows, 1.0, 9, begin, end);
}

std::vector<std::string> LinesAfterStep(const std::string& history, int64_t step) {
  std::vector<std::string> out;
  std::istringstream in(history);
  std::string line;
  std::getline(in, line);  // header
  out.push_back(line);
  while (std::getline(in, line)) {
    if (std::stoll(line.substr(0, line.find(','))) > step) out.push_back(line);
  }
  return out;
}

class Resume : public ::testing::Test {
 public:
  CommandResult Run(const std::string& arguments) {
    return RunCommand("cd '" + dir_.path().string() + "' && " + kCli + " " + arguments, dir_);
  }
  const TempDir& dir() const { return dir_; }
  const std::vector<double>& rows() const { return rows_; }

 protected:
  void SetUp() override {
    rows_ = testing::SweepRecording(testing::RandomLayout(6, 2, 91), 3000, 6);
    WriteFile(dir_ / "whole.csv", Rows(rows_, 0, 3000));
  }
  std::vector<double> rows_;
  TempDir dir_;
};

// For each k: the first k rows with --save-state, then the rest with --resume,
// against one run over the whole recording with `options` (the resumed run
// takes its options from the state); the rest's summary is returned.
std::string ResumeAtEachK(Resume& t, const std::string& options, std::initializer_list<size_t> ks,
                          size_t buffer, const std::string& history_every) {
  EXPECT_EQ(t.Run("estimate whole.csv " + options + " -o whole_pos.csv --history whole_hist.csv "
                  "--history-every " + history_every).exit_code, 0);
  std::string summary;
  for (size_t k : ks) {
    WriteFile(t.dir() / "first.csv", Rows(t.rows(), 0, k));
    WriteFile(t.dir() / "rest.csv", Rows(t.rows(), k, 3000));
    // before the first update (the buffer's length) there is still a state to resume
    const CommandResult first =
        t.Run("estimate first.csv " + options + " --save-state s.bin -o /dev/null");
    EXPECT_EQ(first.exit_code, 0) << first.err;
    EXPECT_EQ(first.err.find("no update yet") != std::string::npos, k < buffer) << first.err;
    const CommandResult rest = t.Run("estimate rest.csv --resume s.bin -o rest_pos.csv --history "
                                     "rest_hist.csv --history-every " + history_every);
    EXPECT_EQ(rest.exit_code, 0) << rest.err;
    EXPECT_NE(rest.out.find("resumed: s.bin (" + std::to_string(k) + " samples seen before)"),
              std::string::npos) << rest.out;
    EXPECT_EQ(ReadFile(t.dir() / "rest_pos.csv"), ReadFile(t.dir() / "whole_pos.csv")) << k;
    EXPECT_EQ(LinesAfterStep(ReadFile(t.dir() / "rest_hist.csv"), 0),
              LinesAfterStep(ReadFile(t.dir() / "whole_hist.csv"), static_cast<int64_t>(k))) << k;
    summary = rest.out;
  }
  return summary;
}

TEST_F(Resume, SaveAtStepKThenResumeIsByteIdenticalToOneRun) {
  // the buffer: w + 2T = 240 samples
  ResumeAtEachK(*this, "--rate 0.01", {100u, 240u, 1234u, 2999u}, 240, "7");
}

TEST_F(Resume, TheRobustMethodResumesByteIdenticallyToo) {
  // its buffer is 3w + 6T = 720 samples; its autocorrelation is refreshed every 8 updates
  const std::string summary =
      ResumeAtEachK(*this, "--method robust", {500u, 720u, 1001u, 2345u}, 720, "3");
  EXPECT_NE(summary.find("method robust"), std::string::npos) << summary;
  const CommandResult contradiction = Run("estimate whole.csv --resume s.bin --method paper");
  EXPECT_EQ(contradiction.exit_code, 2);
  EXPECT_EQ(contradiction.err,
            "bodyschema: error: option --method paper: the state in s.bin has robust\n");
  // following changes is part of the state; agreeing is fine
  const CommandResult follow = Run("estimate whole.csv --resume s.bin --follow-changes off");
  EXPECT_EQ(follow.exit_code, 2);
  EXPECT_EQ(follow.err,
            "bodyschema: error: option --follow-changes off: the state in s.bin has on\n");
  EXPECT_EQ(Run("estimate whole.csv --resume s.bin --follow-changes on -o /dev/null").exit_code, 0);
  // the method's own mapper and auto pairs, as the state resolved them, agree too
  EXPECT_EQ(Run("estimate whole.csv --resume s.bin --method robust --mapper default --pairs auto "
                "-o /dev/null")
                .exit_code,
            0);
  const CommandResult mapper = Run("estimate whole.csv --resume s.bin --mapper isomap");
  EXPECT_EQ(mapper.err,
            "bodyschema: error: option --mapper isomap: the state in s.bin has weighted-smacof\n");
  ASSERT_EQ(Run("estimate whole.csv --method robust --follow-changes off --save-state off.bin "
                "-o /dev/null").exit_code, 0);
  const CommandResult off = Run("estimate whole.csv --resume off.bin -o /dev/null");
  EXPECT_NE(off.out.find("not following changes"), std::string::npos) << off.out;
  EXPECT_EQ(off.out.find("changes followed"), std::string::npos) << off.out;
}

// States of file version 4 (tests/data/states, written by the version
// before the estimator became stages, from the first 1234 rows of this
// sweep): resuming them gives one whole run's positions.
TEST_F(Resume, StatesOfTheVersionBeforeLoadAndResume) {
  const std::string states = std::string(BODYSCHEMA_SOURCE_DIR) + "/tests/data/states/";
  WriteFile(dir() / "first.csv", Rows(rows(), 0, 1234));
  WriteFile(dir() / "rest.csv", Rows(rows(), 1234, 3000));
  for (const auto& [name, options] : {std::pair<std::string, std::string>{"paper", "--rate 0.01"},
                                      {"robust", "--method robust"}}) {
    const std::string old_state = states + name + "-v4.state";
    ASSERT_EQ(Run("estimate whole.csv " + options + " -o whole_pos.csv").exit_code, 0);
    const CommandResult rest = Run("estimate rest.csv --resume '" + old_state + "' -o rest_pos.csv");
    ASSERT_EQ(rest.exit_code, 0) << rest.err;
    EXPECT_EQ(ReadFile(dir() / "rest_pos.csv"), ReadFile(dir() / "whole_pos.csv")) << name;
  }
}

// The recording the saved states of tests/data/states were written from
// (`simulate khepera-rotate --steps 3000 --seed 3`: sim.csv) and its rows
// after the first 1234 they hold (sim_rest.csv).
bool SimulateTheSavedStatesRecording(Resume& t) {
  if (t.Run("simulate khepera-rotate --steps 3000 --seed 3 -o sim.csv").exit_code != 0) return false;
  std::istringstream in(ReadFile(t.dir() / "sim.csv"));
  std::string line, rest;
  for (int k = 0; std::getline(in, line); ++k) {
    if (k == 0 || k > 1234) rest += line + "\n";
  }
  WriteFile(t.dir() / "sim_rest.csv", rest);
  return true;
}

// States of file version 5 (tests/data/states, written by the version
// before the similarity sums gained their rest levels, from the first 1234
// rows of `simulate khepera-rotate --steps 3000 --seed 3`): resumed, they
// give one whole run's positions (the light sensors are not event-like, so
// the sums the file lacks change nothing), with the smoothing they were saved
// with (5: the fused method's own was 5 then, 3 now).
TEST_F(Resume, StatesOfVersionFiveLoadAndResume) {
  const std::string states = std::string(BODYSCHEMA_SOURCE_DIR) + "/tests/data/states/";
  ASSERT_TRUE(SimulateTheSavedStatesRecording(*this));
  for (const std::string method : {"fused", "similarity"}) {
    ASSERT_EQ(
        Run("estimate sim.csv --method " + method + " --smoothing 5 -o whole_pos.csv").exit_code,
        0);
    const CommandResult resumed =
        Run("estimate sim_rest.csv --resume '" + states + method + "-v5.state' -o rest_pos.csv");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    EXPECT_NE(resumed.out.find("1234 samples seen before"), std::string::npos) << resumed.out;
    EXPECT_EQ(ReadFile(dir() / "rest_pos.csv"), ReadFile(dir() / "whole_pos.csv")) << method;
  }
}

// A fused state of file version 8 (tests/data/states, written by the version
// before the correlation spreads of body parts, from the same 1234 rows):
// resumed, it gives one whole run's positions; its parts' correlation
// spreads start from the resumed rows, and the rotating Khepera stays one part.
TEST_F(Resume, AStateOfVersionEightLoadsAndResumes) {
  const std::string state =
      std::string(BODYSCHEMA_SOURCE_DIR) + "/tests/data/states/fused-v8.state";
  ASSERT_TRUE(SimulateTheSavedStatesRecording(*this));
  ASSERT_EQ(Run("estimate sim.csv --method fused --parts /dev/null -o whole_pos.csv").exit_code, 0);
  const CommandResult resumed =
      Run("estimate sim_rest.csv --resume '" + state + "' --parts parts.csv -o rest_pos.csv");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("1234 samples seen before"), std::string::npos) << resumed.out;
  EXPECT_NE(resumed.out.find("body parts: 1 "), std::string::npos) << resumed.out;
  EXPECT_EQ(ReadFile(dir() / "rest_pos.csv"), ReadFile(dir() / "whole_pos.csv"));
}

TEST_F(Resume, APaperStateRefusesFollowChanges) {
  ASSERT_EQ(Run("estimate whole.csv --save-state paper.bin -o /dev/null").exit_code, 0);
  const CommandResult r = Run("estimate whole.csv --resume paper.bin --follow-changes on");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "bodyschema: error: option --follow-changes on: needs --method robust or fused (the "
            "paper's method never adapts)\n");
}

TEST_F(Resume, SaveEveryNWritesTheStateOfTheLastMultiple) {
  ASSERT_EQ(Run("estimate whole.csv --save-state every.bin --save-every 1000 -o /dev/null")
                .exit_code, 0);
  // at the end the file holds the final state (3000 = a multiple, and the end)
  WriteFile(dir_ / "first.csv", Rows(rows_, 0, 2000));
  ASSERT_EQ(Run("estimate first.csv --save-state every2.bin --save-every 1000 -o /dev/null")
                .exit_code, 0);
  WriteFile(dir_ / "rest.csv", Rows(rows_, 2000, 3000));
  ASSERT_EQ(Run("estimate rest.csv --resume every2.bin --save-state again.bin -o /dev/null")
                .exit_code, 0);
  EXPECT_EQ(ReadFile(dir_ / "again.bin"), ReadFile(dir_ / "every.bin"));
}

TEST_F(Resume, BadStateFilesAndContradictingOptionsAreOneLineErrors) {
  ASSERT_EQ(Run("estimate whole.csv --save-state s.bin -o /dev/null").exit_code, 0);
  const std::string state = ReadFile(dir_ / "s.bin");
  WriteFile(dir_ / "truncated.bin", state.substr(0, state.size() / 2));
  std::string corrupted = state;
  corrupted[200] ^= 0x40;
  WriteFile(dir_ / "corrupted.bin", corrupted);
  std::string version = state;
  version[8] = 12;
  WriteFile(dir_ / "version.bin", version);
  std::string four = "t,a,b,c,d\n";
  for (int t = 0; t < 300; ++t) four += std::to_string(t) + ",1,2,3," + std::to_string(t % 7) + "\n";
  WriteFile(dir_ / "four.csv", four);
  struct Case {
    std::string arguments, message;
    int code;
  };
  for (const Case& c : {
           Case{"whole.csv --resume truncated.bin", "truncated.bin: truncated state file", 1},
           Case{"whole.csv --resume corrupted.bin",
                "corrupted.bin: corrupted state file (checksum mismatch)", 1},
           Case{"whole.csv --resume version.bin",
                "version.bin: state file version 12; this bodyschema reads versions 4 to 11", 1},
           Case{"whole.csv --resume whole.csv", "whole.csv: not a bodyschema state file", 1},
           Case{"four.csv --resume s.bin",
                "s.bin: the state is of 6 sensors (a, b, c, d, e, f) but the recording has 4 "
                "(a, b, c, d)", 1},
           Case{"whole.csv --resume s.bin --window 50", "option --window 50: the state in s.bin "
                "has 60", 2},
           Case{"whole.csv --resume s.bin --preset quadruped",
                "option --window 80: the state in s.bin has 60", 2},
           Case{"whole.csv --save-every 100", "option --save-every needs --save-state FILE", 2},
           Case{"whole.csv --save-state x.bin --save-every 0", "option --save-every 0: must be >= 1",
                2},
           Case{"whole.csv --save-state whole.csv", "option --save-state whole.csv: is the input "
                "recording", 2},
       }) {
    const CommandResult r = Run("estimate " + c.arguments);
    EXPECT_EQ(r.exit_code, c.code) << c.arguments;
    EXPECT_EQ(r.err, "bodyschema: error: " + c.message + "\n") << c.arguments;
  }
  // the saved options come back without being given again, and agreeing ones are fine
  EXPECT_EQ(Run("estimate whole.csv --resume s.bin --window 60 --preset khepera").exit_code, 0);
}

}  // namespace
}  // namespace bodyschema
