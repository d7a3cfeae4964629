// `bodyschema simulate`: a scenario in, a recording (and truth, trajectory) out.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>

#include "bodyschema/io.hpp"
#include "bodyschema/output_file.hpp"
#include "bodyschema/sim.hpp"
#include "cli/commands.hpp"
#include "cli/outputs.hpp"
#include "cli/progress.hpp"

namespace bodyschema::cli {
namespace {

constexpr const char* kTurnRateColumn = "turn_rate";

// The heading about the world's z axis of a pose's quaternion (w, x, y, z), rad.
double Yaw(const Pose& pose) {
  const auto& q = pose.quaternion;
  return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}

// simulate --list: the scenarios, the behaviours with their parameters'
// defaults, and the example scenario files, each description in one column.
void PrintScenarioList() {
  {
    const std::vector<BuiltInScenario> scenarios = BuiltInScenarios();
    // the examples beside the models: scenario files to copy and change
    const std::string example_dir = (std::filesystem::path(ModelsDirectory()) / "examples").string();
    std::vector<BuiltInScenario> examples = ScenarioFiles(example_dir);
    for (BuiltInScenario& e : examples) e.name += ".json";
    size_t width = 0;  // every description starts in one column
    for (const BuiltInScenario& s : scenarios) width = std::max(width, s.name.size());
    for (const BehaviourInfo& b : BuiltInBehaviours()) width = std::max(width, b.name.size());
    for (const BuiltInScenario& e : examples) width = std::max(width, e.name.size());
    auto padded = [width](const std::string& name) {
      return name + std::string(width + 2 - name.size(), ' ');
    };
    std::cout << "scenarios:\n";
    for (const BuiltInScenario& s : scenarios) {
      std::cout << "  " << padded(s.name) << s.description << "\n";
    }
    std::cout << "behaviours (parameter=default; docs/scenarios.md has their units):\n";
    for (const BehaviourInfo& b : BuiltInBehaviours()) {
      std::cout << "  " << padded(b.name);
      for (size_t k = 0; k < b.parameters.size(); ++k) {
        std::cout << (k ? " " : "") << b.parameters[k].name << '='
                  << FormatNumber(b.parameters[k].default_value);
      }
      std::cout << (b.parameters.empty() ? "(no numeric parameters)" : "") << "\n";
    }
    std::cout << "examples (scenario files in " << example_dir << "):\n";
    for (const BuiltInScenario& e : examples) {
      std::cout << "  " << padded(e.name) << e.description << "\n";
    }
  }
}

// --taxels ROWSxCOLS and --skin-radius on the scenario's generated skin.
void ApplySkinOptions(const SimulateArgs& args, Scenario* scenario) {
  if (args.taxels.empty() && !args.skin_radius && !args.fingers) return;
  const std::string option =
      !args.taxels.empty() ? "--taxels" : (args.skin_radius ? "--skin-radius" : "--fingers");
  if (scenario->skin.rows == 0) {
    throw UsageError("option " + option + ": " + scenario->file +
                     " has no generated skin (no \"skin\" object)");
  }
  GeneratedSkin skin = scenario->skin;
  const std::string quoted =
      "option" + (args.taxels.empty() ? "" : " --taxels " + args.taxels) +
      (args.skin_radius ? " --skin-radius " + FormatNumber(*args.skin_radius) : "") +
      (args.fingers ? " --fingers " + std::to_string(*args.fingers) : "");
  if (!args.taxels.empty()) {
    const size_t x = args.taxels.find('x');
    const auto whole = [&](const std::string& text, int* value) {
      int64_t parsed = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), parsed);
      if (text.empty() || error != std::errc() || end != text.data() + text.size() || parsed < 1 ||
          parsed > kMaxSkinTaxels) {
        throw UsageError(quoted + ": expected ROWSxCOLS, each 1 to " +
                         std::to_string(kMaxSkinTaxels) + " (e.g. 64x64)");
      }
      *value = static_cast<int>(parsed);
    };
    if (x == std::string::npos) whole("", &skin.rows);
    whole(args.taxels.substr(0, x), &skin.rows);
    whole(args.taxels.substr(x + 1), &skin.cols);
  }
  if (args.skin_radius) skin.radius = *args.skin_radius;
  if (args.fingers) {  // kept in range for the int: GeneratedSkinProblem names the limit
    skin.fingers = static_cast<int>(std::clamp<int64_t>(*args.fingers, 0, kMaxSkinFingers + 1));
  }
  if (const std::string problem = GeneratedSkinProblem(skin); !problem.empty()) {
    throw UsageError(quoted + ": " + problem);
  }
  scenario->skin = skin;
}

