// The reproductions of "nothing lost, nothing silent", each run
// through the real binary: a write that fails is an error, an output appears
// whole or not at all, hostile input gets a one-line error or a correct
// answer, never a NaN. Each test is named after what it protects.
#include <gtest/gtest.h>

#include <cmath>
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
using testing::SummaryNumber;
using testing::TempDir;
using testing::WriteFile;

using testing::kCli;
const std::string kModels = BODYSCHEMA_MODELS;

const std::vector<std::string> kNames = {"a", "b", "c", "d", "e", "f"};

// A recording of a sweep across 6 sensors, each value times `scale` plus
// `offset` (17 digits, so that an offset does not round the signal away).
std::string SweepCsv(double scale, double offset) {
  std::vector<double> rows = testing::SweepRecording(testing::RandomLayout(6, 2, 71), 3000, 5);
  for (double& v : rows) v = v * scale + offset;
  return testing::RecordingCsv(kNames, rows, 1.0, 17);
}

std::string TruthCsv(double scale) {
  Matrix layout = testing::RandomLayout(6, 2, 71);
  for (double& v : layout.data) v *= scale;
  return testing::PositionsCsv(kNames, layout);
}

class Reliability : public ::testing::Test {
 protected:
  void SetUp() override {
    WriteFile(dir_ / "rec.csv", SweepCsv(1.0, 0.0));
    WriteFile(dir_ / "truth.csv", TruthCsv(1.0));
  }
  // runs in the test's folder, so relative paths are relative to it
  CommandResult Run(const std::string& arguments) {
    return RunCommand("cd '" + dir_.path().string() + "' && " + kCli + " " + arguments, dir_);
  }
  static void ExpectOneLineError(const CommandResult& r, int code, const std::string& message) {
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_EQ(r.err, "bodyschema: error: " + message + "\n");
  }
  // with -o -, the summary goes to stderr before the error
  static void ExpectErrorLast(const CommandResult& r, int code, const std::string& message) {
    EXPECT_EQ(r.exit_code, code) << r.err;
    const std::string line = "bodyschema: error: " + message + "\n";
    ASSERT_GE(r.err.size(), line.size()) << r.err;
    EXPECT_EQ(r.err.substr(r.err.size() - line.size()), line) << r.err;
    EXPECT_EQ(r.err.find("bodyschema: error:"), r.err.size() - line.size()) << r.err;
  }
  TempDir dir_;
};

TEST_F(Reliability, WriteErrorsAreReportedNotSwallowed) {
  const std::string rec = dir_ / "rec.csv";
  const std::string full = "/dev/full: write failed: No space left on device";
  ExpectOneLineError(Run("estimate " + rec + " -o /dev/full"), 1, full);
  ExpectOneLineError(Run("estimate " + rec + " --history /dev/full"), 1, full);
  ExpectErrorLast(Run("estimate " + rec + " -o - > /dev/full"), 1,
                  "<stdout>: write failed: No space left on device");
  ExpectErrorLast(Run("estimate " + rec + " -o - >&-"), 1,
                  "<stdout>: write failed: Bad file descriptor");
  ExpectOneLineError(Run("estimate " + rec + " > /dev/full"), 1,
                     "<stdout>: write failed: No space left on device");
  ExpectOneLineError(Run("simulate khepera-rotate --steps 300 -o " + dir_ / "r.csv" +
                         " --truth /dev/full"), 1, full);
  ExpectOneLineError(Run("simulate khepera-rotate --steps 300 -o " + dir_ / "r.csv" +
                         " --trajectory /dev/full"), 1, full);
  // a failed output replaces none of the others
  EXPECT_FALSE(std::filesystem::exists(dir_ / "r.csv"));
}

