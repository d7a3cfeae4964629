// `experiment --shard I/N` then `experiment merge`: the report of one
// unsharded run (its error files and figures byte for byte, report.md but for
// its timing line), whatever the order of the folders or the jobs per shard;
// and merges of shards that do not make one experiment refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <utility>
#include <vector>

#include "support/run_command.hpp"

namespace bodyschema {
namespace {

using testing::CommandResult;
using testing::kCli;
using testing::ReadFile;
using testing::RunCommand;
using testing::TempDir;

// the four Khepera conditions and the two turrets, every method: 12 jobs
const std::string kPlan = "experiment khepera --runs 2 --steps 800 --method all";

// `arguments` run in `dir`, so that folders are named as a user names them.
CommandResult RunIn(const TempDir& dir, const std::string& arguments) {
  return RunCommand("cd '" + dir.path().string() + "' && " + kCli + " " + arguments, dir);
}

class ShardedExperiment : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    whole_ = new CommandResult(RunIn(*dir_, kPlan + " --jobs 2 --out whole"));
    for (int i = 1; i <= 4; ++i) {
      const std::string shard = std::to_string(i) + "/4";
      shards_[i - 1] = new CommandResult(
          RunIn(*dir_, kPlan + " --jobs 1 --shard " + shard + " --out s" + std::to_string(i)));
    }
  }
  static void TearDownTestSuite() {
    delete whole_;
    for (CommandResult* s : shards_) delete s;
    delete dir_;
  }
  static CommandResult Merge(const std::string& folders, const std::string& out) {
    return RunIn(*dir_, "experiment merge " + folders + " --out " + out);
  }
  // report.md without its timing line
  static std::string WithoutTiming(const std::string& report) {
    std::string kept;
    for (const std::string& line : testing::Lines(report)) {
      if (line.rfind("Produced by ", 0) != 0) kept += line + "\n";
    }
    return kept;
  }
  static TempDir* dir_;
  static CommandResult* whole_;
  static CommandResult* shards_[4];
};
TempDir* ShardedExperiment::dir_ = nullptr;
CommandResult* ShardedExperiment::whole_ = nullptr;
CommandResult* ShardedExperiment::shards_[4] = {};

TEST_F(ShardedExperiment, MergedShardsAreTheUnshardedReport) {
  ASSERT_EQ(whole_->exit_code, 0) << whole_->err;
  for (CommandResult* s : shards_) ASSERT_EQ(s->exit_code, 0) << s->err;
  EXPECT_NE(shards_[0]->out.find("experiment shard 1/4: 2 of 8 runs"), std::string::npos)
      << shards_[0]->out;
  EXPECT_NE(shards_[0]->out.find("s1/shard.json"), std::string::npos);
  for (const char* order : {"s1 s2 s3 s4", "s4 s2 s1 s3"}) {
    const std::string out = std::string("merged-") + order[1];
    const CommandResult merged = Merge(order, out);
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    EXPECT_NE(merged.out.find("12 runs from 4 shards"), std::string::npos) << merged.out;
    namespace fs = std::filesystem;
    const fs::path whole = dir_->path() / "whole", mine = dir_->path() / out;
    int files = 0;
    for (const auto& entry : fs::recursive_directory_iterator(whole)) {
      if (!entry.is_regular_file()) continue;
      const fs::path relative = fs::relative(entry.path(), whole);
      ASSERT_TRUE(fs::exists(mine / relative)) << relative;
      if (relative == "report.md" || relative == "report.html" ||
          relative == ".bodyschema-output") {
        continue;
      }
      ++files;
      EXPECT_EQ(ReadFile(entry.path()), ReadFile(mine / relative)) << order << ": " << relative;
    }
    EXPECT_GE(files, 20);  // four error files, the figures and their data
    const std::string whole_report = ReadFile(whole / "report.md");
    const std::string merged_report = ReadFile(mine / "report.md");
    EXPECT_EQ(WithoutTiming(whole_report), WithoutTiming(merged_report)) << order;
    EXPECT_NE(merged_report.find("from 4 shards, the longest"), std::string::npos);
    EXPECT_NE(WithoutTiming(whole_report), whole_report);  // the line was there to drop
  }
}

TEST_F(ShardedExperiment, ShardsThatAreNotOneExperimentAreRefusedByName) {
  ASSERT_EQ(whole_->exit_code, 0) << whole_->err;
  // shard 2 of another experiment (one seed more), of another count, twice, missing
  ASSERT_EQ(RunIn(*dir_,
                  "experiment khepera --runs 3 --steps 800 --method all --shard 2/4 "
                  "--out other2")
                .exit_code,
            0);
  ASSERT_EQ(RunIn(*dir_, kPlan + " --shard 2/5 --out five2").exit_code, 0);
  const struct {
    const char* folders;
    const char* out;
    const char* message;
  } cases[] = {
      {"s1 s2 s3", "m", "experiment merge: shard 4 of 4 is missing"},
      {"s1 s3", "m", "shards 2, 4 of 4 are missing"},
      {"s1 s2 s2 s3 s4", "m", "s2: shard 2/4 again (s2 is too)"},
      {"s1 other2 s3 s4", "m", "other2: a shard of another experiment: its runs is 3, s1's 2"},
      {"s1 five2 s3 s4", "m", "five2: shard 2/5, but s1 is one of 4"},
      {"s1 whole s3 s4", "m", "whole: not a shard folder: no shard.json"},
      {"s1 s2 s3 s4", "s3", "option --out s3: is one of the shards to merge"},
  };
  for (const auto& c : cases) {
    const CommandResult r = Merge(c.folders, c.out);
    EXPECT_NE(r.exit_code, 0) << c.folders;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.folders << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one line
  }
  // experiment's own options would go unused: refused, as is an option merge lacks
  for (const auto& [arguments, message] : std::vector<std::pair<std::string, std::string>>{
           {"experiment --runs 3 merge s1 s2 s3 s4 --out m",
            "option --runs: not with experiment merge"},
           {"experiment quadruped merge s1 s2 s3 s4 --out m", "argument quadruped: not with"},
           {"experiment merge s1 s2 s3 s4 --steps 5 --out m",
            "option --steps: experiment merge has no such option"}}) {
    const CommandResult r = RunIn(*dir_, arguments);
    EXPECT_EQ(r.exit_code, 2) << arguments;
    EXPECT_NE(r.err.find(message), std::string::npos) << arguments << ": " << r.err;
  }
  // the refused merges wrote nothing, and the shard named as --out is intact
  EXPECT_FALSE(std::filesystem::exists(dir_->path() / "m"));
  EXPECT_TRUE(std::filesystem::exists(dir_->path() / "s3" / "shard.json"));
}

TEST(ExperimentShard, AShardOutOfRangeIsRefusedBeforeAnyRun) {
  TempDir dir;
  for (const char* shard : {"0/4", "5/4", "2/0", "a/4", "4", "1/2x", "1/100001"}) {
    const CommandResult r =
        RunIn(dir, std::string("experiment khepera --runs 1 --shard ") + shard + " --out x");
    EXPECT_EQ(r.exit_code, 2) << shard;
    EXPECT_NE(r.err.find(std::string("option --shard ") + shard + ": "), std::string::npos)
        << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "x")) << shard;
  }
}

}  // namespace
}  // namespace bodyschema
