// Scenario files: what they hold, and the errors for bad ones.
#include <gtest/gtest.h>

#include "bodyschema/io.hpp"
#include "bodyschema/sim.hpp"
#include "support/run_command.hpp"

namespace bodyschema {
namespace {

using testing::TempDir;
using testing::WriteFile;

TEST(BuiltInScenarios, AreTheFiveOfThePaperThreeOfTwoPartsAndThreeSkins) {
  std::vector<std::string> names;
  for (const BuiltInScenario& s : BuiltInScenarios()) {
    names.push_back(s.name);
    EXPECT_FALSE(s.description.empty()) << s.name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{
                       "khepera-avoid", "khepera-follow", "khepera-random", "khepera-rotate",
                       "khepera-turret", "khepera-turret-scan", "quadruped-two-part",
                       "quadruped-walk", "skin-stroke", "skin-stroke-binary", "skin-two-patch"}));
}

TEST(BuiltInScenarios, TheTwoPartRobotsCarrySensorsOnTwoBodies) {
  for (const auto& [name, bodies] :
       {std::pair<std::string, std::vector<std::string>>{
            "khepera-turret", {"khepera", "khepera", "khepera", "khepera", "khepera", "khepera",
                               "khepera_head", "khepera_head", "khepera_head", "khepera_head"}},
        {"khepera-turret-scan", {"khepera", "khepera", "khepera", "khepera", "khepera", "khepera",
                                 "khepera_head", "khepera_head", "khepera_head", "khepera_head"}},
        {"quadruped-two-part", {"torso", "torso", "torso", "torso", "head", "head", "head", "head",
                                "head", "head", "head", "head"}}}) {
    Scenario scenario = LoadScenario(name);
    scenario.steps = 2;
    Simulation sim(scenario);
    EXPECT_EQ(sim.sensor_bodies(), bodies) << name;
  }
}

TEST(LoadScenario, BuiltInsHaveThePapersTiming) {
  for (const char* name : {"khepera-rotate", "khepera-random", "khepera-avoid", "khepera-follow"}) {
    const Scenario s = LoadScenario(name);
    EXPECT_EQ(s.step, 0.064) << name;
    EXPECT_EQ(s.steps, 10000) << name;
    EXPECT_EQ(s.noise, 0.1) << name;
    EXPECT_EQ(s.light, (std::array<double, 3>{0, 0, 0.5})) << name;
  }
  const Scenario q = LoadScenario("quadruped-walk");
  EXPECT_EQ(q.step, 0.016);
  EXPECT_EQ(q.steps, 40000);
  EXPECT_EQ(q.light, (std::array<double, 3>{0, 0, 2.0}));
  EXPECT_EQ(q.terrain_hfield, "terrain");
}

std::string ErrorOf(const std::string& json, const TempDir& dir) {
  WriteFile(dir / "s.json", json);
  try {
    LoadScenario(dir / "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LoadScenario, ErrorsNameTheFileAndTheKey) {
  TempDir dir;
  const std::string f = dir / "s.json";
  const std::string ok_start = "{\"models\": [\"arena.xml\", \"khepera.xml\"], ";
  struct Case { std::string json, message; };
  const Case cases[] = {
      {"{\"models\": [\"arena.xml\",\n  ]}", f + ":2:3: invalid JSON: syntax error"},
      {"[1, 2]", f + ": the file must be a JSON object"},
      {ok_start + "\"behaviour\": 3}", f + ": 'behaviour' must be a JSON object"},
      {"{\"behaviour\": {\"type\": \"khepera-rotate\"}}",
       f + ": 'models': expected a non-empty array of MJCF file names"},
      {"{\"models\": [\"nope.xml\"], \"behaviour\": {\"type\": \"khepera-rotate\"}}",
       f + ": model file 'nope.xml' not found next to the scenario or in the models folder"},
      {ok_start + "\"colour\": 3, \"behaviour\": {\"type\": \"khepera-rotate\"}}",
       f + ": 'colour': unknown key"},
      {ok_start + "\"steps\": 0, \"behaviour\": {\"type\": \"khepera-rotate\"}}",
       f + ": 'steps': must be >= 1"},
      {ok_start + "\"steps\": 2.5, \"behaviour\": {\"type\": \"khepera-rotate\"}}",
       f + ": 'steps': expected an integer"},
      {ok_start + "\"step\": -1, \"behaviour\": {\"type\": \"khepera-rotate\"}}",
       f + ": 'step': must be > 0"},
      {ok_start + "\"noise\": -0.1, \"behaviour\": {\"type\": \"khepera-rotate\"}}",
       f + ": 'noise': must be >= 0"},
      {ok_start + "\"light\": [0, 1], \"behaviour\": {\"type\": \"khepera-rotate\"}}",
       f + ": 'light': expected an array of 3 numbers"},
      {ok_start + "\"behaviour\": {\"type\": \"fly\"}}",
       f + ": 'behaviour.type': 'fly' is not one of khepera-rotate"},
      {ok_start + "\"behaviour\": {\"type\": \"khepera-rotate\", \"speed\": \"fast\"}}",
       f + ": 'behaviour.speed': expected a number"},
      {"{\"models\": [\"arena.xml\", \"khepera.xml\"]}", f + ": 'behaviour': missing"},
      {ok_start + "\"behaviour\": {\"type\": \"khepera-rotate\"}, \"move_sensor\": 3}",
       f + ": 'move_sensor' must be a JSON object"},
      {ok_start + "\"behaviour\": {\"type\": \"khepera-rotate\"}, "
                  "\"move_sensor\": {\"at_step\": 5}}",
       f + ": 'move_sensor.sensor': missing (the light sensor to move)"},
      {ok_start + "\"behaviour\": {\"type\": \"khepera-rotate\"}, "
                  "\"move_sensor\": {\"sensor\": \"light1\"}}",
       f + ": 'move_sensor.at_step': missing (the step after which it moves)"},
      {ok_start + "\"behaviour\": {\"type\": \"khepera-rotate\"}, "
                  "\"move_sensor\": {\"sensor\": \"light1\", \"at_step\": 0}}",
       f + ": 'move_sensor.at_step': must be >= 1"},
      {ok_start + "\"behaviour\": {\"type\": \"khepera-rotate\"}, "
                  "\"move_sensor\": {\"sensor\": \"\", \"at_step\": 9}}",
       f + ": 'move_sensor.sensor': must name a light sensor"},
      {ok_start + "\"behaviour\": {\"type\": \"khepera-rotate\"}, "
                  "\"move_sensor\": {\"sensor\": \"light1\", \"at_step\": 9, \"angle\": \"x\"}}",
       f + ": 'move_sensor.angle': expected a number"},
      {ok_start + "\"behaviour\": {\"type\": \"khepera-rotate\"}, "
                  "\"move_sensor\": {\"sensor\": \"light1\", \"at_step\": 9, \"offset\": [1]}}",
       f + ": 'move_sensor.offset': expected an array of 3 numbers"},
      {ok_start + "\"behaviour\": {\"type\": \"khepera-rotate\"}, "
                  "\"move_sensor\": {\"sensor\": \"light1\", \"at_step\": 9, \"by\": 1}}",
       f + ": 'move_sensor.by': unknown key"},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorOf(c.json, dir);
    EXPECT_EQ(message.substr(0, c.message.size()), c.message) << c.json;
  }
}

TEST(LoadScenario, AMoveSensorIsReadWholeAndOffByDefault) {
  EXPECT_TRUE(LoadScenario("khepera-rotate").move_sensor.sensor.empty());
  TempDir dir;
  WriteFile(dir / "s.json",
            "{\"models\": [\"arena.xml\", \"khepera.xml\"], \"behaviour\": {\"type\": "
            "\"khepera-rotate\"}, \"move_sensor\": {\"sensor\": \"light3\", \"at_step\": 6000, "
            "\"angle\": -58.5, \"offset\": [0.001, 0, -0.002]}}");
  const SensorMove move = LoadScenario(dir / "s.json").move_sensor;
  EXPECT_EQ(move.sensor, "light3");
  EXPECT_EQ(move.at_step, 6000);
  EXPECT_EQ(move.angle, -58.5);
  EXPECT_EQ(move.offset, (std::array<double, 3>{0.001, 0.0, -0.002}));
}

TEST(LoadScenario, BehaviourParametersAreCheckedAgainstTheBehaviour) {
  TempDir dir;
  WriteFile(dir / "s.json",
            "{\"models\": [\"arena.xml\", \"khepera.xml\"], \"base_body\": \"khepera\","
            " \"behaviour\": {\"type\": \"khepera-rotate\", \"wheel_speed\": 3}}");
  const Scenario scenario = LoadScenario(dir / "s.json");
  try {
    Simulation sim(scenario);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir / "s.json" + ": 'behaviour.wheel_speed': unknown parameter for khepera-rotate");
  }
}

// The head scan's ranges: an empty or negative range names the parameter.
TEST(LoadScenario, QuadrupedHeadRangesMustNotBeEmpty) {
  TempDir dir;
  for (const auto& [parameters, message] :
       {std::pair<std::string, std::string>{"\"neck_tilt_min\": 0.5, \"neck_tilt_max\": 0.2",
                                            "'behaviour.neck_tilt_max': must be >= neck_tilt_min"},
        {"\"head_tilt_min\": 0.5, \"head_tilt_max\": 0.2",
         "'behaviour.head_tilt_max': must be >= head_tilt_min"},
        {"\"head_pan_max\": -0.1", "'behaviour.head_pan_max': must be >= 0"}}) {
    WriteFile(dir / "q.json",
              "{\"models\": [\"terrain.xml\", \"quadruped.xml\"], \"step\": 0.016,"
              " \"behaviour\": {\"type\": \"quadruped-walk\", " + parameters + "}}");
    const Scenario scenario = LoadScenario(dir / "q.json");
    try {
      Simulation sim(scenario);
      FAIL() << parameters;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), dir / "q.json" + ": " + message);
    }
  }
}

TEST(LoadScenario, UnknownNameIsAnInputError) {
  try {
    LoadScenario("khepera-dance");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "khepera-dance: no such scenario file or built-in scenario (see simulate --list)");
  }
}

}  // namespace
}  // namespace bodyschema
