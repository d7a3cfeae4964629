// The light sensor model on small inline MJCF: n . l when lit, 0 when
// facing away or shadowed (by the world or the robot's own body).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bodyschema/io.hpp"
#include "bodyschema/sim.hpp"
#include "support/run_command.hpp"

namespace bodyschema {
namespace {

using testing::TempDir;
using testing::WriteFile;

// A scenario around one MJCF string: the body "probe" is held at `position`
// with orientation `euler` (degrees) by free-body-script, light at `light`.
Scenario ProbeScenario(const TempDir& dir, const std::string& bodies, std::array<double, 3> position,
                       std::array<double, 3> euler, std::array<double, 3> light,
                       const std::string& world = "") {
  const std::string xml = "<mujoco model=\"probe\"><compiler angle=\"degree\"/><worldbody>" + world +
                          "<body name=\"probe\"><freejoint/>" + bodies +
                          "</body></worldbody></mujoco>";
  WriteFile(dir / "probe.xml", xml);
  Scenario scenario;
  scenario.name = "probe";
  scenario.file = dir / "probe.json";
  scenario.model_files = {dir / "probe.xml"};
  scenario.light = light;
  scenario.step = 0.01;
  scenario.steps = 1;
  scenario.noise = 0.0;
  scenario.behaviour.type = "free-body-script";
  scenario.behaviour.keyframes = {Keyframe{0.0, position, euler}};
  return scenario;
}

const char* kSensorOnSphere =
    "<geom type=\"sphere\" size=\"0.01\"/><site name=\"light0\" pos=\"0 0 0.0101\" zaxis=\"0 0 1\"/>";

TEST(LightSensor, FacingTheLightReadsTheCosine) {
  TempDir dir;
  for (double tilt : {0.0, 20.0, 45.0, 80.0}) {
    // sensor normal tilted about x by `tilt`, light straight above
    Simulation sim(ProbeScenario(dir, kSensorOnSphere, {0, 0, 1}, {tilt, 0, 0}, {0, 0, 3}));
    ASSERT_EQ(sim.sensor_names(), std::vector<std::string>{"light0"});
    // the site sits 0.0101 m out along the tilted normal; l points from it to the light
    const double t = tilt * M_PI / 180;
    const double sx = 0.0, sy = -0.0101 * std::sin(t), sz = 1 + 0.0101 * std::cos(t);
    const double lx = -sx, ly = -sy, lz = 3 - sz;
    const double norm = std::sqrt(lx * lx + ly * ly + lz * lz);
    const double expected = (0 * lx - std::sin(t) * ly + std::cos(t) * lz) / norm;
    EXPECT_NEAR(sim.clean_readings()[0], expected, 1e-9) << tilt;
    sim.Step();
    EXPECT_NEAR(sim.clean_readings()[0], expected, 1e-9) << tilt;
  }
}

TEST(LightSensor, FacingAwayReadsZero) {
  TempDir dir;
  Simulation sim(ProbeScenario(dir, kSensorOnSphere, {0, 0, 1}, {180, 0, 0}, {0, 0, 3}));
  EXPECT_EQ(sim.clean_readings()[0], 0.0);
  Simulation sideways(ProbeScenario(dir, kSensorOnSphere, {0, 0, 1}, {91, 0, 0}, {0, 0, 3}));
  EXPECT_EQ(sideways.clean_readings()[0], 0.0);
}

TEST(LightSensor, BoxBetweenSensorAndLightCastsAShadow) {
  TempDir dir;
  const std::string box = "<geom name=\"blocker\" type=\"box\" pos=\"0 0 2\" size=\"0.1 0.1 0.01\"/>";
  Simulation shadowed(ProbeScenario(dir, kSensorOnSphere, {0, 0, 1}, {0, 0, 0}, {0, 0, 3}, box));
  EXPECT_EQ(shadowed.clean_readings()[0], 0.0);
  // moved aside, the same box no longer blocks the segment
  Simulation lit(ProbeScenario(dir, kSensorOnSphere, {0.5, 0, 1}, {0, 0, 0}, {0.5, 0, 3}, box));
  EXPECT_NEAR(lit.clean_readings()[0], 1.0, 1e-9);
  // a box beyond the light does not block
  const std::string far = "<geom type=\"box\" pos=\"0 0 4\" size=\"0.1 0.1 0.01\"/>";
  Simulation beyond(ProbeScenario(dir, kSensorOnSphere, {0, 0, 1}, {0, 0, 0}, {0, 0, 3}, far));
  EXPECT_NEAR(beyond.clean_readings()[0], 1.0, 1e-9);
}

TEST(LightSensor, TheRobotsOwnBodyShadowsASensorBehindIt) {
  TempDir dir;
  // a sensor on a base plate, facing up, under an overhanging part of the same body
  const std::string body =
      "<geom type=\"box\" size=\"0.1 0.1 0.01\"/>"
      "<site name=\"light0\" pos=\"0 0 0.0101\" zaxis=\"0 0 1\"/>"
      "<geom name=\"roof\" type=\"box\" pos=\"0 0 0.1\" size=\"0.03 0.03 0.005\"/>";
  Simulation under_roof(ProbeScenario(dir, body, {0, 0, 1}, {0, 0, 0}, {0, 0, 3}));
  EXPECT_EQ(under_roof.clean_readings()[0], 0.0);
  // light off to the side: the roof no longer covers the sensor
  Simulation beside(ProbeScenario(dir, body, {0, 0, 1}, {0, 0, 0}, {2, 0, 1.5}));
  EXPECT_GT(beside.clean_readings()[0], 0.2);
}

TEST(LightSensor, NoiseIsGaussianWithTheRequestedSigma) {
  TempDir dir;
  Scenario scenario = ProbeScenario(dir, kSensorOnSphere, {0, 0, 1}, {30, 0, 0}, {0, 0, 3});
  scenario.noise = 0.1;
  Simulation sim(scenario);
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    sim.Step();
    const double e = sim.readings()[0] - sim.clean_readings()[0];
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.1 / std::sqrt(n));
  EXPECT_NEAR(sigma, 0.1, 0.003);  // 0.1 +- 4 standard errors (0.1 / sqrt(2n))
}

TEST(Simulation, TruthIsInTheSensorsBodyFrame) {
  TempDir dir;
  Simulation sim(ProbeScenario(dir, kSensorOnSphere, {3, 2, 1}, {10, 20, 30}, {0, 0, 3}));
  const Matrix truth = sim.SensorPositionsInBody();
  ASSERT_EQ(truth.rows, 1);
  EXPECT_NEAR(truth(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(truth(0, 2), 0.0101, 1e-12);
  EXPECT_EQ(sim.sensor_bodies(), std::vector<std::string>{"probe"});
}

// A sensor facing +x on the sphere's equator, the light far out along +x: it
// reads about 1; turned 90 degrees about the body's z axis it faces +y and
// reads about 0 (the light is 3 m away, so the cosine is 0.0101 / 3 off).
const char* kSensorOnEquator =
    "<geom type=\"sphere\" size=\"0.01\"/>"
    "<site name=\"light0\" pos=\"0.0101 0 0\" zaxis=\"1 0 0\"/>"
    "<site name=\"light1\" pos=\"-0.0101 0 0\" zaxis=\"-1 0 0\"/>";

TEST(Simulation, AMovedSensorReadsFromItsNewSiteFromAtStepOn) {
  TempDir dir;
  Scenario scenario = ProbeScenario(dir, kSensorOnEquator, {0, 0, 1}, {0, 0, 0}, {3, 0, 1});
  scenario.steps = 5;
  scenario.move_sensor = SensorMove{"light0", 3, 90.0, {0.0, 0.0, 0.002}};
  Simulation sim(scenario);
  const Matrix before = sim.SensorPositionsBeforeMove(), after = sim.SensorPositionsAfterMove();
  EXPECT_EQ(sim.SensorPositionsInBody().data, before.data);  // nothing moved yet
  EXPECT_NEAR(before(0, 0), 0.0101, 1e-12);
  EXPECT_NEAR(after(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(after(0, 1), 0.0101, 1e-12);
  EXPECT_NEAR(after(0, 2), 0.002, 1e-12);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(after(1, c), before(1, c)) << "light1 stays";
  // row k of a recording is read after k steps
  for (int row = 0; row < scenario.steps; ++row) {
    if (row > 0) sim.Step();
    if (row < 3) {
      EXPECT_GT(sim.clean_readings()[0], 0.99) << row;
    } else {
      EXPECT_LT(std::abs(sim.clean_readings()[0]), 0.01) << row;  // facing +y, the light at +x
    }
    EXPECT_EQ(sim.clean_readings()[1], 0.0) << row;  // faces away throughout
  }
  EXPECT_EQ(sim.SensorPositionsInBody().data, after.data);
  EXPECT_EQ(sim.SensorPositionsBeforeMove().data, before.data);
}

TEST(Simulation, AMoveOfAnUnknownSensorOrAfterTheEndIsAnInputError) {
  TempDir dir;
  Scenario scenario = ProbeScenario(dir, kSensorOnEquator, {0, 0, 1}, {0, 0, 0}, {3, 0, 1});
  scenario.steps = 5;
  for (const auto& [move, message] :
       {std::pair{SensorMove{"light9", 2, 10.0, {}},
                  "'move_sensor.sensor': no light sensor 'light9' in the model (it has light0 .. "
                  "light1)"},
        std::pair{SensorMove{"light1", 5, 10.0, {}},
                  "'move_sensor.at_step': 5 is not before the run's end (5 steps)"}}) {
    scenario.move_sensor = move;
    try {
      Simulation sim(scenario);
      FAIL() << message;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), scenario.file + ": " + message);
    }
  }
}

TEST(Simulation, ModelWithoutLightSitesIsAnInputError) {
  TempDir dir;
  Scenario scenario = ProbeScenario(dir, "<geom type=\"sphere\" size=\"0.01\"/>", {0, 0, 1}, {0, 0, 0},
                                    {0, 0, 3});
  try {
    Simulation sim(scenario);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the model has no light sensor"), std::string::npos);
  }
}

// The skin: binary readings are the pressure ones thresholded (the same
// physics: noise never moves the finger), a lifted finger touches nothing,
// the taxels a press reaches lie under one fingertip, and a seed gives the
// same readings again.
TEST(TouchSensor, BinaryIsPressureThresholdedAndAPressIsLocal) {
  Scenario pressure = LoadScenario("skin-stroke"), binary = LoadScenario("skin-stroke-binary");
  Simulation a(pressure), b(binary), again(pressure);
  const Matrix taxels = a.SensorPositionsInBody();
  const size_t n = a.sensor_names().size();
  ASSERT_EQ(n, 256u);
  int pressed_steps = 0;
  for (int step = 0; step < 600; ++step) {
    if (step == 0) {  // the finger starts lifted
      for (size_t k = 0; k < n; ++k) ASSERT_EQ(a.clean_readings()[k], 0.0);
    }
    std::vector<size_t> pressed;
    for (size_t k = 0; k < n; ++k) {
      const double force = a.clean_readings()[k];
      ASSERT_GE(force, 0.0);
      ASSERT_EQ(b.clean_readings()[k], force > binary.touch.threshold ? 1.0 : 0.0) << step;
      const double r = b.readings()[k];
      ASSERT_TRUE(r == 0.0 || r == 1.0);
      if (force > 0.5) pressed.push_back(k);
    }
    for (size_t i : pressed) {
      for (size_t j : pressed) {
        const double dx = taxels(i, 0) - taxels(j, 0), dy = taxels(i, 1) - taxels(j, 1);
        ASSERT_LT(std::hypot(dx, dy), 0.035) << "taxels " << i << " and " << j << ", step " << step;
      }
    }
    pressed_steps += pressed.empty() ? 0 : 1;
    ASSERT_TRUE(std::equal(a.readings().begin(), a.readings().end(), again.readings().begin()));
    a.Step();
    b.Step();
    again.Step();
  }
  EXPECT_GT(pressed_steps, 100);
}

TEST(TouchSensor, ATaxelWithoutATouchSensorIsAnInputError) {
  TempDir dir;
  Scenario scenario = ProbeScenario(
      dir, "<geom type=\"box\" size=\"0.05 0.05 0.01\"/><site name=\"taxel0\" pos=\"0 0 0.01\"/>",
      {0, 0, 1}, {0, 0, 0}, {0, 0, 3});
  try {
    Simulation sim(scenario);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("taxel site 'taxel0' has no touch sensor"),
              std::string::npos)
        << e.what();
  }
}

TEST(Simulation, BrokenMjcfIsAnInputError) {
  TempDir dir;
  Scenario scenario = ProbeScenario(dir, kSensorOnSphere, {0, 0, 1}, {0, 0, 0}, {0, 0, 3});
  WriteFile(dir / "probe.xml", "<mujoco><worldbody><body name=\"x\"><geom type=\"nonsense\"/>"
                               "</body></worldbody></mujoco>");
  try {
    Simulation sim(scenario);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("MuJoCo: "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bodyschema
