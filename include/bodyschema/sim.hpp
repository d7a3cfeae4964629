// The simulator: MuJoCo worlds, light sensors and behaviours, described by
// scenario files. MuJoCo itself stays out of this header.
//
// Example:
//   bodyschema::Scenario scenario = bodyschema::LoadScenario("khepera-rotate");
//   bodyschema::Simulation sim(scenario);
//   for (int64_t k = 0; k < scenario.steps; ++k) {
//     sim.Step();
//     use(sim.readings());  // one value per light sensor, in [0, 1] plus noise
//   }
#ifndef BODYSCHEMA_SIM_HPP_
#define BODYSCHEMA_SIM_HPP_

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "bodyschema/error.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

// A pose of a free body at one time for scripted motion.
struct Keyframe {
  double time = 0.0;                   // s
  std::array<double, 3> position{};    // m, world frame
  std::array<double, 3> euler{};       // degrees: rotations about x, y, z (extrinsic x-y-z)
};

// Per-actuator sinusoid: ctrl = offset + amplitude * sin(2 pi frequency t + phase).
struct Sinusoid {
  double amplitude = 0.0;  // actuator control units (rad for position servos)
  double frequency = 0.0;  // Hz
  double phase = 0.0;      // rad
  double offset = 0.0;
};

struct BehaviourConfig {
  // one of BuiltInBehaviours()' names
  std::string type;
  std::map<std::string, double> parameters;  // numeric parameters by name
  std::vector<Keyframe> keyframes;           // free-body-script
  bool loop = false;                         // free-body-script: repeat the keyframes
  std::map<std::string, Sinusoid> actuators; // sinusoid: per-actuator overrides
};

// A built-in behaviour and its numeric parameters, as scenario files name
// them (docs/scenarios.md lists the same table).
struct BehaviourParameterInfo {
  std::string name;
  double default_value = 0.0;
  std::string meaning;  // unit first, then what it does
};
struct BehaviourInfo {
  std::string name;     // "khepera-rotate", ...
  std::string summary;  // one paragraph: what it does, what the model needs
  std::vector<BehaviourParameterInfo> parameters;
};
// Every built-in behaviour, in a fixed order.
std::vector<BehaviourInfo> BuiltInBehaviours();

// Limits of a scenario's values, in files and on the command line (larger
// ones are refused: 10^10 steps of 64 ms are 20 years).
inline constexpr int kMaxPhysicsSubsteps = 1000;
inline constexpr int64_t kMaxScenarioSteps = 10'000'000'000;
inline constexpr double kMaxScenarioNoise = 1000.0;

// A light sensor's site moved during the run (a body that changes): after the
// first `at_step` steps, the site turns by `angle` about the z axis of the
// body it sits on (through the body's origin, position and facing direction
// alike), then shifts by `offset`.
struct SensorMove {
  std::string sensor;                 // a light sensor's name; "" = no move
  int64_t at_step = 0;                // >= 1 and < the scenario's steps
  double angle = 0.0;                 // degrees, counter-clockwise seen from +z
  std::array<double, 3> offset{};     // m, in the body's frame
};

// How taxels read their MuJoCo touch sensors (the normal contact force in
// the site's volume): force / full_scale plus the scenario's noise, or with
// `binary`, 1 where that value exceeds `threshold`, else 0.
struct TouchReading {
  double full_scale = 0.03;  // N: the force that reads 1
  bool binary = false;
  double threshold = 0.1;  // of full scale, with binary
};

// A tactile skin made for the scenario (its "skin" object) rather than read
// from a file: rows x cols taxels (MuJoCo touch sensors on box sites,
// `pitch` apart) on the top of a flat patch (radius 0) or round a cylinder
// of `radius` whose axis runs along x (a forearm: a row of taxels runs along
// the axis, the rows follow each other round it), and a finger to stroke it
// (a dome of small spheres on three slide joints with position servos, as
// finger-strokes needs). Taxel k = row * cols + col sits at x = (col - (cols
// - 1) / 2) pitch and, on the flat patch, y = (row - (rows - 1) / 2) pitch; on
// the cylinder at the angle (row - (rows - 1) / 2) pitch / radius from its
// top, so neighbours along the surface stay `pitch` apart. More `fingers`
// (finger, finger1, ...: each strokes on its own) pass through each other.
// Two `patches` (flat only) make two bodies, side by side along x with a
// seam of one missing column between them: "skin" holds taxels 0 .. rows x
// cols - 1 (its patch centred at x = -(cols + 1) pitch / 2), "skin2" the
// rest (at +(cols + 1) pitch / 2), on a slide joint along y with the
// position servo skin2_y (finger-strokes shifts it to and fro: body parts).
struct GeneratedSkin {
  int rows = 0;  // 0: none
  int cols = 0;
  double pitch = 0.01;  // m
  double radius = 0.0;  // m; 0 = flat
  int fingers = 1;
  int patches = 1;  // 1 or 2
};
inline constexpr int kMaxSkinPatches = 2;
inline constexpr int kMaxSkinTaxels = 65536;
inline constexpr int kMaxSkinFingers = 10;
// The rows may span at most this angle round a cylinder (radians, 120
// degrees), so that the finger, pressing straight down, meets the skin.
inline constexpr double kMaxSkinArc = 2.0943951023931953;
// What is wrong with `skin` ("rows x cols is 70000 taxels: at most 65536"),
// or "" when GeneratedSkinModel can build it.
std::string GeneratedSkinProblem(const GeneratedSkin& skin);
// The MJCF text of a `skin` without a problem.
std::string GeneratedSkinModel(const GeneratedSkin& skin);

