// Every built-in scenario over its full length: the robot stays in its world
// and upright, its sensors see light and dark, and seeds behave.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "bodyschema/io.hpp"
#include "bodyschema/sim.hpp"
#include "support/run_command.hpp"

namespace bodyschema {
namespace {

struct WorldLimits {
  double half_extent;     // |x|, |y| of the base body stay below this (m)
  double min_uprightness; // z component of the body's z axis
};

// The arena's walls are at 0.5 m; the terrain ends at 1 m.
WorldLimits LimitsFor(const std::string& name) {
  if (name.rfind("quadruped", 0) == 0) return {0.9, 0.5};
  return {0.48, 0.9};  // walls at 0.5 m, the robot 27.5 mm in radius
}

// Each scenario over its full length: ctest's label "long" (the sanitizers' suite
// leaves them out; shorter runs in the other tests execute the same code).
class BuiltInScenarioLong : public ::testing::TestWithParam<std::string> {};

// And the same seed gives the same bytes: this process's run, written as
// `simulate` writes it, is the run's shared recording, which another process
// made (one whole simulation per scenario, not two).
TEST_P(BuiltInScenarioLong, StaysInItsWorldUprightAndEverySensorSeesLightAndDark) {
  const Scenario scenario = LoadScenario(GetParam());
  Simulation sim(scenario);
  std::ostringstream recording;
  RecordingWriter writer(recording, sim.sensor_names());
  const WorldLimits limits = LimitsFor(scenario.name);
  const size_t n = sim.sensor_names().size();
  ASSERT_GE(n, 8u);
  std::vector<bool> lit(n, false), dark(n, false);
  double worst_up = 1.0, widest = 0.0;
  for (int64_t k = 0; k < scenario.steps; ++k) {
    if (k > 0) sim.Step();
    writer.WriteRow(sim.time(), sim.readings());
    const Pose pose = sim.base_pose();
    widest = std::max({widest, std::abs(pose.position[0]), std::abs(pose.position[1])});
    worst_up = std::min(worst_up, sim.base_uprightness());
    for (size_t s = 0; s < n; ++s) {
      const double v = sim.clean_readings()[s];
      ASSERT_TRUE(std::isfinite(sim.readings()[s]));
      ASSERT_GE(v, 0.0);
      ASSERT_LE(v, 1.0);
      (v > 0.0 ? lit : dark)[s] = true;
    }
  }
  EXPECT_LT(widest, limits.half_extent) << "left its world";
  EXPECT_GT(worst_up, limits.min_uprightness) << "fell over";
  EXPECT_EQ(sim.warnings(), std::vector<std::string>{});
  // every sensor, the quadruped's chin one included (the head scan tips it
  // into the light now and then)
  for (size_t s = 0; s < n; ++s) {
    const std::string& name = sim.sensor_names()[s];
    EXPECT_TRUE(lit[s]) << name << " never lit";
    EXPECT_TRUE(dark[s]) << name << " never dark";
  }
  std::cout << scenario.name << ": stayed within |x|,|y| < " << widest
            << " m, uprightness >= " << worst_up << "\n";
  if (GetParam() == "quadruped-two-part") return;  // not among the shared recordings
  testing::TempDir dir;
  const std::string shared = testing::BuiltInRecording(GetParam(), dir);
  ASSERT_FALSE(shared.empty());
  const std::string a = testing::ReadFile(shared + ".csv");
  EXPECT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == recording.str()) << "this process's run differs from the shared recording";
}

// A shorter run (another process) is the start of the whole one, its
// trajectory too, and another seed's is not.
TEST_P(BuiltInScenarioLong, SameSeedSameBytesOtherSeedOtherBytes) {
  if (GetParam() == "quadruped-two-part") {
    GTEST_SKIP() << "its behaviour and its seeds are quadruped-walk's (16 s for no new code)";
  }
  testing::TempDir dir;
  const std::string shared = testing::BuiltInRecording(GetParam(), dir);
  ASSERT_FALSE(shared.empty());
  const std::string a = testing::ReadFile(shared + ".csv");
  const std::string base = std::string(BODYSCHEMA_CLI) + " simulate " + GetParam();
  ASSERT_EQ(testing::RunCommand(
                base + " --steps 1000 -o " + dir / "c.csv" + " --trajectory " + dir / "c.traj", dir)
                .exit_code,
            0);
  const std::string traj = testing::ReadFile(dir / "c.traj");
  EXPECT_EQ(traj, testing::ReadFile(shared + ".traj").substr(0, traj.size()));
  ASSERT_EQ(testing::RunCommand(base + " --steps 1000 --seed 7 -o " + dir / "d.csv", dir)
                .exit_code, 0);
  const std::string c = testing::ReadFile(dir / "c.csv"), d = testing::ReadFile(dir / "d.csv");
  EXPECT_EQ(c, a.substr(0, c.size()));
  EXPECT_EQ(std::count(c.begin(), c.end(), '\n'), std::count(d.begin(), d.end(), '\n'));
  EXPECT_NE(c, d);
}

// (khepera-turret-scan is khepera-turret's behaviour with other parameters:
// tests/cli/simulate_cli_test.cpp runs it)
INSTANTIATE_TEST_SUITE_P(All, BuiltInScenarioLong,
                         ::testing::Values("khepera-rotate", "khepera-random", "khepera-avoid",
                                           "khepera-follow", "quadruped-walk", "khepera-turret",
                                           "quadruped-two-part"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

}  // namespace
}  // namespace bodyschema