TEST_F(Reliability, AKilledRunLeavesTheOldOutputWhole) {
  const std::string out = dir_ / "out.csv", history = dir_ / "history.csv";
  WriteFile(out, "old positions\n");
  WriteFile(history, "old history\n");
  // killed while it works: the old files are as they were
  const CommandResult killed = RunCommand(
      "timeout -s KILL 1 " + kCli + " simulate quadruped-walk --steps 200000 -o " + out, dir_);
  EXPECT_NE(killed.exit_code, 0);
  EXPECT_EQ(killed.err, "") << "it should have been killed, not have failed";
  EXPECT_EQ(ReadFile(out), "old positions\n");
  // what a kill leaves is a hidden temporary file beside the target, nothing else
  for (const auto& entry : std::filesystem::directory_iterator(dir_.path())) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp-") == std::string::npos) continue;
    EXPECT_EQ(name.rfind(".out.csv.tmp-", 0), 0u) << name;
    std::filesystem::remove(entry.path());
  }
  ASSERT_EQ(Run("estimate " + dir_ / "rec.csv" + " -o " + out + " --history " + history).exit_code,
            0);
  EXPECT_EQ(ReadFile(out).rfind("sensor,x,y\n", 0), 0u);
  EXPECT_EQ(ReadFile(history).rfind("step,update,", 0), 0u);
  // and no temporary file is left behind by a finished run
  for (const auto& entry : std::filesystem::directory_iterator(dir_.path())) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

TEST_F(Reliability, AnOutputThatIsTheInputOrAnotherOutputIsRefused) {
  const std::string rec = dir_ / "rec.csv", truth = dir_ / "truth.csv";
  const std::string before = ReadFile(rec);
  ExpectOneLineError(Run("estimate " + rec + " -o " + rec), 2,
                     "option -o " + rec + ": is the input recording");
  ExpectOneLineError(Run("estimate " + rec + " --truth " + truth + " --history " + truth), 2,
                     "option --history " + truth + ": is the truth");
  ExpectOneLineError(Run("estimate " + rec + " -o " + dir_ / "x.csv" + " --history " +
                         dir_ / "./x.csv"), 2,
                     "option --history " + dir_ / "./x.csv" + ": is also the -o output");
  ExpectOneLineError(Run("estimate " + rec + " -o - --history -"), 2,
                     "option --history -: is also the -o output");
  ExpectOneLineError(Run("simulate khepera-rotate -o " + dir_ / "r.csv" + " --truth " +
                         dir_ / "r.csv"), 2,
                     "option --truth " + dir_ / "r.csv" + ": is also the -o output");
  EXPECT_EQ(ReadFile(rec), before);
  // devices are no files to protect
  EXPECT_EQ(Run("estimate " + rec + " -o /dev/null --history /dev/null").exit_code, 0);
}

TEST_F(Reliability, ASecondExperimentLeavesOnlyItsOwnFiles) {
  const std::string out = dir_ / "report";
  ASSERT_EQ(Run("experiment all --runs 1 --steps 500 --method paper --out " + out).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(out + "/fig8.png"));
  ASSERT_EQ(Run("experiment khepera --runs 1 --steps 300 --method paper --out " + out).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(out + "/fig8.png"));  // the quadruped's, stale
  EXPECT_FALSE(std::filesystem::exists(out + "/fig7.png"));
  EXPECT_TRUE(std::filesystem::exists(out + "/fig6.png"));
  EXPECT_EQ(ReadFile(out + "/errors.csv").find("quadruped"), std::string::npos);
  for (const auto& entry : std::filesystem::directory_iterator(dir_.path())) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

TEST_F(Reliability, AnExperimentNeverReplacesAFolderOfTheUsers) {
  std::filesystem::create_directories(dir_ / "results");
  WriteFile(dir_ / "results/notes.txt", "keep me\n");
  ExpectOneLineError(Run("experiment khepera --runs 1 --steps 300 --method paper --out results"), 1,
                     "results: holds 'notes.txt', which bodyschema did not write; name a new or "
                     "empty folder, or move it away (nothing was replaced)");
  EXPECT_EQ(ReadFile(dir_ / "results/notes.txt"), "keep me\n");
  ExpectOneLineError(Run("experiment khepera --runs 1 --steps 300 --method paper --out ."), 1,
                     ".: is the current folder or holds it; name a new folder");
}

TEST_F(Reliability, AKilledExperimentLeavesTheOldReport) {
  const std::string out = dir_ / "report";
  ASSERT_EQ(Run("experiment khepera --runs 1 --steps 300 --method paper --out " + out).exit_code, 0);
  const std::string before = ReadFile(out + "/errors.csv");
  const CommandResult killed = RunCommand(
      "timeout -s KILL 1 " + kCli + " experiment khepera --runs 4 --jobs 1 --out " + out, dir_);
  EXPECT_NE(killed.exit_code, 0);
  EXPECT_EQ(ReadFile(out + "/errors.csv"), before);
  EXPECT_TRUE(std::filesystem::exists(out + "/report.html"));
}

TEST_F(Reliability, EndlessInputWithoutANewlineIsRefused) {
  ExpectOneLineError(Run("estimate /dev/zero"), 1,
                     "/dev/zero:1: line longer than " + std::to_string(kMaxLineBytes) + " bytes");
}

TEST_F(Reliability, AReportFolderNamedLikeAnOptionWorks) {
  const CommandResult r = Run("experiment khepera --runs 1 --steps 300 --method paper --out=-rep");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "-rep/fig6.png"));
}

