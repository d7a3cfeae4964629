// The paper's method on a rotation twice as slow as its preset expects: a
// warning naming the motion's period and the lag range it needs, whose
// remedy works; none at the preset's own speed.
#include <gtest/gtest.h>

#include <string>

#include "support/run_command.hpp"

namespace bodyschema {
namespace {

using testing::CommandResult;
using testing::kCli;
using testing::ReadFile;
using testing::RunCommand;
using testing::SummaryNumber;
using testing::TempDir;
using testing::WriteFile;

// khepera-rotate with its turn period doubled (26.88 s); 1-2 s to simulate,
// 10,000 steps: not under the sanitizers.
TEST(MotionScaleCliLong, ASlowRotationWarnsWithTheLagRangeItNeedsAndThatRangeWorks) {
  if (!testing::CliHasSimulator()) GTEST_SKIP() << "the executable under test has no simulator";
  TempDir dir;
  WriteFile(dir / "slow.json",
            "{\"description\": \"khepera-rotate at half its speed\",\n"
            " \"models\": [\"arena.xml\", \"khepera.xml\"], \"base_body\": \"khepera\",\n"
            " \"light\": [0, 0, 0.5], \"step\": 0.064, \"physics_substeps\": 8,\n"
            " \"steps\": 10000, \"noise\": 0.1, \"seed\": 1,\n"
            " \"behaviour\": {\"type\": \"khepera-rotate\", \"turn_period\": 26.88}}\n");
  ASSERT_EQ(RunCommand(kCli + " simulate " + dir / "slow.json" + " -o " + dir / "slow.csv" +
                           " --truth " + dir / "truth.csv",
                       dir)
                .exit_code,
            0);
  const std::string estimate = kCli + " estimate " + dir / "slow.csv" +
                               " --preset khepera --truth " + dir / "truth.csv" + " -o " +
                               dir / "p.csv";
  CommandResult r = RunCommand(estimate + " --diagnostics " + dir / "d.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string start = "warning: " + dir / "slow.csv" + ": the motion repeats every ";
  ASSERT_NE(r.err.find(start), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", beyond the lag range (max-lag 90): far pairs' lags are cut off and the "
                       "map cannot be trusted; --method robust finds the time scale itself, or "
                       "give --max-lag "),
            std::string::npos)
      << r.err;
  EXPECT_GT(SummaryNumber(r.out, "procrustes error"), 0.5) << r.out;
  EXPECT_NE(ReadFile(dir / "d.json").find("the motion repeats every "), std::string::npos);
  // the lag range it names: about 0.43 of a period of 26.88 s / 0.064 s = 420 steps
  const size_t at = r.err.find("give --max-lag ") + std::string("give --max-lag ").size();
  const int needed = std::stoi(r.err.substr(at));
  EXPECT_NEAR(needed, 0.43 * 420, 15) << r.err;
  r = RunCommand(estimate + " --max-lag " + std::to_string(needed), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("the motion repeats every"), std::string::npos) << r.err;
  EXPECT_LT(SummaryNumber(r.out, "procrustes error"), 0.1) << r.out;
  // the robust method finds the time scale itself: no such warning
  r = RunCommand(estimate + " --method robust", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("the motion repeats every"), std::string::npos) << r.err;
  EXPECT_LT(SummaryNumber(r.out, "procrustes error"), 0.1) << r.out;
}

TEST(MotionScaleCliLong, TheRotationAtItsPresetsSpeedGetsNoWarning) {
  if (!testing::CliHasSimulator()) GTEST_SKIP() << "the executable under test has no simulator";
  TempDir dir;
  const std::string base = testing::BuiltInRecording("khepera-rotate", dir);
  ASSERT_FALSE(base.empty());
  const CommandResult r =
      RunCommand(kCli + " estimate " + base + ".csv --preset khepera -o " + dir / "p.csv", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

}  // namespace
}  // namespace bodyschema