// The scenario named, with --steps, --seed, --noise and the skin's options
// applied and checked.
Scenario ScenarioOfArgs(const SimulateArgs& args) {
  if (args.scenario.empty()) throw UsageError("simulate needs a SCENARIO (or --list)");
  if (args.output.empty()) throw UsageError("simulate needs -o RECORDING.csv (- = stdout)");
  CheckOutputs({{"-o", args.output},
                {"--truth", args.truth},
                {"--truth-before-move", args.truth_before_move},
                {"--trajectory", args.trajectory}},
               {{"the scenario", args.scenario}});
  Scenario scenario = LoadScenario(args.scenario);
  if (!args.truth_before_move.empty() && scenario.move_sensor.sensor.empty()) {
    throw UsageError("option --truth-before-move: " + scenario.file +
                     " moves no sensor (no move_sensor)");
  }
  if (args.steps) {
    if (*args.steps < 1) throw UsageError("option --steps " + std::to_string(*args.steps) + ": must be >= 1");
    if (*args.steps > kMaxScenarioSteps) {
      throw UsageError("option --steps " + std::to_string(*args.steps) + ": must be at most " +
                       std::to_string(kMaxScenarioSteps));
    }
    scenario.steps = *args.steps;
  }
  if (args.seed) scenario.seed = *args.seed;
  if (args.noise) {
    if (!(*args.noise >= 0.0) || !std::isfinite(*args.noise)) {
      throw UsageError("option --noise " + FormatNumber(*args.noise) + ": must be >= 0");
    }
    if (*args.noise > kMaxScenarioNoise) {
      throw UsageError("option --noise " + FormatNumber(*args.noise) + ": must be at most " +
                       FormatNumber(kMaxScenarioNoise));
    }
    scenario.noise = *args.noise;
  }
  ApplySkinOptions(args, &scenario);
  return scenario;
}

// The truth is known before the run, so it comes first and whole, and
// `simulate -o - --truth t.csv | estimate - --truth t.csv` finds it; a robot
// of several bodies gets each sensor's body in a last column.
void WriteTruths(const SimulateArgs& args, const Simulation& simulation) {
  const auto& names = simulation.sensor_names();
  const std::vector<std::string>& bodies = simulation.sensor_bodies();
  const bool several_bodies = std::any_of(bodies.begin(), bodies.end(),
                                          [&](const std::string& b) { return b != bodies[0]; });
  auto write_truth = [&](const std::string& path, const Matrix& positions) {
    OutputFile truth_file(path);
    WritePositionsCsv(truth_file.stream(), names, positions, several_bodies ? "body" : "", bodies);
    truth_file.Commit();
  };
  if (!args.truth.empty()) write_truth(args.truth, simulation.SensorPositionsAfterMove());
  if (!args.truth_before_move.empty()) {
    write_truth(args.truth_before_move, simulation.SensorPositionsBeforeMove());
  }
}

void WriteTrajectoryRow(std::ostream& trajectory, int64_t step, const Simulation& simulation) {
  const Pose pose = simulation.base_pose();
  trajectory << step << ',' << FormatNumber(simulation.time());
  for (double v : pose.position) trajectory << ',' << FormatNumber(v, 7);
  for (double v : pose.quaternion) trajectory << ',' << FormatNumber(v, 7);
  trajectory << '\n';
}

}  // namespace

int RunSimulate(const SimulateArgs& args) {
  if (args.list) {
    PrintScenarioList();
    return 0;
  }
  Scenario scenario = ScenarioOfArgs(args);
  Simulation simulation(scenario);
  const auto& names = simulation.sensor_names();
  // every file is written aside and replaces its target only once complete
  WriteTruths(args, simulation);
  std::optional<OutputFile> trajectory_file;
  OutputFile recording_file(args.output);
  if (!args.trajectory.empty()) trajectory_file.emplace(args.trajectory);
  std::ostream* trajectory = trajectory_file ? &trajectory_file->stream() : nullptr;
  std::vector<std::string> columns = names;
  if (args.odometry) {
    if (std::find(names.begin(), names.end(), kTurnRateColumn) != names.end()) {
      throw UsageError(std::string("option --odometry: a sensor is already named ") +
                       kTurnRateColumn);
    }
    columns.push_back(kTurnRateColumn);
  }
  RecordingWriter writer(recording_file.stream(), columns);
  std::vector<double> row;
  double previous_yaw = 0.0;
  if (trajectory) *trajectory << "step,t,x,y,z,qw,qx,qy,qz\n";

  Progress progress("simulate " + scenario.name, scenario.steps);
  for (int64_t k = 0; k < scenario.steps; ++k) {
    if (k > 0) simulation.Step();
    if (args.odometry) {
      // the yaw turned since the previous step, over the step (0 at the start)
      const double yaw = Yaw(simulation.base_pose());
      const double rate =
          k == 0 ? 0.0 : std::remainder(yaw - previous_yaw, 2.0 * std::numbers::pi) / scenario.step;
      previous_yaw = yaw;
      const auto readings = simulation.readings();
      row.assign(readings.begin(), readings.end());
      row.push_back(rate);
      writer.WriteRow(simulation.time(), row);
    } else {
      writer.WriteRow(simulation.time(), simulation.readings());
    }
    if (trajectory) WriteTrajectoryRow(*trajectory, k, simulation);
    if (k % 256 == 0) progress.Update(k);
  }
  progress.Finish();
  for (const std::string& warning : simulation.warnings()) std::cerr << "warning: " << warning << "\n";
  recording_file.Check();
  if (trajectory_file) trajectory_file->Check();
  recording_file.Commit();
  if (trajectory_file) trajectory_file->Commit();
  return 0;
}

}  // namespace bodyschema::cli