TEST_F(Reliability, CommandLineIntegersOutOfRangeAreRefusedNotClamped) {
  const std::string r = " -o " + dir_ / "r.csv";
  ExpectOneLineError(Run("simulate khepera-rotate --steps 99999999999999999999" + r), 2,
                     "option --steps 99999999999999999999: not an integer in "
                     "-9223372036854775808..9223372036854775807");
  ExpectOneLineError(Run("simulate khepera-rotate --steps 20000000000" + r), 2,
                     "option --steps 20000000000: must be at most 10000000000");
  ExpectOneLineError(Run("simulate khepera-rotate --seed 18446744073709551616" + r), 2,
                     "option --seed 18446744073709551616: not an integer in "
                     "0..18446744073709551615");
  ExpectOneLineError(Run("simulate khepera-rotate --seed -1" + r), 2,
                     "option --seed -1: not an integer in 0..18446744073709551615");
  ExpectOneLineError(Run("experiment --runs 2147483647"), 2,
                     "option --runs 2147483647: must be at most 100000");
  ExpectOneLineError(Run("simulate khepera-rotate --noise 1e308" + r), 2,
                     "option --noise 1e+308: must be at most 1000");
  // the largest seed is a seed like any other
  EXPECT_EQ(Run("simulate khepera-rotate --steps 5 --seed 18446744073709551615" + r).exit_code, 0);
}

TEST_F(Reliability, HostileScenarioValuesAreOneLineErrors) {
  const std::string file = dir_ / "s.json";
  struct Case {
    std::string fields, message;
  };
  const std::string type = "\"behaviour\": {\"type\": \"khepera-rotate\"}";
  for (const Case& c : {
           Case{"\"physics_substeps\": 2147483648, " + type,
                "'physics_substeps': must be at most 1000"},
           Case{"\"physics_substeps\": 4294967297, " + type,
                "'physics_substeps': must be at most 1000"},
           Case{"\"steps\": 10, \"steps\": 20, " + type, "duplicate key 'steps' (keys must be unique)"},
           Case{"\"noise\": 1e308, " + type, "'noise': must be at most 1000"},
           Case{"\"behaviour\": {\"type\": \"khepera-rotate\", \"direction\": 5}",
                "'behaviour.direction': must be 1 or -1"},
       }) {
    WriteFile(file, "{\"models\": [\"arena.xml\", \"khepera.xml\"], " + c.fields + "}");
    ExpectOneLineError(Run("simulate " + file + " --steps 5 -o " + dir_ / "r.csv"), 1,
                       file + ": " + c.message);
  }
}

