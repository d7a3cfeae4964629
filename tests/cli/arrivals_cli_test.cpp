// `estimate --format arrivals` through the real binary: the Pyramic targets,
// synthetic skins, the output formats, the history, and every bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "bodyschema/format.hpp"
#include "bodyschema/io.hpp"
#include "support/arrival_events.hpp"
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
using testing::kPyramic;
using testing::RmsRadius;

// The real data set, wild values left in: the two targets.
TEST(ArrivalsCli, PyramicMeanPathIn2DIsWithinOnePointFivePercentOfTheHorizontalProjection) {
  TempDir dir;
  const CommandResult r = RunCommand(kCli + " estimate " + kPyramic + "arrivals.csv" +
                                         " --format arrivals --truth " + kPyramic + "calibrated_xy.csv",
                                     dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("arrivals: " + kPyramic + "arrivals.csv (48 sensors, 540 events)"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("statistic: mean (auto: stress"), std::string::npos) << r.out;
  const double error = SummaryNumber(r.out, "procrustes error");
  EXPECT_GE(error, 0.0);
  EXPECT_LE(error, 0.015);
  // e_r is 0.217 here: its frame sensor, mic0, sits near the centroid, and the summary says so
  EXPECT_GT(SummaryNumber(r.out, "relative error e_r \\(eq. 8\\)"), 3 * error);
  EXPECT_NE(r.out.find("(e_r is measured in a frame that one sensor fixes, mic0, at 0.29 of the "
                       "layout's RMS radius from its centroid: an error in that sensor turns the "
                       "whole frame; the Procrustes error fits the frame to every sensor)\n"),
            std::string::npos)
      << r.out;
}

// label long: the whole Pyramic recording in 3D (11 s under ASan; the far
// field's code runs there in FarField's tests)
TEST(ArrivalsCliLong, PyramicFarFieldIn3DIsWithinOnePercentAndInMetres) {
  TempDir dir;
  const CommandResult r = RunCommand(kCli + " estimate " + kPyramic + "arrivals.csv" +
                                         " --format arrivals --model far-field --speed 345.08736"
                                         " --dim 3 --truth " + kPyramic + "calibrated.csv -o " +
                                         dir / "mics.csv",
                                     dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("units: m\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("events used 540 of 540"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("(e_r is measured"), std::string::npos) << r.out;  // e_r 0.006 here
  const double error = SummaryNumber(r.out, "procrustes error");
  EXPECT_GE(error, 0.0);
  EXPECT_LE(error, 0.01);
  // metric: the array's size comes out within 1% of the calibrated one
  const Matrix fit = ReadPositionsCsv(dir / "mics.csv").positions;
  const Matrix truth = ReadPositionsCsv(kPyramic + "calibrated.csv").positions;
  EXPECT_NEAR(RmsRadius(fit) / RmsRadius(truth), 1.0, 0.01);
}

// A skin patch of 30 taxels, 600 touches, timing noise and 20% missing cells.
void WriteSkin(const TempDir& dir, unsigned seed = 1) {
  std::mt19937_64 rng(seed);
  const Matrix layout = testing::UniformLayout(30, 2, 1.0, rng);
  const auto names = testing::SensorNames(30, "t");
  const auto set = testing::SkinEvents(layout, 600, 1.0, 2.0, {0.005, 0.2, 0.0}, seed);
  WriteFile(dir / "touches.csv", testing::ArrivalsCsv(names, set));
  WriteFile(dir / "truth.csv", testing::PositionsCsv(names, layout));
}

TEST(ArrivalsCli, ASkinComesOutWithinFivePercentWithoutAModelAndTheSameTwice) {
  TempDir dir;
  WriteSkin(dir);
  const std::string command = kCli + " estimate " + dir / "touches.csv" +
                              " --format arrivals --truth " + dir / "truth.csv" + " -o ";
  const CommandResult r = RunCommand(command + dir / "a.csv", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("statistic: upper (auto"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("units: arrival-time units, up to scale"), std::string::npos);
  EXPECT_LE(SummaryNumber(r.out, "procrustes error"), 0.05);
  ASSERT_EQ(RunCommand(command + dir / "b.csv", dir).exit_code, 0);
  EXPECT_EQ(ReadFile(dir / "a.csv"), ReadFile(dir / "b.csv"));
  // from standard input, the same
  ASSERT_EQ(RunCommand("cat " + dir / "touches.csv" + " | " + kCli +
                           " estimate - --format arrivals -o " + dir / "c.csv",
                       dir).exit_code, 0);
  EXPECT_EQ(ReadFile(dir / "a.csv"), ReadFile(dir / "c.csv"));
}

TEST(ArrivalsCli, EventsSeenByFewerThanTwoSensorsAreSkippedWithACount) {
  TempDir dir;
  WriteFile(dir / "ev.csv", "a,b,c\n0,1,1\n5,,\n0,1,1.5\n,,\n1,0,1\n3,3.5,3\n");
  const CommandResult r = RunCommand(kCli + " estimate " + dir / "ev.csv" + " --format arrivals", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(3 sensors, 6 events, 2 skipped: seen by fewer than two sensors)"),
            std::string::npos) << r.out;
}

TEST(ArrivalsCli, HistoryHasARowEveryKEventsAndAtTheEnd) {
  TempDir dir;
  WriteSkin(dir);
  const CommandResult r = RunCommand(kCli + " estimate " + dir / "touches.csv" +
                                         " --format arrivals --truth " + dir / "truth.csv" +
                                         " --history " + dir / "h.csv" + " --history-every 250",
                                     dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream history(ReadFile(dir / "h.csv"));
  std::string line;
  std::getline(history, line);
  EXPECT_EQ(line.rfind("event,statistic,relative_error,procrustes_error,t1_x,t1_y,t2_x,", 0), 0u)
      << line;
  std::vector<std::string> events;
  while (std::getline(history, line)) events.push_back(line.substr(0, line.find(',')));
  EXPECT_EQ(events, (std::vector<std::string>{"250", "500", "600"}));
}

// The far-field fit's refusals reach the user as one line naming the file,
// exit code 1, and no output written.
TEST(ArrivalsCli, AFarFieldTableTheModelDoesNotFitIsRefusedInOneLine) {
  TempDir dir;
  std::mt19937_64 rng(12);
  const Matrix layout = testing::BallLayout(16, 3, 0.15, rng);
  const auto names = testing::SensorNames(16, "mic", 0);
  // a third of the cells wild
  WriteFile(dir / "wild.csv",
            testing::ArrivalsCsv(
                names, testing::FarFieldEvents(layout, 100, 343.0, {2e-6, 0.0, 0.3, 5e-3}, 4)));
  // plane waves in the horizontal plane, fitted in 3D
  auto flat = testing::FarFieldEvents(testing::BallLayout(16, 2, 0.15, rng), 200, 343.0,
                                      {2e-6, 0.0, 0.0}, 5);
  WriteFile(dir / "flat.csv", testing::ArrivalsCsv(names, flat));
  for (const auto& [file, message] :
       {std::pair{std::string("wild.csv"), std::string(": the far-field model fits only ")},
        std::pair{std::string("flat.csv"),
                  std::string(": the events' directions do not span 3 dimensions")}}) {
    const CommandResult r = RunCommand(kCli + " estimate " + dir / file +
                                           " --format arrivals --model far-field --speed 343 "
                                           "--dim 3 -o " +
                                           dir / "out.csv",
                                       dir);
    EXPECT_EQ(r.exit_code, 1) << file;
    EXPECT_EQ(r.err.rfind("bodyschema: error: " + dir / file + message, 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.csv")) << file;
  }
}

// Each format from -o's extension; the metric ones need a scale.
TEST(ArrivalsCli, OutputFormatsByExtensionWithTheirUnits) {
  TempDir dir;
  // a small 3D array of ten microphones and 120 plane waves
  std::mt19937_64 rng(4);
  const auto set = testing::FarFieldEvents(testing::UniformLayout(10, 3, 0.2, rng), 120, 343.0,
                                           {1e-6, 0.1, 0.0}, 4);
  WriteFile(dir / "array.csv", testing::ArrivalsCsv(testing::SensorNames(10, "mic", 0), set));
  const std::string far_field = kCli + " estimate " + dir / "array.csv" +
                                " --format arrivals --model far-field --dim 3 --speed 343 -o ";
  for (const char* file : {"p.json", "p.yaml", "p.urdf", "odas.cfg", "p.csv"}) {
    const CommandResult r = RunCommand(far_field + dir / file, dir);
    ASSERT_EQ(r.exit_code, 0) << file << ": " << r.err;
  }
  EXPECT_NE(ReadFile(dir / "p.json").find("\"units\": \"m\",\n  \"metres\": true,\n  \"dimensions\": 3"),
            std::string::npos);
  EXPECT_NE(ReadFile(dir / "p.yaml").find("  - name: \"mic9\"\n    position: ["), std::string::npos);
  EXPECT_NE(ReadFile(dir / "p.urdf").find("<link name=\"mic9\"/>"), std::string::npos);
  EXPECT_NE(ReadFile(dir / "odas.cfg").find("mics = (\n    # mic0\n"), std::string::npos);
  // --output-format overrides the extension; "-" is standard output
  const CommandResult r = RunCommand(far_field + "- --output-format json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, ReadFile(dir / "p.json"));
  // the time-series path in metres through --known-distance
  WriteFile(dir / "rec.csv", "a,b,c\n1,2,3\n");
  EXPECT_EQ(RunCommand(kCli + " estimate " + dir / "rec.csv" + " -o " + dir / "r.urdf", dir).err,
            "bodyschema: error: option -o " + dir / "r.urdf" +
                ": urdf positions are in metres, but these would be in TDOA samples: give "
                "--known-distance A,B,D (D in metres)\n");
}

using testing::HaveGnuplot;

// label long: gnuplot twice (13 s under ASan; the plot and report code runs
// there in EstimatePictures' tests)
TEST(ArrivalsCliLong, PlotAndReportShowTheLayoutInItsUnits) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  TempDir dir;
  WriteSkin(dir);
  CommandResult r = RunCommand(kCli + " estimate " + dir / "touches.csv" + " --format arrivals" +
                                   " --plot " + dir / "l.svg" + " --report " + dir / "rep",
                               dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(ReadFile(dir / "l.svg").find("arrival-time units, up to scale"), std::string::npos);
  const std::string page = ReadFile(dir / "rep/report.html");
  EXPECT_NE(page.find("fenced statistic of |t_j - t_i| over the events"), std::string::npos);
  EXPECT_NE(page.find("statistic"), std::string::npos);
  // the far-field model has no dissimilarities: no heat map, metres in the caption
  r = RunCommand(kCli + " estimate " + kPyramic + "arrivals.csv --format arrivals --model far-field"
                     " --speed 345.08736 --dim 3 --report " + dir / "ff",
                 dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string far = ReadFile(dir / "ff/report.html");
  EXPECT_EQ(far.find("tdoa.png"), std::string::npos);
  EXPECT_NE(far.find("The estimated positions, in m "), std::string::npos);
}

TEST(ArrivalsCli, BadInputGetsOneLineAndAnExitCode) {
  TempDir dir;
  WriteFile(dir / "ev.csv", "event,a,b,c\ne1,0,1,2\ne2,1,0,\ne3,2,1,0\n");
  WriteFile(dir / "never.csv", "a,b,c\n0,1,\n1,0,\n");
  WriteFile(dir / "lonely.csv", "a,b\n1,\n,2\n");
  WriteFile(dir / "wide.csv", "a,b\n1,2,3\n");
  const std::string ev = " estimate " + dir / "ev.csv" + " --format arrivals";
  struct Case { std::string args, message; int code; };
  const Case cases[] = {
      {ev + " --speed 0",
       "option --speed 0: needs --model far-field, point-source or auto (a pairwise statistic "
       "has no metric scale; give --known-distance A,B,D instead)",
       2},
      {ev + " --model far-field --speed 0",
       "option --speed 0: must be a number > 0 (343 for sound in air, in m/s)", 2},
      {ev + " --model far-field --speed -343",
       "option --speed -343: must be a number > 0 (343 for sound in air, in m/s)", 2},
      {ev + " --model near-field",
       "option --model near-field: must be pairwise, far-field, point-source or auto (did you mean "
       "'far-field'?)",
       2},
      {ev + " --statistic max", "option --statistic max: must be auto, mean or upper", 2},
      {ev + " --model far-field --statistic mean",
       "option --statistic mean: not with --model far-field (the model uses every event, not a "
       "statistic)",
       2},
      {ev + " --model far-field --history " + dir / "h.csv",
       "option --history: not with --model far-field (one fit of all events)", 2},
      {ev + " --window 40", "option --window: only for recordings, not with --format arrivals", 2},
      {ev + " --save-state " + dir / "s.state",
       "option --save-state: only for recordings, not with --format arrivals", 2},
      {ev + " --method robust", "option --method: only for recordings, not with --format arrivals",
       2},
      {ev + " --parts " + dir / "p.csv",
       "option --parts: only for recordings, not with --format arrivals", 2},
      {ev + " --num-parts 2", "option --num-parts: only for recordings, not with --format arrivals",
       2},
      {ev + " --ego-turn-rate yaw",
       "option --ego-turn-rate: only for recordings, not with --format arrivals", 2},
      {ev + " --dim 4", "option --dim 4: must be 1, 2 or 3", 2},
      {ev + " -o " + dir / "p.txt",
       "option -o " + dir / "p.txt" +
           ": unknown extension; use .csv, .json, .yaml, .urdf or .cfg (ODAS), or name the format "
           "with --output-format",
       2},
      {ev + " --output-format xml",
       "option --output-format xml: must be csv, json, yaml, urdf or odas", 2},
      {ev + " -o " + dir / "p.urdf",
       "option -o " + dir / "p.urdf" +
           ": urdf positions are in metres, but these would be in arrival-time units, up to scale: "
           "give --known-distance A,B,D (D in metres) or, with a model, --model "
           "far-field|point-source|auto --speed C (m/s)",
       2},
      {ev + " --known-distance a,x,1", "option --known-distance a,x,1: no sensor 'x' in the input",
       2},
      {ev + " --known-distance a,b,0",
       "option --known-distance a,b,0: the distance must be a number > 0", 2},
      {" estimate " + dir / "ev.csv" + " --format spikes",
       "option --format spikes: must be series or arrivals", 2},
      {" estimate " + dir / "ev.csv" + " --model far-field",
       "option --model: only with --format arrivals", 2},
      {" estimate " + dir / "never.csv" + " --format arrivals",
       dir / "never.csv" + ":1:3: sensor 'c' saw no event (its column is empty in every row)", 1},
      {" estimate " + dir / "lonely.csv" + " --format arrivals",
       dir / "lonely.csv" + ": no event was seen by two or more sensors", 1},
      {" estimate " + dir / "wide.csv" + " --format arrivals",
       dir / "wide.csv" + ":2: too many cells: 3 where the header has 2", 1},
  };
  for (const Case& c : cases) {
    const CommandResult r = RunCommand(kCli + c.args, dir);
    EXPECT_EQ(r.exit_code, c.code) << c.args;
    EXPECT_EQ(r.err, "bodyschema: error: " + c.message + "\n") << c.args;
  }
  // the known distance in metres makes URDF fine
  const CommandResult r = RunCommand(kCli + ev + " --known-distance a,b,0.1 -o " + dir / "ok.urdf", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// Tables with no layout in them get a reason, with both models, never every
// sensor at the origin with "stress 0", positions of 3e17 m or a NaN.
TEST(ArrivalsCli, DegenerateTablesAreRefusedWithTheReason) {
  TempDir dir;
  WriteFile(dir / "equal.csv", "a,b,c\n1,1,1\n2,2,2\n3,3,\n");
  WriteFile(dir / "offset.csv",
            "a,b,c\n1e15,1000000000000000.125,1e15\n1e15,1e15,1000000000000000.125\n"
            "1000000000000000.125,1e15,1e15\n");
  WriteFile(dir / "huge.csv", "a,b,c,d\n0,1,2,1e160\n0,2,1,1e160\n1,0,2,1e160\n2,1,0,1e160\n");
  const std::string equal = dir / "equal.csv" +
                            ": every event reached all its sensors at the same time (every "
                            "difference of arrival times is 0): there is no layout to find";
  const std::string offset = dir / "offset.csv" +
                             ": the arrival times differ by at most 0.125, below the precision of "
                             "times as large as 1e+15: subtract a common offset (the first "
                             "event's time) from every cell";
  const std::string huge = dir / "huge.csv" +
                           ": the arrival times differ by up to 1e+160, too large to compute "
                           "with: give them in a larger unit";
  for (const std::string model : {"", " --model far-field --speed 343"}) {
    for (const auto& [file, message] : {std::pair{dir / "equal.csv", equal},
                                        std::pair{dir / "offset.csv", offset},
                                        std::pair{dir / "huge.csv", huge}}) {
      const CommandResult r =
          RunCommand(kCli + " estimate " + file + " --format arrivals" + model, dir);
      EXPECT_EQ(r.exit_code, 1) << file << model;
      EXPECT_EQ(r.err, "bodyschema: error: " + message + "\n") << model;
    }
  }
  // Unix times in seconds with differences of a fraction of a millisecond still resolve
  std::string unix_times = "a,b,c,d\n";
  for (int k = 0; k < 30; ++k) {
    const double t = 1.7e9 + k;
    unix_times += FormatNumber(t, 17) + "," + FormatNumber(t + 1e-4 * (k % 3), 17) + "," +
                  FormatNumber(t + 2e-4 * (k % 2), 17) + "," + FormatNumber(t + 3e-4, 17) + "\n";
  }
  WriteFile(dir / "unix.csv", unix_times);
  const CommandResult fine = RunCommand(kCli + " estimate " + dir / "unix.csv" + " --format arrivals", dir);
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
}

}  // namespace
}  // namespace bodyschema
