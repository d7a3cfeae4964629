// Nothing of the user's is lost through an estimate's outputs, each run
// through the real binary: a folder bodyschema did not write is never
// replaced, the resumed state is never overwritten by another output, a
// command that fails commits none of its outputs (the state included), and
// the temporaries a killed run left are cleared by the next one, only they.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "support/recording_csv.hpp"
#include "support/run_command.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::ReadFile;
using testing::RunCommand;
using testing::TempDir;
using testing::WriteFile;

using testing::kCli;

class OutputSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::vector<std::string> names = {"a", "b", "c", "d", "e", "f"};
    const std::vector<double> rows =
        testing::SweepRecording(testing::RandomLayout(6, 2, 71), 3000, 5);
    const size_t half = rows.size() / 2 / names.size() * names.size();
    WriteFile(dir_ / "rec.csv", testing::RecordingCsv(names, rows, 1.0, 17));
    WriteFile(dir_ / "part1.csv",
              testing::RecordingCsv(names, {rows.begin(), rows.begin() + half}, 1.0, 17));
    WriteFile(dir_ / "part2.csv",
              testing::RecordingCsv(names, {rows.begin() + half, rows.end()}, 1.0, 17));
  }
  // runs in the test's folder, so relative paths are relative to it
  CommandResult Run(const std::string& arguments) {
    return RunCommand("cd '" + dir_.path().string() + "' && " + kCli + " " + arguments, dir_);
  }
  static void ExpectOneLineError(const CommandResult& r, int code, const std::string& message) {
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_EQ(r.err, "bodyschema: error: " + message + "\n");
  }
  TempDir dir_;
};

TEST_F(OutputSafety, AReportFolderWithTheUsersFilesIsRefusedAndKept) {
  fs::create_directories(dir_ / "thesis");
  WriteFile(dir_ / "thesis/thesis.tex", "my thesis\n");
  ExpectOneLineError(Run("estimate rec.csv --report thesis"), 1,
                     "thesis: holds 'thesis.tex', which bodyschema did not write; name a new or "
                     "empty folder, or move it away (nothing was replaced)");
  EXPECT_EQ(ReadFile(dir_ / "thesis/thesis.tex"), "my thesis\n");
  // refused before the work, so no other output was written either
  ExpectOneLineError(Run("estimate rec.csv -o p.csv --report thesis/"), 1,
                     "thesis/: holds 'thesis.tex', which bodyschema did not write; name a new or "
                     "empty folder, or move it away (nothing was replaced)");
  EXPECT_FALSE(fs::exists(dir_ / "p.csv"));
  // the current folder, or one that holds it, is never a report folder
  ExpectOneLineError(Run("estimate rec.csv --report ."), 1,
                     ".: is the current folder or holds it; name a new folder");
  ExpectOneLineError(Run("estimate rec.csv --report .."), 1,
                     "..: is the current folder or holds it; name a new folder");
  EXPECT_TRUE(fs::exists(dir_ / "rec.csv"));
  // an empty folder is the user's to give
  fs::create_directories(dir_ / "empty");
  ASSERT_EQ(Run("estimate rec.csv --report empty").exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "empty/report.html"));
}

TEST_F(OutputSafety, AFolderBodyschemaWroteIsReplacedUntilTheUserAddsAFile) {
  ASSERT_EQ(Run("estimate rec.csv --report rep").exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "rep/report.html"));
  EXPECT_TRUE(fs::exists(dir_ / "rep/.bodyschema-output"));
  const CommandResult again = Run("estimate rec.csv --report rep");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  // a file of the user's anywhere inside stops the next run
  WriteFile(dir_ / "rep/data/mine.dat", "1 2 3\n");
  ExpectOneLineError(Run("estimate rec.csv --report rep"), 1,
                     "rep: holds 'data/mine.dat', which bodyschema did not write; name a new or "
                     "empty folder, or move it away (nothing was replaced)");
  EXPECT_EQ(ReadFile(dir_ / "rep/data/mine.dat"), "1 2 3\n");
  fs::remove(dir_ / "rep/data/mine.dat");
  fs::create_directories(dir_ / "rep/drafts");
  ExpectOneLineError(Run("estimate rec.csv --report rep"), 1,
                     "rep: holds 'drafts/', which bodyschema did not write; name a new or "
                     "empty folder, or move it away (nothing was replaced)");
  EXPECT_TRUE(fs::is_directory(dir_ / "rep/drafts"));
}