TEST_F(Reliability, ANonFiniteSiteNeverReachesTheTruthFile) {
  std::string model = ReadFile(kModels + "/khepera.xml");
  const size_t at = model.find("<site name=\"light0\" pos=\"");
  ASSERT_NE(at, std::string::npos);
  const size_t value = at + std::string("<site name=\"light0\" pos=\"").size();
  model.replace(value, model.find('"', value) - value, "nan 0 0.01");
  WriteFile(dir_ / "k.xml", model);
  WriteFile(dir_ / "s.json", "{\"models\": [\"arena.xml\", \"k.xml\"], \"behaviour\": {\"type\": "
                             "\"khepera-rotate\"}}");
  ExpectOneLineError(Run("simulate " + dir_ / "s.json" + " --steps 5 -o " + dir_ / "r.csv" +
                         " --truth " + dir_ / "t.csv"),
                     1, dir_ / "s.json" + ": site 'light0' has a non-finite position or orientation");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "t.csv"));
}

// A site whose name a recording's header could not hold never becomes a sensor.
TEST_F(Reliability, ASiteNameNoRecordingCouldHoldIsRefused) {
  std::string model = ReadFile(kModels + "/khepera.xml");
  const size_t at = model.find("<site name=\"light0\"");
  ASSERT_NE(at, std::string::npos);
  model.replace(at, std::string("<site name=\"light0\"").size(), "<site name=\"light0,x\"");
  WriteFile(dir_ / "k.xml", model);
  WriteFile(dir_ / "s.json", "{\"models\": [\"arena.xml\", \"k.xml\"], \"behaviour\": {\"type\": "
                             "\"khepera-rotate\"}}");
  ExpectOneLineError(Run("simulate " + dir_ / "s.json" + " --steps 5 -o " + dir_ / "r.csv"), 1,
                     dir_ / "s.json" +
                         ": site 'light0,x' holds a comma (the CSV separator): it cannot name a "
                         "sensor");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "r.csv"));
}

TEST_F(Reliability, AScenarioNamedWithAQuoteIsEscapedInTheModel) {
  const std::string file = dir_ / "a\"b&c.json";
  WriteFile(file, "{\"models\": [\"arena.xml\", \"khepera.xml\"], \"behaviour\": {\"type\": "
                  "\"khepera-rotate\"}}");
  const CommandResult r = Run("simulate '" + file + "' --steps 5 -o " + dir_ / "r.csv");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// A truth beyond 1.3e154 overflowed the squared norms and read past the
// matrix; now both errors are those of the ordinary truth.
TEST_F(Reliability, AnyFiniteTruthScaleGivesTheErrorsAndNoNan) {
  const CommandResult ordinary = Run("estimate rec.csv --truth truth.csv");
  ASSERT_EQ(ordinary.exit_code, 0) << ordinary.err;
  const double procrustes = SummaryNumber(ordinary.out, "procrustes error");
  ASSERT_GT(procrustes, 0.0);
  for (double scale : {1.3e155, 1e300, 1e-200}) {
    WriteFile(dir_ / "scaled.csv", TruthCsv(scale));
    const CommandResult r = Run("estimate rec.csv --truth scaled.csv");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
    EXPECT_NEAR(SummaryNumber(r.out, "procrustes error"), procrustes, 1e-5) << scale;
  }
}

// Readings of +-1e308, scaled by 1e-300 or on a 1e15 offset are a signal like
// any other, not a flat channel.
TEST_F(Reliability, ExtremeReadingsAreNotFlat) {
  for (const auto& [scale, offset] : {std::pair{1e307, 0.0}, std::pair{1e-300, 0.0},
                                      std::pair{1.0, 1e15}}) {
    WriteFile(dir_ / "extreme.csv", SweepCsv(scale, offset));
    const CommandResult r = Run("estimate extreme.csv --truth truth.csv");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("sensors never measured: none"), std::string::npos) << r.out;
    EXPECT_LT(SummaryNumber(r.out, "procrustes error"), 0.1) << scale << " " << offset;
  }
}

}  // namespace
}  // namespace bodyschema
