// `bodyschema simulate` end to end, alone and piped into estimate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>
#include <sstream>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/io.hpp"
#include "support/run_command.hpp"

namespace bodyschema {
namespace {

using testing::CommandResult;
using testing::ReadFile;
using testing::RunCommand;
using testing::SummaryNumber;
using testing::TempDir;
using testing::WriteFile;

using testing::kCli;

using testing::Lines;

Matrix ReadPositions(const std::string& path) {
  std::istringstream in(ReadFile(path));
  return ReadPositionsCsv(in, path).positions;
}

TEST(SimulateCli, ListsTheBuiltInScenarios) {
  TempDir dir;
  const CommandResult r = RunCommand(kCli + " simulate --list", dir);
  ASSERT_EQ(r.exit_code, 0);
  for (const char* name :
       {"khepera-rotate ", "khepera-random ", "khepera-avoid ", "khepera-follow ",
        "quadruped-walk ", "khepera-turret ", "khepera-turret-scan ", "quadruped-two-part ",
        "skin-stroke ", "skin-stroke-binary ", "skin-two-patch "}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
  // a heading and eleven scenarios, then the behaviours (tests/sim/behaviour_registry_test.cpp)
  EXPECT_EQ(r.out.substr(0, r.out.find("behaviours")).find("scenarios:"), 0u);
  EXPECT_EQ(std::count(r.out.begin(), r.out.begin() + r.out.find("behaviours"), '\n'), 12);
  // then the example scenario files
  for (const char* file : {"tumbling-cube.json ", "waving-arm.json ", "khepera-kiks-rotate.json ",
                           "khepera-rotate-move.json "}) {
    EXPECT_NE(r.out.find("\n  " + std::string(file)), std::string::npos) << file;
  }
  // every row's second field starts in one column
  std::istringstream lines(r.out);
  size_t column = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("  ", 0) != 0) continue;  // a heading
    const size_t name_end = line.find(' ', 2);
    const size_t start = line.find_first_not_of(' ', name_end);
    if (column == 0) column = start;
    EXPECT_EQ(start, column) << line;
  }
  EXPECT_NE(r.out.find("a commanded turn every 13.44 s"), std::string::npos);
}

TEST(SimulateCli, WritesRecordingTruthAndTrajectory) {
  TempDir dir;
  const CommandResult r =
      RunCommand(kCli + " simulate khepera-random --steps 50 -o " + dir / "r.csv" + " --truth " +
                     dir / "t.csv" + " --trajectory " + dir / "p.csv",
                 dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string recording = ReadFile(dir / "r.csv");
  EXPECT_EQ(recording.rfind("t,light0,light1,light2,light3,light4,light5,light6,light7\n0,", 0), 0u);
  EXPECT_EQ(std::count(recording.begin(), recording.end(), '\n'), 51);
  EXPECT_NE(recording.find("\n0.064,"), std::string::npos);
  const std::string truth = ReadFile(dir / "t.csv");
  EXPECT_EQ(truth.rfind("sensor,x,y,z\nlight0,0.0103,0.0255,0.006\n", 0), 0u) << truth;
  const std::string poses = ReadFile(dir / "p.csv");
  EXPECT_EQ(poses.rfind("step,t,x,y,z,qw,qx,qy,qz\n0,0,", 0), 0u);
  EXPECT_EQ(std::count(poses.begin(), poses.end(), '\n'), 51);
}

TEST(SimulateCli, RotationPipedIntoEstimateRecoversTheKheperaLayout) {
  TempDir dir;
  const CommandResult r = RunCommand(
      kCli + " simulate khepera-rotate -o - --truth " + dir / "truth.csv" + " | " + kCli +
          " estimate - --truth " + dir / "truth.csv",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double procrustes = SummaryNumber(r.out, "procrustes error");
  const double relative = SummaryNumber(r.out, "relative error e_r \\(eq. 8\\)");
  std::cout << "khepera-rotate piped: e_r " << relative << ", procrustes " << procrustes << "\n";
  EXPECT_GE(procrustes, 0.0);
  EXPECT_LT(procrustes, 0.1);
}

// --odometry adds the base's yaw rate; estimate --ego-turn-rate takes it out
// of the sensors and turns each lag into the angle turned over it.
TEST(SimulateCli, OdometryFeedsTheRobustMethodsTurns) {
  TempDir dir;
  const CommandResult r = RunCommand(
      kCli + " simulate khepera-rotate --steps 3000 --odometry -o " + dir / "rec.csv" +
          " --truth " + dir / "truth.csv" + " && " + kCli + " estimate " + dir / "rec.csv" +
          " --method robust --ego-turn-rate turn_rate --truth " + dir / "truth.csv" + " -o " +
          dir / "pos.csv" + " --save-state " + dir / "s.bin" + " --history " + dir / "h.csv",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string recording = ReadFile(dir / "rec.csv");
  EXPECT_EQ(recording.rfind("t,light0,light1,light2,light3,light4,light5,light6,light7,turn_rate\n",
                            0),
            0u);
  // the steady turn of the scenario: 2 pi / 13.44 s less the wheels' slip
  const std::string last = recording.substr(recording.rfind('\n', recording.size() - 2) + 1);
  const double rate = std::stod(last.substr(last.rfind(',') + 1));
  EXPECT_GT(rate, 0.4);
  EXPECT_LT(rate, 0.47);
  EXPECT_NE(r.out.find("(8 sensors, 3000 samples)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lags as the robot's turns"), std::string::npos) << r.out;
  EXPECT_EQ(ReadFile(dir / "pos.csv").find("turn_rate"), std::string::npos);
  const std::string history = ReadFile(dir / "h.csv");
  EXPECT_EQ(history.find("turn_rate"), std::string::npos);
  EXPECT_EQ(std::count(history.begin(), history.end(), '\n'), 1 + 2);  // updates 100 and 200 of 229
  EXPECT_LT(SummaryNumber(r.out, "procrustes error"), 0.1);
  // stopping at row 1234 and resuming on the rest gives the bytes of one run
  // (the first resumed row turns from the saved run's last time)
  std::istringstream lines(recording);
  std::string line, first, rest;
  for (int k = 0; std::getline(lines, line); ++k) {
    if (k == 0) first = rest = line + "\n";
    else (k <= 1234 ? first : rest) += line + "\n";
  }
  testing::WriteFile(dir / "first.csv", first);
  testing::WriteFile(dir / "rest.csv", rest);
  const std::string ego = " --method robust --ego-turn-rate turn_rate";
  ASSERT_EQ(RunCommand(kCli + " estimate " + dir / "first.csv" + ego + " --save-state " +
                           dir / "half.bin" + " -o /dev/null",
                       dir)
                .exit_code,
            0);
  const CommandResult resumed = RunCommand(kCli + " estimate " + dir / "rest.csv" +
                                               " --ego-turn-rate turn_rate --resume " +
                                               dir / "half.bin" + " -o " + dir / "rest_pos.csv",
                                           dir);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(ReadFile(dir / "rest_pos.csv"), ReadFile(dir / "pos.csv"));
  // a state that measures turns needs them on resuming
  const CommandResult no_turns =
      RunCommand(kCli + " estimate " + dir / "rest.csv" + " --resume " + dir / "half.bin", dir);
  EXPECT_EQ(no_turns.exit_code, 2);
  EXPECT_EQ(no_turns.err, "bodyschema: error: option --ego-turn-rate: the state in " +
                              dir / "half.bin" +
                              " measures lags as turns; name the turn-rate column\n");
}

// The user's own robot: an MJCF file with light* sites and a scenario next
// to it, using the built-in arena. This one is the Khepera with the KiKS
// sensor directions (models/examples). Rotating in place, a reading depends on
// where a sensor points, so the TDOAs give the layout of those directions
// (90, 45, 10, -10, -45, -90, 180, 180 degrees), not of the rim positions: the
// two rear sensors look the same way. MDS of the direction arcs is 0.25 from
// the rim layout (Procrustes) whatever the estimator does.
// A sensor moved mid-run: the recording is the unmoved one's until the move,
// the truths differ in that sensor only, and the robust method finds it.
TEST(SimulateCli, AMovedSensorChangesTheRecordingFromItsStepAndIsFollowed) {
  TempDir dir;
  const std::string example = std::string(BODYSCHEMA_MODELS) + "/examples/khepera-rotate-move.json";
  std::string unmoved = ReadFile(example);
  unmoved = unmoved.substr(0, unmoved.find(",\n  \"move_sensor\"")) + "\n}\n";
  WriteFile(dir / "unmoved.json", unmoved);
  auto run = [&](const std::string& arguments) {
    return RunCommand("cd '" + dir.path().string() + "' && " + kCli + " " + arguments, dir);
  };
  const std::string steps = " --steps 9000";
  ASSERT_EQ(run("simulate " + example + steps + " -o moved.csv --truth after.csv "
                 "--truth-before-move before.csv").exit_code, 0);
  ASSERT_EQ(run("simulate unmoved.json" + steps + " -o unmoved.csv --truth unmoved_truth.csv")
                .exit_code,
            0);
  EXPECT_EQ(ReadFile(dir / "before.csv"), ReadFile(dir / "unmoved_truth.csv"));
  const std::vector<std::string> before = Lines(ReadFile(dir / "before.csv")),
                                 after = Lines(ReadFile(dir / "after.csv"));
  ASSERT_EQ(before.size(), after.size());
  for (size_t k = 0; k < before.size(); ++k) {
    EXPECT_EQ(before[k] != after[k], before[k].rfind("light6,", 0) == 0) << before[k];
  }
  // header + 6,000 rows read before the move are the same bytes
  const std::vector<std::string> moved = Lines(ReadFile(dir / "moved.csv")),
                                 still = Lines(ReadFile(dir / "unmoved.csv"));
  ASSERT_EQ(moved.size(), 9001u);
  ASSERT_EQ(still.size(), 9001u);
  EXPECT_TRUE(std::equal(moved.begin(), moved.begin() + 6001, still.begin()));
  EXPECT_NE(std::vector<std::string>(moved.begin() + 6001, moved.end()),
            std::vector<std::string>(still.begin() + 6001, still.end()));
  const CommandResult followed =
      run("estimate moved.csv --method robust --truth after.csv");
  ASSERT_EQ(followed.exit_code, 0) << followed.err;
  EXPECT_NE(followed.out.find("changes followed: 14 restarts of 14 ordered pairs; the most on "
                              "light6's (14 of its 14)"),
            std::string::npos)
      << followed.out;
  const CommandResult steady =
      run("estimate unmoved.csv --method robust --truth unmoved_truth.csv");
  EXPECT_NE(steady.out.find("changes followed: none\n"), std::string::npos) << steady.out;
  // with candidate pairs the rule's half of light6's 14 ordered pairs is out
  // of reach, and the summary says so rather than a bare "none"
  const CommandResult candidates =
      run("estimate moved.csv --method robust --pairs nearest 2 --truth after.csv");
  ASSERT_EQ(candidates.exit_code, 0) << candidates.err;
  EXPECT_NE(candidates.out.find("changes followed: none (with candidate pairs a sensor that "
                                "moved is caught only where most of its pairs are candidates"),
            std::string::npos)
      << candidates.out;
}

// The Khepera whose turret turns on it: two parts, found, each mapped in a
// frame of its own; the truth names the bodies. One part on khepera-rotate.
TEST(SimulateCli, TheTurretsPartsAreFoundAndMappedEachOnItsOwn) {
  TempDir dir;
  auto run = [&](const std::string& arguments) {
    return RunCommand("cd '" + dir.path().string() + "' && " + kCli + " " + arguments, dir);
  };
  ASSERT_EQ(run("simulate khepera-turret --steps 6000 -o t.csv --truth truth.csv").exit_code, 0);
  const std::vector<std::string> truth = Lines(ReadFile(dir / "truth.csv"));
  ASSERT_EQ(truth.size(), 11u);
  EXPECT_EQ(truth[0], "sensor,x,y,z,body");
  EXPECT_EQ(truth[1].substr(truth[1].rfind(',')), ",khepera");
  EXPECT_EQ(truth[10].substr(truth[10].rfind(',')), ",khepera_head");
  const CommandResult parts = run("estimate t.csv --truth truth.csv --parts parts.csv -o pos.csv");
  ASSERT_EQ(parts.exit_code, 0) << parts.err;
  EXPECT_NE(parts.out.find("body parts: 2 (the signals' partial correlations: links share 0."),
            std::string::npos)
      << parts.out;
  EXPECT_NE(parts.out.find("  part 2: light6 light7 light8 light9\n"), std::string::npos);
  EXPECT_NE(parts.out.find("parts against the truth's bodies: adjusted Rand index 1\n"),
            std::string::npos);
  EXPECT_NE(parts.out.find("procrustes error per body (each mapped alone): khepera "),
            std::string::npos);
  EXPECT_EQ(ReadFile(dir / "parts.csv"),
            "sensor,part\nlight0,1\nlight1,1\nlight2,1\nlight3,1\nlight4,1\nlight5,1\n"
            "light6,2\nlight7,2\nlight8,2\nlight9,2\n");
  // each part centred in its own frame
  std::istringstream in(ReadFile(dir / "pos.csv"));
  const SensorPositions positions = ReadPositionsCsv(in, "pos.csv");
  ASSERT_EQ(positions.label_column, "part");
  for (const std::string part : {"1", "2"}) {
    double x = 0.0, y = 0.0;
    for (size_t i = 0; i < positions.names.size(); ++i) {
      if (positions.labels[i] != part) continue;
      x += positions.positions(static_cast<int>(i), 0);
      y += positions.positions(static_cast<int>(i), 1);
    }
    EXPECT_NEAR(x, 0.0, 1e-6) << part;
    EXPECT_NEAR(y, 0.0, 1e-6) << part;
  }
  // a turret that scans on the rotating chassis (its lags swing with its
  // speed), and the quadruped's head on its torso: the cuts find both
  ASSERT_EQ(run("simulate khepera-turret-scan --steps 3000 -o s.csv --truth st.csv").exit_code, 0);
  const CommandResult scan = run("estimate s.csv --truth st.csv --method fused --parts sp.csv");
  ASSERT_EQ(scan.exit_code, 0) << scan.err;
  EXPECT_NE(scan.out.find("body parts: 2 (the signals' partial correlations"), std::string::npos)
      << scan.out;
  EXPECT_NE(scan.out.find("parts against the truth's bodies: adjusted Rand index 1\n"),
            std::string::npos);
  ASSERT_EQ(run("simulate quadruped-two-part --steps 10000 -o q.csv --truth qt.csv").exit_code, 0);
  const CommandResult quadruped =
      run("estimate q.csv --preset quadruped --truth qt.csv --parts qp.csv");
  EXPECT_NE(quadruped.out.find("body parts: 2 (the signals' partial correlations"),
            std::string::npos)
      << quadruped.out;
  EXPECT_NE(quadruped.out.find("parts against the truth's bodies: adjusted Rand index 1\n"),
            std::string::npos);
  // a fixed count, and a one-part robot: no cut, then the spreads' silhouettes
  const CommandResult three = run("estimate t.csv --num-parts 3");
  EXPECT_NE(three.out.find("body parts: 3 (--num-parts, the signals' partial correlations: links "
                           "share 0.363, cut at normalized cuts 0.0679, 0.837)"),
            std::string::npos)
      << three.out;
  ASSERT_EQ(run("simulate khepera-rotate --steps 3000 -o r.csv --truth rt.csv").exit_code, 0);
  EXPECT_EQ(Lines(ReadFile(dir / "rt.csv"))[0], "sensor,x,y,z");  // one body: no column
  const CommandResult one = run("estimate r.csv --parts one.csv");
  EXPECT_NE(one.out.find("body parts: 1 (the signals' partial correlations: links share 0.714, "
                         "the best cut 0.858; a cut needs below 0.45; then chosen by the mean "
                         "silhouette of each split of the correlation spreads: "),
            std::string::npos)
      << one.out;
  EXPECT_EQ(Lines(ReadFile(dir / "one.csv"))[8], "light7,1");
}

TEST(SimulateCli, UserSuppliedModelRunsEndToEnd) {
  TempDir dir;
  WriteFile(dir / "my_robot.xml", ReadFile(std::string(BODYSCHEMA_MODELS) +
                                           "/examples/khepera_kiks.xml"));
  WriteFile(dir / "mine.json",
            "{\"models\": [\"arena.xml\", \"my_robot.xml\"], \"light\": [0, 0, 0.5],"
            " \"steps\": 10000, \"behaviour\": {\"type\": \"khepera-rotate\"}}");
  const CommandResult r = RunCommand(
      kCli + " simulate " + dir / "mine.json" + " -o " + dir / "r.csv" + " --truth " +
          dir / "t.csv" + " && " + kCli + " estimate " + dir / "r.csv" + " --truth " +
          dir / "t.csv" + " -o " + dir / "est.csv",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double to_rim = SummaryNumber(r.out, "procrustes error");
  Matrix directions(8, 2);
  const double degrees[8] = {90, 45, 10, -10, -45, -90, 180, 180};
  for (int i = 0; i < 8; ++i) {
    directions(i, 0) = std::cos(degrees[i] * M_PI / 180);
    directions(i, 1) = std::sin(degrees[i] * M_PI / 180);
  }
  const double to_directions = ProcrustesError(directions, ReadPositions(dir / "est.csv"));
  std::cout << "KiKS khepera rotating: procrustes " << to_rim << " to the rim, "
            << to_directions << " to the pointing directions\n";
  EXPECT_LT(to_directions, 0.1);
  EXPECT_GT(to_rim, 0.15);
  EXPECT_LT(to_rim, 0.35);
}

// Done-when of the simulator: estimate on each built-in scenario's recording
// (default length, seed 1) gives a sensible layout. The bounds sit above
// what seeds 1-8 give (docs/results.md), below what a scrambled layout gets (about 1).
struct SensibleLayout {
  std::string scenario, preset;
  double max_procrustes;
};
void PrintTo(const SensibleLayout& c, std::ostream* os) { *os << c.scenario; }

// label "long", as BuiltInScenarioLong
class SimulateEstimateLayoutLong : public ::testing::TestWithParam<SensibleLayout> {};

TEST_P(SimulateEstimateLayoutLong, EstimateOnTheRecordingGivesASensibleLayout) {
  TempDir dir;
  const SensibleLayout& c = GetParam();
  const std::string recording = testing::BuiltInRecording(c.scenario, dir);
  ASSERT_FALSE(recording.empty());
  const CommandResult r = RunCommand(kCli + " estimate " + recording + ".csv --preset " +
                                         c.preset + " --truth " + recording + ".truth.csv",
                                     dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double procrustes = SummaryNumber(r.out, "procrustes error");
  const double relative = SummaryNumber(r.out, "relative error e_r \\(eq. 8\\)");
  std::cout << c.scenario << ": e_r " << relative << ", procrustes " << procrustes << "\n";
  EXPECT_GE(procrustes, 0.0);
  EXPECT_LT(procrustes, c.max_procrustes);
}

INSTANTIATE_TEST_SUITE_P(
    BuiltIn, SimulateEstimateLayoutLong,
    ::testing::Values(SensibleLayout{"khepera-random", "khepera", 0.2},
                      SensibleLayout{"khepera-avoid", "khepera", 0.2},
                      SensibleLayout{"khepera-follow", "khepera", 0.3},
                      SensibleLayout{"quadruped-walk", "quadruped", 0.3}),
    [](const auto& info) {
      std::string name = info.param.scenario;
      for (char& ch : name) ch = ch == '-' ? '_' : ch;
      return name;
    });

// The fused method against every other on each built-in motion (default
// length, seed 1): never worse than the best of them, and within the
// targets of docs/results.md ("Every method beside the signal-similarity
// peer"; means over 10 seeds there).
struct FusedCase {
  std::string scenario, preset;
  double max_procrustes;
};
void PrintTo(const FusedCase& c, std::ostream* os) { *os << c.scenario; }
class FusedOnBuiltInLong : public ::testing::TestWithParam<FusedCase> {};

TEST_P(FusedOnBuiltInLong, TheFusedMapIsTheBestOfTheMethods) {
  TempDir dir;
  const FusedCase& c = GetParam();
  const std::string recording = testing::BuiltInRecording(c.scenario, dir);
  ASSERT_FALSE(recording.empty());
  std::map<std::string, double> procrustes;
  for (const char* method : {"paper", "robust", "similarity", "fused"}) {
    const CommandResult r =
        RunCommand(kCli + " estimate " + recording + ".csv --preset " + c.preset + " --truth " +
                       recording + ".truth.csv --method " + method + " -o " + dir / "p.csv",
                   dir);
    ASSERT_EQ(r.exit_code, 0) << method << ": " << r.err;
    procrustes[method] = SummaryNumber(r.out, "procrustes error");
    std::cout << c.scenario << ", " << method << ": procrustes " << procrustes[method] << "\n";
  }
  EXPECT_LT(procrustes["fused"], c.max_procrustes);
  for (const char* other : {"paper", "robust", "similarity"}) {
    EXPECT_LT(procrustes["fused"], procrustes[other]) << other;
  }
}

INSTANTIATE_TEST_SUITE_P(BuiltIn, FusedOnBuiltInLong,
                         ::testing::Values(FusedCase{"khepera-rotate", "khepera", 0.02},
                                           FusedCase{"khepera-random", "khepera", 0.06},
                                           FusedCase{"khepera-avoid", "khepera", 0.06},
                                           FusedCase{"khepera-follow", "khepera", 0.05},
                                           FusedCase{"quadruped-walk", "quadruped", 0.2}),
                         [](const auto& info) {
                           std::string name = info.param.scenario;
                           for (char& ch : name) ch = ch == '-' ? '_' : ch;
                           return name;
                         });

TEST(SimulateCli, GenericBehavioursRunOnTheExamples) {
  TempDir dir;
  for (const char* example : {"tumbling-cube", "waving-arm"}) {
    const CommandResult r = RunCommand(kCli + " simulate " + std::string(BODYSCHEMA_MODELS) +
                                           "/examples/" + example + ".json --steps 600 -o " +
                                           dir / "r.csv",
                                       dir);
    ASSERT_EQ(r.exit_code, 0) << example << ": " << r.err;
    EXPECT_EQ(r.err, "") << example;
    const std::string recording = ReadFile(dir / "r.csv");
    EXPECT_EQ(std::count(recording.begin(), recording.end(), '\n'), 601) << example;
    EXPECT_EQ(recording.find("nan"), std::string::npos);
  }
}

struct BadSimulate {
  std::string name, arguments, message;
  int exit_code;
};
void PrintTo(const BadSimulate& c, std::ostream* os) { *os << c.name; }

class SimulateCliBadInput : public ::testing::TestWithParam<BadSimulate> {};

TEST_P(SimulateCliBadInput, OneLineErrorAndNonZeroExit) {
  TempDir dir;
  WriteFile(dir / "broken.json", "{\"models\": [\"arena.xml\"]");
  WriteFile(dir / "nolight.json",
            "{\"models\": [\"arena.xml\"], \"behaviour\": {\"type\": \"sinusoid\"}}");
  WriteFile(dir / "head.json",
            "{\"models\": [\"terrain.xml\", \"quadruped.xml\"], \"behaviour\": {\"type\":"
            " \"quadruped-walk\", \"neck_tilt_min\": 1, \"neck_tilt_max\": 0}}");
  WriteFile(dir / "move.json",
            "{\"models\": [\"arena.xml\", \"khepera.xml\"], \"behaviour\": {\"type\":"
            " \"khepera-rotate\"}, \"move_sensor\": {\"sensor\": \"light12\", \"at_step\": 5}}");
  std::string arguments = GetParam().arguments, message = GetParam().message;
  for (std::string* s : {&arguments, &message}) {
    for (size_t at; (at = s->find("$D")) != std::string::npos;) s->replace(at, 2, dir.path().string());
    for (size_t at; (at = s->find("$MODELS")) != std::string::npos;) {
      s->replace(at, 7, BODYSCHEMA_MODELS);
    }
  }
  const CommandResult r = RunCommand(kCli + " simulate " + arguments, dir);
  EXPECT_EQ(r.exit_code, GetParam().exit_code) << r.err;
  const std::string expected = "bodyschema: error: " + message;
  EXPECT_EQ(r.err.substr(0, expected.size()), expected) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, SimulateCliBadInput,
    ::testing::Values(
        BadSimulate{"UnknownScenario", "khepera-dance -o $D/r.csv",
                    "khepera-dance: no such scenario file or built-in scenario", 1},
        BadSimulate{"NoOutput", "khepera-rotate", "simulate needs -o RECORDING.csv", 2},
        BadSimulate{"NoScenario", "-o $D/r.csv", "simulate needs a SCENARIO (or --list)", 2},
        BadSimulate{"Steps", "khepera-rotate --steps 0 -o $D/r.csv",
                    "option --steps 0: must be >= 1", 2},
        BadSimulate{"Noise", "khepera-rotate --noise -1 -o $D/r.csv",
                    "option --noise -1: must be >= 0", 2},
        BadSimulate{"BrokenJson", "$D/broken.json -o $D/r.csv",
                    "$D/broken.json:1:25: invalid JSON: syntax error", 1},
        BadSimulate{"NoLightSensor", "$D/nolight.json -o $D/r.csv",
                    "$D/nolight.json: the model has no light sensor", 1},
        BadSimulate{"EmptyHeadRange", "$D/head.json -o $D/r.csv",
                    "$D/head.json: 'behaviour.neck_tilt_max': must be >= neck_tilt_min", 1},
        BadSimulate{"MoveOfAnUnknownSensor", "$D/move.json -o $D/r.csv",
                    "$D/move.json: 'move_sensor.sensor': no light sensor 'light12' in the model "
                    "(it has light0 .. light7)", 1},
        BadSimulate{"MoveAfterTheEnd",
                    "$MODELS/examples/khepera-rotate-move.json --steps 6000 -o $D/r.csv",
                    "$MODELS/examples/khepera-rotate-move.json: 'move_sensor.at_step': 6000 is not "
                    "before the run's end (6000 steps)", 1},
        BadSimulate{"TruthBeforeMoveWithoutAMove",
                    "$MODELS/examples/waving-arm.json -o $D/r.csv --truth-before-move $D/b.csv",
                    "option --truth-before-move: $MODELS/examples/waving-arm.json moves no sensor "
                    "(no move_sensor)", 2},
        BadSimulate{"UnwritableOutput", "khepera-rotate --steps 5 -o /nonexistent/dir/r.csv",
                    "/nonexistent/dir/r.csv: cannot write file", 1}),
    [](const auto& info) { return info.param.name; });

// A misspelt scenario, key, behaviour or parameter gets the name it meant.
TEST(SimulateCli, ATypoInAScenarioIsNamedWithTheNearestValidName) {
  TempDir dir;
  const std::string models = "\"models\": [\"arena.xml\", \"khepera.xml\"]";
  const std::pair<std::string, std::string> cases[] = {
      {"{" + models + ", \"behavior\": {\"type\": \"khepera-rotate\"}}",
       "'behavior': unknown key (did you mean 'behaviour'?)"},
      {"{" + models + ", \"behaviour\": {\"type\": \"khepera-rotat\"}}",
       "'behaviour.type': 'khepera-rotat' is not one of khepera-rotate, khepera-turret, "
       "khepera-random, khepera-avoid, khepera-follow, quadruped-walk, finger-strokes, "
       "free-body-script, "
       "sinusoid (did you mean 'khepera-rotate'?)"},
      {"{" + models + ", \"behaviour\": {\"type\": \"khepera-rotate\", \"turn_perid\": 9}}",
       "'behaviour.turn_perid': unknown parameter for khepera-rotate (did you mean "
       "'turn_period'?)"},
  };
  for (const auto& [text, message] : cases) {
    WriteFile(dir / "s.json", text);
    const CommandResult r =
        RunCommand(kCli + " simulate " + dir / "s.json" + " --steps 5 -o " + dir / "r.csv", dir);
    EXPECT_EQ(r.exit_code, 1) << text;
    EXPECT_EQ(r.err, "bodyschema: error: " + dir / "s.json" + ": " + message + "\n");
  }
  const CommandResult built_in = RunCommand(kCli + " simulate khepera-rotat -o " + dir / "r.csv", dir);
  EXPECT_EQ(built_in.err, "bodyschema: error: khepera-rotat: no such scenario file or built-in "
                          "scenario (did you mean 'khepera-rotate'?) (see simulate --list)\n");
}

}  // namespace
}  // namespace bodyschema