TEST_F(OutputSafety, TheResumedStateIsNeverAnotherOutput) {
  ASSERT_EQ(Run("estimate part1.csv --save-state s.bin").exit_code, 0);
  const std::string state = ReadFile(dir_ / "s.bin");
  for (const std::string flag : {"-o", "--history", "--parts", "--plot", "--report"}) {
    const std::string path = flag == "--plot" ? "s.png" : "s.bin";
    if (flag == "--plot") fs::copy_file(dir_ / "s.bin", dir_ / "s.png");
    // (-o of an unknown extension needs its format named)
    const std::string format = flag == "-o" ? " --output-format csv" : "";
    ExpectOneLineError(Run("estimate part2.csv --resume " + path + " " + flag + " " + path + format),
                       2,
                       "option " + flag + " " + path + ": is the resumed state (--resume)");
    EXPECT_EQ(ReadFile(dir_ / path), state) << flag;
  }
  // saving over it is how a run goes on
  const CommandResult r = Run("estimate part2.csv --resume s.bin --save-state s.bin -o p.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(ReadFile(dir_ / "s.bin"), state);
}

TEST_F(OutputSafety, AFailedCommandCommitsNoneOfItsOutputs) {
  ASSERT_EQ(Run("estimate part1.csv --save-state s.bin").exit_code, 0);
  const std::string state = ReadFile(dir_ / "s.bin");
  // a bad path fails before the work
  const CommandResult bad_path =
      Run("estimate part2.csv --resume s.bin --save-state s.bin -o nodir/p.csv");
  EXPECT_EQ(bad_path.exit_code, 1);
  EXPECT_EQ(bad_path.err.rfind("bodyschema: error: nodir/p.csv: cannot write file: ", 0), 0u)
      << bad_path.err;
  EXPECT_EQ(ReadFile(dir_ / "s.bin"), state);
  // a write that fails at the end (a full disk) replaces nothing either
  const CommandResult full =
      Run("estimate part2.csv --resume s.bin --save-state s.bin --plot p.png --parts parts.csv "
          "--report rep --history h.csv -o /dev/full");
  ExpectOneLineError(full, 1, "/dev/full: write failed: No space left on device");
  EXPECT_EQ(ReadFile(dir_ / "s.bin"), state);
  for (const std::string name : {"p.png", "parts.csv", "rep", "h.csv"}) {
    EXPECT_FALSE(fs::exists(dir_ / name)) << name;
  }
  // so the retry gives what one run would
  ASSERT_EQ(Run("estimate part2.csv --resume s.bin --save-state s.bin -o resumed.csv").exit_code, 0);
  ASSERT_EQ(Run("estimate rec.csv -o whole.csv").exit_code, 0);
  EXPECT_EQ(ReadFile(dir_ / "resumed.csv"), ReadFile(dir_ / "whole.csv"));
  for (const auto& entry : fs::directory_iterator(dir_.path())) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

TEST_F(OutputSafety, AKilledRunsTemporariesAreClearedByTheNextOnly) {
  const auto old = fs::file_time_type::clock::now() - std::chrono::hours(1);
  auto make = [&](const std::string& name, bool folder, bool aged) {
    const fs::path path = dir_.path() / name;
    if (folder) {
      fs::create_directories(path / "data");
      WriteFile((path / "data/x.dat").string(), "x\n");
    } else {
      WriteFile(path.string(), "half a file\n");
    }
    if (aged) fs::last_write_time(path, old);
  };
  // left by processes that are gone (no pid_t reaches 2147483647's), an hour ago
  make(".out.csv.tmp-2147483647-0", false, true);
  make(".rep.tmp-2147483647-3", true, true);
  make(".rep.tmp-2147483647-4.old", true, true);
  // not stale: a live process's (this test's), a fresh one, another target's,
  // and names that only look alike
  const std::string live = ".out.csv.tmp-" + std::to_string(getpid()) + "-0";
  const std::vector<std::string> kept = {live, ".out.csv.tmp-2147483646-1", ".other.csv.tmp-2147483647-0",
                                         ".out.csv.tmp-x-0", "out.csv.tmp-2147483647-0"};
  for (const std::string& name : kept) make(name, false, name != ".out.csv.tmp-2147483646-1");
  const CommandResult r = Run("estimate rec.csv -o out.csv --report rep");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / ".out.csv.tmp-2147483647-0"));
  EXPECT_FALSE(fs::exists(dir_ / ".rep.tmp-2147483647-3"));
  EXPECT_FALSE(fs::exists(dir_ / ".rep.tmp-2147483647-4.old"));
  for (const std::string& name : kept) EXPECT_TRUE(fs::exists(dir_ / name)) << name;
}

TEST_F(OutputSafety, NamesThatWouldBreakAnOutputAreRefused) {
  const std::vector<double> rows = testing::SweepRecording(testing::RandomLayout(4, 2, 3), 900, 5);
  WriteFile(dir_ / "base.csv",
            testing::RecordingCsv({"base_link", "b", "c", "d"}, rows, 1.0, 17));
  const std::string urdf = "estimate base.csv --known-distance b,c,0.1 -o p.urdf";
  ExpectOneLineError(Run(urdf), 2,
                     "option --parent-frame base_link: the parent frame 'base_link' is also "
                     "sensor 1's name, and a URDF link cannot be its own parent");
  ExpectOneLineError(Run(urdf + " --parent-frame c"), 2,
                     "option --parent-frame c: the parent frame 'c' is also sensor 3's name, and "
                     "a URDF link cannot be its own parent");
  ExpectOneLineError(Run(urdf + " --parent-frame ''"), 2,
                     "option --parent-frame : the parent frame '' is empty");
  EXPECT_FALSE(fs::exists(dir_ / "p.urdf"));
  ASSERT_EQ(Run(urdf + " --parent-frame torso").exit_code, 0);
  EXPECT_NE(ReadFile(dir_ / "p.urdf").find("<parent link=\"torso\"/>"), std::string::npos);
  // names a CSV could not read back, with the hint for the usual cause
  const std::pair<std::string, std::string> headers[] = {
      {"t\ta\tb\n0\t1\t2\n",
       "h.csv:1:1: sensor name 't\\x09a\\x09b' holds a tab (fields are separated by commas only)"},
      {"t,a,#b\n0,1,2\n", "h.csv:1:3: sensor name '#b' begins with '#' (a comment in CSV)"},
      {"t,a,b,\n0,1,2,3\n",
       "h.csv:1:4: empty sensor name in the header (a comma at the end of the line?)"},
      {"t,a,\xff\n0,1,2\n", "h.csv:1:3: sensor name '\\xff' is not valid UTF-8"},
      {"t;a;b\n0;1;2\n",
       "h.csv:2:1: '0;1;2' is not a number (sensor t;a;b); fields are separated by commas only"},
  };
  for (const auto& [text, message] : headers) {
    WriteFile(dir_ / "h.csv", text);
    ExpectOneLineError(Run("estimate h.csv"), 1, message);
  }
}

}  // namespace
}  // namespace bodyschema
