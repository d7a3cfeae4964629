// `estimate --format arrivals --model point-source` through the real binary:
// a skin in metres with its sources, and every bad input in one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "bodyschema/format.hpp"
#include "bodyschema/io.hpp"
#include "support/arrival_events.hpp"
#include "support/recording_csv.hpp"
#include "support/run_command.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

using testing::CommandResult;
using testing::kCli;
using testing::ReadFile;
using testing::RunCommand;
using testing::SummaryNumber;
using testing::TempDir;
using testing::WriteFile;

// A skin patch of 12 taxels (0.2 m), 60 touches of a 20 m/s surface wave,
// onsets to 0.2 ms, 10% of the cells missing.
testing::EventSet WriteSmallSkin(const TempDir& dir) {
  std::mt19937_64 rng(5);
  const Matrix layout = testing::UniformLayout(12, 2, 0.2, rng);
  const auto names = testing::SensorNames(12, "t");
  const testing::EventSet set = testing::SkinEvents(layout, 60, 0.2, 20.0, {2e-4, 0.1, 0.0}, 6);
  WriteFile(dir / "touches.csv", testing::ArrivalsCsv(names, set));
  WriteFile(dir / "truth.csv", testing::PositionsCsv(names, layout));
  return set;
}

TEST(PointSourceCli, ASkinComesOutInMetresWithItsSourcesAndTheSameTwice) {
  TempDir dir;
  const testing::EventSet set = WriteSmallSkin(dir);
  const std::string command = kCli + " estimate " + dir / "touches.csv" +
                              " --format arrivals --model point-source --speed 20 --truth " +
                              dir / "truth.csv" + " --sources ";
  const CommandResult r = RunCommand(command + dir / "sources.csv -o " + dir / "a.csv", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("model: point-source, dim 2, speed 20; events used 60 of 60; cells "
                       "rejected as wild 0 of "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("sources too far to place 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("units: m\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sources written to "), std::string::npos) << r.out;
  EXPECT_LE(SummaryNumber(r.out, "procrustes error"), 0.02);
  // a row per touch, named as in the input, emitted when it was touched
  std::istringstream sources(ReadFile(dir / "sources.csv"));
  std::string line;
  std::getline(sources, line);
  EXPECT_EQ(line, "event,x,y,direction_x,direction_y,emission_time,far");
  int rows = 0;
  std::vector<double> time_errors;
  while (std::getline(sources, line)) {
    const std::string label = line.substr(0, line.find(','));
    EXPECT_EQ(label, "e" + std::to_string(rows));
    const double emitted = std::stod(line.substr(line.rfind(',', line.size() - 3) + 1));
    time_errors.push_back(std::abs(emitted - set.emitted[rows]));
    EXPECT_EQ(line.back(), '0');
    ++rows;
  }
  EXPECT_EQ(rows, 60);
  // the touch times to a few onset errors (0.2 ms; of a 10 s range)
  std::nth_element(time_errors.begin(), time_errors.begin() + 30, time_errors.end());
  EXPECT_LT(time_errors[30], 1e-3);
  ASSERT_EQ(RunCommand(command + dir / "sources2.csv -o " + dir / "b.csv", dir).exit_code, 0);
  EXPECT_EQ(ReadFile(dir / "a.csv"), ReadFile(dir / "b.csv"));
  EXPECT_EQ(ReadFile(dir / "sources.csv"), ReadFile(dir / "sources2.csv"));
}

TEST(PointSourceCli, BadOptionsGetOneLineAndExitCodeTwo) {
  TempDir dir;
  WriteSmallSkin(dir);
  const std::string run = kCli + " estimate " + dir / "touches.csv" + " --format arrivals ";
  const std::pair<std::string, std::string> cases[] = {
      {"--model poin-source",
       "option --model poin-source: must be pairwise, far-field, point-source or auto (did you "
       "mean 'point-source'?)"},
      {"--model point-source --dim 1",
       "option --dim 1: --model point-source needs 2 (sources on a patch) or 3 (a room)"},
      {"--sources " + (dir / "s.csv"),
       "option --sources " + (dir / "s.csv") +
           ": needs --model point-source (only it places the sources)"},
      {"--model far-field --sources " + (dir / "s.csv"),
       "option --sources " + (dir / "s.csv") +
           ": needs --model point-source (only it places the sources)"},
      {"--model point-source --frame anchor:t0,t1 --sources " + (dir / "s.csv"),
       "option --sources " + (dir / "s.csv") +
           ": not with --frame anchor:t0,t1 (the sources stay in the estimate's frame)"},
      {"--model point-source --statistic upper",
       "option --statistic upper: not with --model point-source (the model uses every event, "
       "not a statistic)"},
      {"--model point-source --history " + (dir / "h.csv"),
       "option --history: not with --model point-source (one fit of all events)"},
      {"--model point-source --sources " + (dir / "touches.csv"),
       "option --sources " + (dir / "touches.csv") + ": is the input arrival times"},
      // --model auto: the model is not known before the end
      {"--model aut",
       "option --model aut: must be pairwise, far-field, point-source or auto (did you mean "
       "'auto'?)"},
      {"--model auto --history " + (dir / "h.csv"),
       "option --history: not with --model auto (one fit of all events)"},
      {"--model auto --sources " + (dir / "s.csv"),
       "option --sources " + (dir / "s.csv") +
           ": needs --model point-source (only it places the sources)"},
  };
  for (const auto& [options, message] : cases) {
    const CommandResult r = RunCommand(run + options, dir);
    EXPECT_EQ(r.exit_code, 2) << options << ": " << r.err;
    EXPECT_EQ(r.err, "bodyschema: error: " + message + "\n") << options;
  }
  // the recording path has no sources
  const CommandResult series =
      RunCommand(kCli + " estimate " + dir / "touches.csv" + " --sources " + dir / "s.csv", dir);
  EXPECT_EQ(series.exit_code, 2);
  EXPECT_EQ(series.err, "bodyschema: error: option --sources: only with --format arrivals\n");
}

// The speed scales the whole fit, so the times alone never contradict it; a
// known distance does: the speed it implies is in the summary, and a speed
// a unit off (cm/s for m/s) gets a warning naming both. (Long: two skin
// fits, 7.5 s under ASan.)
TEST(PointSourceCliLong, ASpeedTheKnownDistanceContradictsIsNamed) {
  TempDir dir;
  const testing::EventSet set = WriteSmallSkin(dir);
  const double distance =
      std::hypot(set.layout(0, 0) - set.layout(1, 0), set.layout(0, 1) - set.layout(1, 1));
  const std::string command = kCli + " estimate " + dir / "touches.csv" +
                              " --format arrivals --model point-source --known-distance t1,t2," +
                              FormatNumber(distance) + " --speed ";
  CommandResult r = RunCommand(command + "20", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const double implied = SummaryNumber(r.out, "speed from the known distance");
  EXPECT_NEAR(implied, 20.0, 2.0) << r.out;
  r = RunCommand(command + "2000", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + dir / "touches.csv" +
                       ": --speed 2000 contradicts --known-distance: the fit puts t1 and t2 "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("check the speed and its unit, or the distance\n"), std::string::npos);
  // the same positions either way: the distance sets the scale
  EXPECT_NEAR(SummaryNumber(r.out, "speed from the known distance"), implied, 1e-6 * implied);
}

TEST(PointSourceCli, TooFewSensorsAreRefusedNamingTheFile) {
  TempDir dir;
  WriteFile(dir / "three.csv", "a,b,c\n0,1,1\n1,0,1\n1,1,0\n0.5,1,0.2\n0.1,0.3,0.9\n");
  const CommandResult r = RunCommand(
      kCli + " estimate " + dir / "three.csv" + " --format arrivals --model point-source", dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("the point-source model in 2D needs at least 4 sensors"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

}  // namespace
}  // namespace bodyschema