// A scenario file (JSON), resolved. See docs/scenarios.md for the schema.
struct Scenario {
  std::string name;         // file stem, e.g. "khepera-rotate"
  std::string description;
  std::string file;         // where it was read from
  std::vector<std::string> model_files;  // MJCF files, composed in this order
  GeneratedSkin skin;                    // composed before the files when rows > 0
  std::string base_body;    // the robot's body; "" = root body of the first sensor
  std::array<double, 3> light{0.0, 0.0, 0.5};  // point light, m, world frame
  double step = 0.064;      // control and recording step, s
  int physics_substeps = 8; // physics steps per control step
  int64_t steps = 10000;    // control steps to record
  double noise = 0.1;       // Gaussian noise sigma, fraction of full scale (1)
  uint64_t seed = 1;
  // height fields whose heights are drawn from the seed ("" = none)
  std::string terrain_hfield;
  double terrain_bump_height = 1.0;  // fraction of the hfield's elevation range
  BehaviourConfig behaviour;
  SensorMove move_sensor;
  TouchReading touch;
};

// Loads a scenario: a built-in name (see BuiltInScenarios) or a path to a
// JSON file. Model paths resolve against the scenario's folder, then the
// models folder. Throws InputError naming the file, line and column.
Scenario LoadScenario(const std::string& name_or_path);
// The same from the text of a scenario file; `file` names it in errors and
// its folder is where model paths resolve first.
Scenario ParseScenarioText(const std::string& text, const std::string& file);

struct BuiltInScenario {
  std::string name;
  std::string description;
};
// The scenario files (*.json) of `folder`, each named by its file's stem
// and loaded for its description; sorted by name. BuiltInScenarios() is
// those of the models folder's scenarios/.
std::vector<BuiltInScenario> ScenarioFiles(const std::string& folder);
std::vector<BuiltInScenario> BuiltInScenarios();

// Where built-in models and scenarios are: $BODYSCHEMA_MODELS, else the
// share folder next to the executable (bin/../share/bodyschema/models), else
// the install prefix's, else the source tree's.
std::string ModelsDirectory();

struct Pose {
  std::array<double, 3> position{};    // m, world frame
  std::array<double, 4> quaternion{};  // w, x, y, z
};

// One running simulation. Not copyable; each instance owns its MuJoCo model.
class Simulation {
 public:
  // Throws InputError (bad model file or scenario) or std::runtime_error.
  explicit Simulation(const Scenario& scenario);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // The sensors, in model order: light sensors (sites whose name starts with
  // "light") and taxels (sites named "taxel*", each with a MuJoCo touch
  // sensor on it).
  const std::vector<std::string>& sensor_names() const;
  // Each sensor's position in the frame of the body it sits on (m), n x 3,
  // now; with a move_sensor, the layout before the move and the one the run
  // ends with (known from the start).
  Matrix SensorPositionsInBody() const;
  Matrix SensorPositionsBeforeMove() const;
  Matrix SensorPositionsAfterMove() const;
  // The body each sensor sits on.
  const std::vector<std::string>& sensor_bodies() const;

  // Advances one control step: behaviour, physics substeps, sensor readings.
  void Step();
  int64_t steps_done() const;
  double time() const;  // s, = steps_done * step

  // Readings after the last Step: max(0, n . l) if the path to the light is
  // clear, else 0, plus noise (clean_readings: without the noise).
  std::span<const double> readings() const;
  std::span<const double> clean_readings() const;

  // Of all readings so far where a sensor faced the light (n . l > 0), the
  // fraction whose path to the light was blocked: how much of the signal is
  // shadow rather than orientation.
  double shadowed_fraction() const;

  Pose base_pose() const;
  // The z component of the base body's z axis: 1 upright, < 0 upside down.
  double base_uprightness() const;
  // MuJoCo warnings raised so far (instabilities, contact overflow), one line each.
  std::vector<std::string> warnings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bodyschema

#endif  // BODYSCHEMA_SIM_HPP_
