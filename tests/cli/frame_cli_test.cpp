// estimate --frame through the real binary: the Pyramic array in its
// calibration's frame, anchored layouts, alignment to the truth, bad frames.
#include <gtest/gtest.h>

#include <cmath>

#include "bodyschema/io.hpp"
#include "support/recording_csv.hpp"
#include "support/run_command.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

using testing::CommandResult;
using testing::kCli;
using testing::kPyramic;
using testing::ReadFile;
using testing::RmsRadius;
using testing::RunCommand;
using testing::SummaryNumber;
using testing::TempDir;
using testing::WriteFile;

double Distance(const Matrix& a, int i, const Matrix& b, int j) {
  double sum = 0.0;
  for (int c = 0; c < a.cols; ++c) sum += (a(i, c) - b(j, c)) * (a(i, c) - b(j, c));
  return std::sqrt(sum);
}

double RmsDistance(const Matrix& a, const Matrix& b) {
  double sum = 0.0;
  for (int r = 0; r < a.rows; ++r) sum += std::pow(Distance(a, r, b, r), 2);
  return std::sqrt(sum / a.rows);
}

// The example: mic0 came out at x = +0.141 m where the calibration
// has it at z = -0.143 m. Aligned, the estimate is a drop-in for the robot's.
// label long: the whole Pyramic recording in 3D, as ArrivalsCliLong's
TEST(PyramicFrameCliLong, ThePyramicArrayAlignedToItsCalibrationIsInTheCalibrationsFrame) {
  TempDir dir;
  const std::string args = " estimate " + kPyramic +
                           "arrivals.csv --format arrivals --model "
                           "far-field --speed 345.08736 --dim 3 --frame align:" +
                           kPyramic + "calibrated.csv -o ";
  const CommandResult r = RunCommand(kCli + args + dir / "mics.csv", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frame: aligned to " + kPyramic +
                       "calibrated.csv by least squares over 48 "
                       "sensors: rotation, translation"),
            std::string::npos)
      << r.out;
  const Matrix fit = ReadPositionsCsv(dir / "mics.csv").positions;
  const Matrix calibrated = ReadPositionsCsv(kPyramic + "calibrated.csv").positions;
  EXPECT_LT(RmsDistance(fit, calibrated), 0.0015);  // m; the array's radius is 0.14 m
  // the calibration is another far-field estimate from the same delays (its
  // authors'); the largest distance from it measured is 5.2 mm (mic5)
  for (int m = 0; m < fit.rows; ++m)
    EXPECT_LT(Distance(fit, m, calibrated, m), 0.006) << "mic" << m;
  EXPECT_NEAR(fit(0, 2), -0.143, 0.005);
}

class FrameCli : public ::testing::Test {
 protected:
  void SetUp() override {
    WriteFile(dir_ / "rec.csv", testing::RecordingCsv(testing::SensorNames(8),
                                                      testing::SweepRecording(layout_, 4000, 5)));
    WriteFile(dir_ / "truth.csv", testing::PositionsCsv(testing::SensorNames(8), layout_));
  }
  CommandResult Run(const std::string& arguments) {
    return RunCommand(kCli + " estimate " + dir_ / "rec.csv" + " " + arguments, dir_);
  }
  Matrix Positions(const std::string& file) { return ReadPositionsCsv(dir_ / file).positions; }
  Matrix layout_ = testing::RandomLayout(8, 2, 12);
  TempDir dir_;
};

TEST_F(FrameCli, AnchoredPositionsSitWhereTheAnchorsSayAndKeepTheirDistances) {
  ASSERT_EQ(Run("-o " + dir_ / "own.csv").exit_code, 0);
  const CommandResult r = Run("--frame anchor:s1,s2,s3 -o " + dir_ / "anchored.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frame: anchored: s1 at the origin, s2 on the +x axis, s3 in the xy plane "
                       "at y > 0\n"),
            std::string::npos)
      << r.out;
  const Matrix own = Positions("own.csv"), anchored = Positions("anchored.csv");
  const double size = RmsRadius(own);
  EXPECT_LT(std::abs(anchored(0, 0)) + std::abs(anchored(0, 1)), 1e-8 * size);
  EXPECT_LT(std::abs(anchored(1, 1)), 1e-8 * size);
  EXPECT_GT(anchored(1, 0), 0.0);
  EXPECT_GT(anchored(2, 1), 0.0);
  for (int i = 0; i < own.rows; ++i) {
    for (int j = 0; j < i; ++j) {
      EXPECT_NEAR(Distance(anchored, i, anchored, j), Distance(own, i, own, j), 1e-7 * size);
    }
  }
  // in metres, the URDF says which frame it is in
  ASSERT_EQ(
      Run("--frame anchor:s1,s2,s3 --known-distance s1,s2,0.1 -o " + dir_ / "s.urdf").exit_code, 0);
  EXPECT_NE(ReadFile(dir_ / "s.urdf").find("frame: anchored: s1 at the origin"), std::string::npos);
  // without the plane sensor the mirror image stays the estimate's, and it says so
  const CommandResult two = Run("--frame anchor:s1,s2");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(two.out.find("so a mirror image of the body is as likely"), std::string::npos);
}

