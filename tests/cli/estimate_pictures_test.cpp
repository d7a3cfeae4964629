// Pictures of every estimate: --plot draws the layout, --report writes a
// self-contained page, through the real binary.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "bodyschema/format.hpp"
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

// A sweep across `layout` as a recording, and the layout as its truth
// (sensors s0, s1, ...).
void WriteSweep(const TempDir& dir, const Matrix& layout, int rows) {
  const std::vector<std::string> names = testing::SensorNames(layout.rows, "s", 0);
  WriteFile(dir / "rec.csv",
            testing::RecordingCsv(names, testing::SweepRecording(layout, rows, 3), 1.0));
  WriteFile(dir / "truth.csv", testing::PositionsCsv(names, layout));
}

// Pictures are drawn by gnuplot, a run-time need only: a core-only build may
// lack it, and then says so (tested below) instead of drawing.
using testing::HaveGnuplot;
#define SKIP_WITHOUT_GNUPLOT() \
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot is not installed"

size_t Count(const std::string& text, const std::string& what) {
  size_t count = 0;
  for (size_t at = 0; (at = text.find(what, at)) != std::string::npos; at += what.size()) ++count;
  return count;
}

TEST(EstimatePictures, PlotDrawsTheLayoutAlignedOntoTheTruthWithItsErrors) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  WriteSweep(dir, testing::RandomLayout(6, 2, 5), 3000);
  const CommandResult r = RunCommand(kCli + " estimate " + dir / "rec.csv" + " --truth " +
                                         dir / "truth.csv" + " --plot " + dir / "l.svg" +
                                         " -o " + dir / "p.csv", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = ReadFile(dir / "l.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("Procrustes error 0.0"), std::string::npos);  // the errors in the title
  EXPECT_NE(svg.find("true (o)"), std::string::npos);
  EXPECT_NE(svg.find("estimated (x)"), std::string::npos);
  ASSERT_EQ(RunCommand(kCli + " estimate " + dir / "rec.csv" + " --plot " + dir / "l.png", dir)
                .exit_code, 0);
  const std::string png = ReadFile(dir / "l.png");
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_GT(png.size(), 10000u);  // drawn, not an empty canvas
  EXPECT_FALSE(std::filesystem::exists(dir / "data"));  // nothing else left beside it
}

TEST(EstimatePictures, ThreeDimensionsGiveThreeViews) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  WriteSweep(dir, testing::RandomLayout(7, 3, 6), 4000);
  const CommandResult r = RunCommand(kCli + " estimate " + dir / "rec.csv" + " --dim 3 --truth " +
                                         dir / "truth.csv" + " --plot " + dir / "l.svg", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = ReadFile(dir / "l.svg");
  for (const char* view : {"front (y-z)", "side (x-z)", "top (x-y)"}) {
    EXPECT_NE(svg.find(view), std::string::npos) << view;
  }
}

TEST(EstimatePictures, ReportIsOneSelfContainedPage) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  WriteSweep(dir, testing::RandomLayout(6, 2, 7), 3000);
  const CommandResult r = RunCommand(kCli + " estimate " + dir / "rec.csv" + " --truth " +
                                         dir / "truth.csv" + " --history " + dir / "h.csv" +
                                         " --history-every 20 --report " + dir / "report", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("report: " + dir / "report" + "/report.html"), std::string::npos);
  const std::string html = ReadFile(dir / "report/report.html");
  EXPECT_EQ(Count(html, "src=\"data:image/png;base64,"), 3u);  // layout, TDOA matrix, errors
  EXPECT_EQ(html.find("src=\"layout"), std::string::npos);     // nothing outside the page
  EXPECT_NE(html.find("procrustes error"), std::string::npos);  // the summary
  EXPECT_NE(ReadFile(dir / "report/tdoa.svg").find("averaged |TDOA|"), std::string::npos);
  // without --history there is no curve to draw
  ASSERT_EQ(RunCommand(kCli + " estimate " + dir / "rec.csv" + " --report " + dir / "plain", dir)
                .exit_code, 0);
  EXPECT_EQ(Count(ReadFile(dir / "plain/report.html"), "src=\"data:image/png;base64,"), 2u);
}

