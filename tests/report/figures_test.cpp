// The report's figures as a reader sees them: names set literally, and an
// error panel that one run's spike cannot squash.
#include "report/figures.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "support/run_command.hpp"

namespace bodyschema::report {
namespace {

using testing::ReadFile;
using testing::TempDir;

std::map<std::string, Curve> Curves(double spike) {
  Curve curve;
  for (int k = 0; k < 40; ++k) {
    curve.steps.push_back(100 * k);
    const double e = 0.1 + 0.002 * (k % 5) + (k == 3 ? spike : 0.0);
    curve.relative.push_back({e, 0.01, 3});
    curve.procrustes.push_back({0.05, 0.01, 3});
  }
  return {{"rotate", curve}};
}

std::string Script(double spike) {
  TempDir dir;
  const std::map<std::string, Curve> curves = Curves(spike);
  std::filesystem::create_directories(dir.path() / "data");  // as the report writer makes it
  ErrorFigure(dir.path(), "fig6", "errors", "samples", {{"rotate", "(a) rotation"}},
              {{"", &curves}}, 3);
  return ReadFile(dir.path() / "data" / "fig6.gp");
}

TEST(ErrorFigure, OneRunsSpikeIsClippedAndTheTitleSaysSo) {
  const std::string spiked = Script(3.7);
  EXPECT_NE(spiked.find("set yrange [0:0.177]\nset title 'relative error e_r (axis clipped at "
                        "0.177; the curves reach 3.82)'"),
            std::string::npos)
      << spiked;
  // the Procrustes panel, without a spike, keeps its whole range
  EXPECT_NE(spiked.find("set yrange [0:*]\nset title 'Procrustes error'"), std::string::npos);
  const std::string plain = Script(0.0);
  EXPECT_EQ(plain.find("clipped"), std::string::npos);
  EXPECT_NE(plain.find("set yrange [0:*]\nset title 'relative error e_r'"), std::string::npos);
}

TEST(ErrorCurves, OneRunsCurveHasItsValuesAndLeavesOutStepsBeforeAnEstimate) {
  SchemaErrors valid;
  valid.valid = true;
  valid.relative = 0.25;
  valid.procrustes = 0.125;
  const Curve curve = CurveOfRun({{100, SchemaErrors{}}, {200, valid}});
  ASSERT_EQ(curve.steps, (std::vector<int64_t>{100, 200}));
  EXPECT_EQ(curve.relative[0].count, 0);
  EXPECT_EQ(curve.relative[1].count, 1);
  EXPECT_EQ(curve.relative[1].mean, 0.25);
  EXPECT_EQ(curve.procrustes[1].mean, 0.125);
  EXPECT_EQ(curve.procrustes[1].sd, 0.0);
  EXPECT_EQ(curve.IndexAt(200), 1);
  EXPECT_EQ(curve.IndexAt(300), -1);
}

}  // namespace
}  // namespace bodyschema::report