TEST_F(FrameCli, AlignedToTheTruthTheEstimateIsInMetresWhereTheTruthIs) {
  const CommandResult r =
      Run("--truth " + dir_ / "truth.csv" + " --frame truth -o " + dir_ / "aligned.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = ReadFile(dir_ / "aligned.json");
  EXPECT_NE(json.find("\"units\": \"m\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"frame\": \"aligned to " + dir_ / "truth.csv"), std::string::npos);
  EXPECT_NE(r.out.find("and scale ("), std::string::npos) << r.out;
  // the same fit as the Procrustes error's: what is left of it is that error
  ASSERT_EQ(
      Run("--truth " + dir_ / "truth.csv" + " --frame truth -o " + dir_ / "aligned.csv").exit_code,
      0);
  const double residual = RmsDistance(Positions("aligned.csv"), layout_) / RmsRadius(layout_);
  EXPECT_NEAR(residual, SummaryNumber(r.out, "procrustes error"), 1e-5);
  // a reference of four of the eight sensors places all eight
  WriteFile(
      dir_ / "four.csv", "sensor,x,y\n" + [&] {
        std::string rows;
        for (int s : {0, 2, 5, 7}) {
          rows += "s" + std::to_string(s + 1) + "," + std::to_string(layout_(s, 0)) + "," +
                  std::to_string(layout_(s, 1)) + "\n";
        }
        return rows;
      }());
  ASSERT_EQ(Run("--frame align:" + dir_ / "four.csv" + " -o " + dir_ / "four_out.csv").exit_code,
            0);
  EXPECT_LT(RmsDistance(Positions("four_out.csv"), layout_) / RmsRadius(layout_), 3 * residual);
}

TEST_F(FrameCli, BadFramesGetOneLineErrors) {
  WriteFile(dir_ / "stranger.csv", "sensor,x,y\ns1,0,0\ns2,1,0\nzz,0,1\n");
  WriteFile(dir_ / "line.csv", "sensor,x,y\ns1,0,0\ns2,1,1\ns3,2,2\ns4,3,3\n");
  WriteFile(dir_ / "flat_ref.csv", "sensor,x\ns1,0\ns2,1\ns3,2\n");
  WriteFile(dir_ / "two.csv", "sensor,x,y\ns1,0,0\ns2,1,0\n");
  std::string flat = "t,s1,s2,s3,dead\n";  // a sensor that never changes is never measured
  const std::vector<double> rows = testing::SweepRecording(testing::RandomLayout(3, 2, 1), 2000, 2);
  for (int t = 0; t < 2000; ++t) {
    flat += std::to_string(t) + "," + std::to_string(rows[3 * t]) + "," +
            std::to_string(rows[3 * t + 1]) + "," + std::to_string(rows[3 * t + 2]) + ",0.5\n";
  }
  WriteFile(dir_ / "flat.csv", flat);
  const struct {
    std::string args, message;
    int exit_code;
  } cases[] = {
      {"--frame axis",
       "option --frame axis: must be axes, anchor:A,B[,C[,D]], align:FILE or truth "
       "(did you mean 'axes'?)",
       2},
      {"--frame anchor:s1,s9", "option --frame anchor:s1,s9: no sensor 's9' in the input", 2},
      {"--frame anchor:s1", "a 2D estimate is anchored on 2 or 3 sensors", 2},
      {"--frame anchor:s1,s2,s3,s4", "a 2D estimate is anchored on 2 or 3 sensors", 2},
      {"--frame anchor:s1,s2,s1", "sensor 's1' is named twice", 2},
      {"--frame truth", "option --frame truth: needs --truth", 2},
      {"--frame align:", "option --frame align:: expected align:FILE", 2},
      {"--frame align:" + dir_ / "none.csv", dir_ / "none.csv", 1},
      {"--frame align:" + dir_ / "stranger.csv", "sensor 'zz' is not in the input", 1},
      {"--frame align:" + dir_ / "line.csv", "the reference positions lie on a line or a point", 1},
      {"--frame align:" + dir_ / "stranger.csv" + " -o " + dir_ / "stranger.csv",
       "option -o " + dir_ / "stranger.csv" + ": is the --frame reference", 2},
      {"--frame align:" + dir_ / "flat_ref.csv",
       "the reference is 1D and the estimate 2D: --frame align needs a reference of the "
       "estimate's dimensions or more",
       1},
      {"--frame align:" + dir_ / "two.csv",
       "aligning in 2D needs 3 sensors in the reference, not 2", 1},
      {"--frame anchor:s1,s2 --num-parts 2",
       "option --frame anchor:s1,s2: not with body parts (each part comes in a frame of its own)",
       2},
  };
  for (const auto& c : cases) {
    const CommandResult r = Run(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(testing::Lines(r.err).size(), 1u) << c.args << ": " << r.err;
    EXPECT_EQ(r.out, "") << c.args;
  }
  // the reference -o was refused for is the user's, untouched
  EXPECT_EQ(ReadFile(dir_ / "stranger.csv"), "sensor,x,y\ns1,0,0\ns2,1,0\nzz,0,1\n");
  const CommandResult dead =
      RunCommand(kCli + " estimate " + dir_ / "flat.csv" + " --frame anchor:dead,s1", dir_);
  EXPECT_EQ(dead.exit_code, 1);
  EXPECT_NE(dead.err.find("--frame: sensor 'dead' was never measured, so it cannot anchor the "
                          "frame"),
            std::string::npos)
      << dead.err;
}

}  // namespace
}  // namespace bodyschema
