// Generated skins (a scenario's "skin" object): the built-in patch's text, the
// taxels where GeneratedSkin says, a finger that strokes a curved skin all
// over, and bad sizes refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "bodyschema/io.hpp"
#include "bodyschema/sim.hpp"
#include "support/run_command.hpp"

namespace bodyschema {
namespace {

using testing::TempDir;
using testing::WriteFile;

// skin-stroke with another skin and `steps`.
Scenario StrokedSkin(const GeneratedSkin& skin, int64_t steps) {
  Scenario scenario = LoadScenario("skin-stroke");
  scenario.skin = skin;
  scenario.steps = steps;
  return scenario;
}

TEST(GeneratedSkin, TheBuiltInPatchIsSkinPatchXmlByteForByte) {
  std::ifstream file(std::string(BODYSCHEMA_MODELS) + "/skin_patch.xml", std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(GeneratedSkinModel({16, 16, 0.01, 0.0}), text.str());
  EXPECT_EQ(LoadScenario("skin-stroke").skin.rows, 16);
}

TEST(GeneratedSkin, TaxelsSitPitchApartOnThePatchAndRoundTheCylinder) {
  for (const double radius : {0.0, 0.05}) {
    const GeneratedSkin skin{6, 9, 0.012, radius};
    const Simulation sim(StrokedSkin(skin, 1));
    ASSERT_EQ(sim.sensor_names().size(), 54u);
    EXPECT_EQ(sim.sensor_names()[10], "taxel10");
    const Matrix p = sim.SensorPositionsInBody();
    for (int r = 0; r < skin.rows; ++r) {
      for (int c = 0; c < skin.cols; ++c) {
        const int k = r * skin.cols + c;
        EXPECT_NEAR(p(k, 0), (c - 4) * 0.012, 1e-6) << k;
        const double along = (r - 2.5) * 0.012;  // along the surface, round it
        if (radius == 0.0) {
          EXPECT_NEAR(p(k, 1), along, 1e-6) << k;
          EXPECT_NEAR(p(k, 2), 0.005, 1e-12) << k;
        } else {  // on the cylinder, whose top is the flat patch's
          const double axis_z = 0.005 - radius;
          EXPECT_NEAR(std::hypot(p(k, 1), p(k, 2) - axis_z), radius, 1e-6) << k;
          EXPECT_NEAR(std::atan2(p(k, 1), p(k, 2) - axis_z) * radius, along, 1e-6) << k;
        }
      }
    }
  }
}

// On a curved skin the finger follows the surface: it presses the taxels on
// the flanks as on the top, only ever a few neighbours at once, and strokes
// start all over the taxels (area_half 0: from their extent).
TEST(GeneratedSkin, AFingerStrokesACurvedSkinAllOverAndLocally) {
  const GeneratedSkin skin{8, 20, 0.01, 0.04};  // 2 rad round, 20 cm along
  Simulation sim(StrokedSkin(skin, 3000));
  const Matrix p = sim.SensorPositionsInBody();
  const int n = skin.rows * skin.cols;
  std::set<int> touched_rows, touched_taxels;
  int pressed_steps = 0;
  for (int step = 0; step < 3000; ++step) {
    std::vector<int> pressed;
    for (int k = 0; k < n; ++k) {
      const double force = sim.clean_readings()[k];
      ASSERT_TRUE(std::isfinite(force) && force >= 0.0);
      if (force > 0.5) pressed.push_back(k);
    }
    for (int i : pressed) {
      touched_rows.insert(i / skin.cols);
      touched_taxels.insert(i);
      for (int j : pressed) {
        const double distance = std::hypot(p(i, 0) - p(j, 0), p(i, 1) - p(j, 1), p(i, 2) - p(j, 2));
        ASSERT_LT(distance, 0.035) << "taxels " << i << " and " << j << ", step " << step;
      }
    }
    pressed_steps += pressed.empty() ? 0 : 1;
    sim.Step();
  }
  EXPECT_GT(pressed_steps, 600) << "pressed in at least a fifth of the steps";
  EXPECT_EQ(touched_rows.size(), 8u) << "the flanks' rows are pressed as the top's";
  EXPECT_GT(touched_taxels.size(), 0.8 * n);
}

// Each finger strokes on its own, and they pass through each other: two
// presses far apart at once, which one fingertip (3 cm across) cannot make.
// (Four fingers: with MuJoCo's own contact buffer, theirs overflowed.)
TEST(GeneratedSkin, SeveralFingersPressInSeveralPlacesAtOnce) {
  Simulation sim(StrokedSkin({24, 24, 0.01, 0.0, 4}, 2000));
  const Matrix p = sim.SensorPositionsInBody();
  double widest = 0.0;
  for (int step = 0; step < 2000; ++step) {
    std::vector<int> pressed;
    for (int k = 0; k < 24 * 24; ++k) {
      if (sim.clean_readings()[k] > 0.5) pressed.push_back(k);
    }
    for (int i : pressed) {
      for (int j : pressed) widest = std::max(widest, std::hypot(p(i, 0) - p(j, 0), p(i, 1) - p(j, 1)));
    }
    sim.Step();
  }
  EXPECT_GT(widest, 0.06);
  EXPECT_EQ(sim.warnings(), std::vector<std::string>{});
}

// Two patches: two bodies, the first's taxels first, the seam one missing
// column wide; the second shifts along y as finger-strokes drives it (its
// pose, read as the base body's), while the finger presses both.
TEST(GeneratedSkin, TwoPatchesAreTwoBodiesAndTheSecondShifts) {
  Scenario scenario = LoadScenario("skin-two-patch");
  EXPECT_EQ(scenario.skin.patches, 2);
  scenario.skin = {6, 3, 0.01, 0.0, 1, 2};
  scenario.base_body = "skin2";
  scenario.steps = 1500;
  Simulation sim(scenario);
  const std::vector<std::string> bodies = sim.sensor_bodies();
  ASSERT_EQ(bodies.size(), 36u);
  EXPECT_EQ(std::count(bodies.begin(), bodies.begin() + 18, "skin"), 18);
  EXPECT_EQ(std::count(bodies.begin() + 18, bodies.end(), "skin2"), 18);
  const Matrix p = sim.SensorPositionsInBody();  // each in its own body's frame
  for (int k = 0; k < 36; ++k) {
    const int c = k % 3, r = (k % 18) / 3;
    EXPECT_NEAR(p(k, 0), (c - 1) * 0.01 + (k < 18 ? -0.02 : 0.02), 1e-9) << k;
    EXPECT_NEAR(p(k, 1), (r - 2.5) * 0.01, 1e-9) << k;
  }
  double largest = 0.0, worst = 0.0;
  std::set<int> touched;
  for (int step = 0; step < 1500; ++step) {
    sim.Step();
    const double shift = 0.03 * std::sin(2 * std::acos(-1.0) * sim.time() / 20);
    worst = std::max(worst, std::abs(sim.base_pose().position[1] - shift));
    largest = std::max(largest, std::abs(sim.base_pose().position[1]));
    for (int k = 0; k < 36; ++k) {
      if (sim.clean_readings()[k] > 0.5) touched.insert(k < 18 ? 0 : 1);
    }
  }
  EXPECT_GT(largest, 0.025) << "the second patch shifts by up to 3 cm";
  EXPECT_LT(worst, 0.0015) << "and follows its servo's target";
  EXPECT_EQ(touched.size(), 2u) << "the finger presses both patches";
  EXPECT_EQ(GeneratedSkinModel({4, 3, 0.01, 0.0, 1, 1}), GeneratedSkinModel({4, 3, 0.01, 0.0}));
}

std::string SkinErrorOf(const std::string& skin, const TempDir& dir) {
  WriteFile(dir / "s.json",
            "{\"skin\": " + skin + ", \"behaviour\": {\"type\": \"finger-strokes\"}}");
  try {
    LoadScenario(dir / "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GeneratedSkin, BadSizesAreRefusedNamingTheField) {
  TempDir dir;
  const std::string f = dir / "s.json";
  const std::pair<std::string, std::string> cases[] = {
      {"3", "'skin' must be a JSON object"},
      {"{\"cols\": 4}", "'skin.rows': missing"},
      {"{\"rows\": 4}", "'skin.cols': missing"},
      {"{\"rows\": 0, \"cols\": 4}", "'skin.rows': must be >= 1"},
      {"{\"rows\": 4, \"cols\": 2.5}", "'skin.cols': expected an integer"},
      {"{\"rows\": 300, \"cols\": 300}", "'skin': rows x cols is 90000 taxels: at most 65536"},
      {"{\"rows\": 4, \"cols\": 4, \"pitch\": 0}", "'skin.pitch': must be > 0"},
      {"{\"rows\": 4, \"cols\": 4, \"pitch\": 0.5}", "'skin': pitch must be 0.001 to 0.1 m"},
      {"{\"rows\": 4, \"cols\": 4, \"radius\": -1}", "'skin': radius must be 0 (flat) or 0.01"},
      {"{\"rows\": 40, \"cols\": 4, \"radius\": 0.1}",
       "'skin': the rows span 4 rad round the cylinder (rows x pitch / radius): at most 2.09"},
      {"{\"rows\": 4, \"cols\": 4, \"depth\": 1}", "'skin.depth': unknown key"},
      {"{\"rows\": 4, \"cols\": 4, \"fingers\": 0}", "'skin.fingers': must be >= 1"},
      {"{\"rows\": 4, \"cols\": 4, \"fingers\": 11}", "'skin.fingers': must be at most 10"},
      {"{\"rows\": 4, \"cols\": 4, \"patches\": 3}", "'skin.patches': must be at most 2"},
      {"{\"rows\": 4, \"cols\": 4, \"patches\": 2, \"radius\": 0.1}",
       "'skin': two patches need a flat skin (radius 0)"},
      {"{\"rows\": 200, \"cols\": 200, \"patches\": 2}",
       "'skin': rows x cols x patches is 80000 taxels: at most 65536"},
  };
  for (const auto& [skin, message] : cases) {
    EXPECT_EQ(SkinErrorOf(skin, dir).substr(0, f.size() + 2 + message.size()), f + ": " + message)
        << skin;
  }
  // without a skin the model files are needed, with one they may be left out
  EXPECT_EQ(SkinErrorOf("{\"rows\": 2, \"cols\": 3}", dir), "");
}

TEST(GeneratedSkin, SimulateSizesTheSkinAndRefusesBadSizesInOneLine) {
  TempDir dir;
  const std::string cli = BODYSCHEMA_CLI;
  const testing::CommandResult ok = testing::RunCommand(
      cli + " simulate skin-stroke --taxels 6x8 --skin-radius 0.03 --fingers 2 --steps 20 -o " +
          dir / "r.csv",
      dir);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const Recording recording = ReadRecordingCsv(dir / "r.csv");
  EXPECT_EQ(recording.sensor_names.size(), 48u);
  EXPECT_EQ(recording.num_samples(), 20);
  // two patches: --taxels sizes each
  const testing::CommandResult two = testing::RunCommand(
      cli + " simulate skin-two-patch --taxels 6x4 --steps 20 -o " + dir / "t.csv", dir);
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(ReadRecordingCsv(dir / "t.csv").sensor_names.size(), 48u);
  // a skin too small for the strokes' margin: the scenario's error (exit 1)
  const testing::CommandResult tiny = testing::RunCommand(
      cli + " simulate skin-stroke --taxels 3x5 --steps 5 -o " + dir / "r2.csv", dir);
  EXPECT_EQ(tiny.exit_code, 1);
  EXPECT_NE(tiny.err.find("'behaviour.area_margin': leaves no room for strokes"), std::string::npos)
      << tiny.err;
  const std::pair<std::string, std::string> bad[] = {
      {"skin-stroke --taxels 64", "option --taxels 64: expected ROWSxCOLS, each 1 to 65536"},
      {"skin-stroke --taxels 0x4", "option --taxels 0x4: expected ROWSxCOLS"},
      {"skin-stroke --taxels 4x", "option --taxels 4x: expected ROWSxCOLS"},
      {"skin-stroke --taxels 99999999999x2", "option --taxels 99999999999x2: expected ROWSxCOLS"},
      {"skin-stroke --taxels 300x300", "option --taxels 300x300: rows x cols is 90000 taxels"},
      {"skin-stroke --skin-radius -1", "option --skin-radius -1: radius must be 0 (flat)"},
      {"skin-stroke --taxels 64x64 --skin-radius 0.1",
       "option --taxels 64x64 --skin-radius 0.1: the rows span 6.4 rad"},
      {"khepera-rotate --taxels 4x4", "option --taxels: "},
      {"skin-stroke --fingers 0", "option --fingers 0: fingers must be 1 to 10"},
      {"skin-stroke --fingers 99999999999", "option --fingers 99999999999: fingers must be 1 to 10"},
      {"skin-two-patch --skin-radius 0.05",
       "option --skin-radius 0.05: two patches need a flat skin (radius 0)"},
      {"skin-two-patch --taxels 200x200",
       "option --taxels 200x200: rows x cols x patches is 80000 taxels"},
  };
  for (const auto& [args, message] : bad) {
    const testing::CommandResult r =
        testing::RunCommand(cli + " simulate " + args + " --steps 5 -o " + dir / "r2.csv", dir);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.err.substr(0, 19 + message.size()), "bodyschema: error: " + message) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
}  // namespace bodyschema
