// `estimate --format arrivals --model auto` through the real binary: the
// chosen model's output is that model's, byte for byte, the summary says
// which and why, and a table no model fits gets the pairwise statistics.
#include <gtest/gtest.h>

#include <random>
#include <string>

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
using testing::TempDir;
using testing::WriteFile;

// A small skin (12 taxels, 60 touches) and strokes of changing speed on a
// larger one (24 taxels, 150 strokes), 10% of the cells missing.
void WriteTables(const TempDir& dir) {
  std::mt19937_64 rng(5);
  const Matrix layout = testing::UniformLayout(12, 2, 0.2, rng);
  const auto names = testing::SensorNames(12, "t");
  const testing::EventNoise noise{2e-4, 0.1, 0.0};
  WriteFile(dir / "touches.csv",
            testing::ArrivalsCsv(names, testing::SkinEvents(layout, 60, 0.2, 20.0, noise, 6)));
  const Matrix larger = testing::UniformLayout(24, 2, 0.2, rng);
  WriteFile(dir / "strokes.csv",
            testing::ArrivalsCsv(testing::SensorNames(24, "t"),
                                 testing::StrokeEvents(larger, 150, 20.0, noise, 7)));
}

// The positions of one run (its output in *result).
std::string Positions(const TempDir& dir, const std::string& options,
                      CommandResult* result = nullptr) {
  const CommandResult r =
      RunCommand(kCli + " estimate --format arrivals " + options + " -o " + dir / "p.csv", dir);
  EXPECT_EQ(r.exit_code, 0) << options << ": " << r.err;
  if (result) *result = r;
  return ReadFile(dir / "p.csv");
}

TEST(ModelAutoCli, ASkinGetsThePointSourceFitByteForByte) {
  TempDir dir;
  WriteTables(dir);
  CommandResult r;
  const std::string chosen = Positions(dir, dir / "touches.csv" + " --model auto --speed 20", &r);
  EXPECT_EQ(r.out.rfind("arrivals: ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\nmodel choice: point-source (the lower information criterion, by "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("; far-field: residual "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nmodel: point-source, dim 2, speed 20;"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nunits: m\n"), std::string::npos) << r.out;
  EXPECT_EQ(chosen, Positions(dir, dir / "touches.csv" + " --model point-source --speed 20"));
}

// (Long: both fits of 24 x 150 strokes that fit neither, three times; the
// skin's test runs the choice under the sanitizers.)
TEST(ModelAutoCliLong, StrokesOfChangingSpeedGetThePairwiseStatisticsByteForByte) {
  TempDir dir;
  WriteTables(dir);
  CommandResult r;
  const std::string chosen = Positions(dir, dir / "strokes.csv" + " --model auto", &r);
  EXPECT_NE(r.out.find("\nmodel choice: neither model fits: the better, "), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\nstatistic: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nunits: arrival-time units, up to scale\n"), std::string::npos) << r.out;
  EXPECT_EQ(chosen, Positions(dir, dir / "strokes.csv"));
  EXPECT_EQ(chosen, Positions(dir, dir / "strokes.csv" + " --model pairwise"));
  // the statistic applies when it falls back, and metres come from a known
  // distance, not from a speed the fallback has no use for
  const std::string scaled = " --statistic upper --known-distance t1,t2,0.1";
  EXPECT_EQ(Positions(dir, dir / "strokes.csv" + " --model auto" + scaled, &r),
            Positions(dir, dir / "strokes.csv" + scaled));
  EXPECT_NE(r.out.find("\nunits: m\n"), std::string::npos) << r.out;
  const CommandResult speed = RunCommand(
      kCli + " estimate --format arrivals " + dir / "strokes.csv" + " --model auto --speed 20",
      dir);
  EXPECT_EQ(speed.exit_code, 1);
  EXPECT_EQ(
      speed.err.rfind(
          "bodyschema: error: " + dir / "strokes.csv" + ": --model auto: neither model fits: ", 0),
      0u)
      << speed.err;
  EXPECT_NE(speed.err.find("--speed cannot give metres: give --known-distance A,B,D instead\n"),
            std::string::npos)
      << speed.err;
  EXPECT_EQ(speed.err.find('\n'), speed.err.size() - 1) << speed.err;
}

// Pyramic: plane waves, chosen over point sources (3.6 s: not under the sanitizers).
TEST(ModelAutoCliLong, PyramicIn3DGetsTheFarFieldFitByteForByte) {
  TempDir dir;
  const std::string table = testing::kPyramic + "arrivals.csv --speed 345.08736 --dim 3";
  CommandResult r;
  const std::string chosen = Positions(dir, table + " --model auto", &r);
  EXPECT_NE(r.out.find("\nmodel choice: far-field (the lower information criterion, by "),
            std::string::npos)
      << r.out;
  EXPECT_EQ(chosen, Positions(dir, table + " --model far-field"));
}

}  // namespace
}  // namespace bodyschema