TEST(EstimatePictures, APlotThatIsNoPngOrSvgIsRefusedBeforeTheWork) {
  TempDir dir;
  WriteSweep(dir, testing::RandomLayout(4, 2, 8), 400);
  const CommandResult r = RunCommand(kCli + " estimate " + dir / "rec.csv" + " --plot " +
                                         dir / "l.jpg", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "bodyschema: error: option --plot " + dir / "l.jpg" +
                       ": must end in .png or .svg\n");
}

}  // namespace
}  // namespace bodyschema

namespace bodyschema {
namespace {

// One known distance turns TDOA samples into its unit: the estimated layout's
// pairwise distances then match the truth's.
TEST(KnownDistance, ScalesThePositionsToTheGivenUnit) {
  TempDir dir;
  const Matrix layout = testing::RandomLayout(6, 2, 9);
  WriteSweep(dir, layout, 4000);
  const double d01 = std::hypot(layout(0, 0) - layout(1, 0), layout(0, 1) - layout(1, 1));
  const CommandResult r = RunCommand(kCli + " estimate " + dir / "rec.csv" +
                                         " --known-distance s0,s1," + FormatNumber(d01, 17) +
                                         " -o " + dir / "p.csv", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("scale: "), std::string::npos) << r.out;
  std::istringstream in(ReadFile(dir / "p.csv"));
  std::string line;
  std::getline(in, line);
  Matrix estimate(6, 2);
  for (int i = 0; i < 6 && std::getline(in, line); ++i) {
    std::istringstream cells(line);
    std::string name, x, y;
    std::getline(cells, name, ',');
    std::getline(cells, x, ',');
    std::getline(cells, y, ',');
    estimate(i, 0) = std::stod(x);
    estimate(i, 1) = std::stod(y);
  }
  EXPECT_NEAR(std::hypot(estimate(0, 0) - estimate(1, 0), estimate(0, 1) - estimate(1, 1)), d01,
              1e-9);
  // the other pairs come out near their true distances too (a sensible layout)
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      const double truth = std::hypot(layout(i, 0) - layout(j, 0), layout(i, 1) - layout(j, 1));
      const double est = std::hypot(estimate(i, 0) - estimate(j, 0), estimate(i, 1) - estimate(j, 1));
      EXPECT_NEAR(est, truth, 0.15 * std::max(truth, 0.5)) << i << " " << j;
    }
  }
}

TEST(KnownDistance, BadValuesAreOneLineErrors) {
  TempDir dir;
  WriteSweep(dir, testing::RandomLayout(4, 2, 10), 400);
  for (const auto& [value, message] :
       {std::pair<std::string, std::string>{"s0,s1", "expected A,B,D (two sensors and their distance)"},
        {"s0,x,1", "no sensor 'x' in the recording"},
        {"s2,s2,1", "needs two different sensors"},
        {"s0,s1,0", "the distance must be a number > 0"},
        {"s0,s1,-3", "the distance must be a number > 0"},
        {"s0,s1,ten", "the distance must be a number > 0"}}) {
    const CommandResult r = RunCommand(kCli + " estimate " + dir / "rec.csv" +
                                           " --known-distance " + value, dir);
    EXPECT_EQ(r.exit_code, 2) << value;
    EXPECT_EQ(r.err, "bodyschema: error: option --known-distance " + value + ": " + message + "\n");
  }
  // a sensor that never got a measurement sits at the centroid by convention: no scale from it
  std::string dead = ReadFile(dir / "rec.csv");
  std::istringstream in(dead);
  std::ostringstream out;
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  while (std::getline(in, line)) out << line.substr(0, line.rfind(',')) << ",0.5\n";  // s3 flat
  testing::WriteFile(dir / "dead.csv", out.str());
  const CommandResult r = RunCommand(kCli + " estimate " + dir / "dead.csv" + " --dim 1" +
                                         " --known-distance s0,s3,1", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("sensor 's3' was never measured, so there is no scale"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace bodyschema
