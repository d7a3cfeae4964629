// The experiment's plain data: what was run and what came out. The report
// reads only this header (and the core's), never the runner or the simulator.
#ifndef BODYSCHEMA_SRC_EXPERIMENT_RESULTS_HPP_
#define BODYSCHEMA_SRC_EXPERIMENT_RESULTS_HPP_

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/estimator.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema::experiment {

// One condition of the paper: a built-in scenario with a Table 1 preset.
struct Condition {
  std::string name;      // "rotate", "random", "avoid", "follow", "quadruped"
  std::string label;     // "(a) rotation", ...
  std::string scenario;  // built-in scenario name
  std::string robot;     // "khepera", "quadruped" or "skin"
  EstimatorOptions options;
  // steps between two error rows, or 0 for the experiment's error_every (a
  // row is a map: a skin's 256 taxels make them costly)
  int error_every = 0;
  int ErrorEvery(int experiment_default) const {
    return error_every > 0 ? error_every : experiment_default;
  }
  // steps per run, or 0 for the scenario's; the experiment's --steps, when
  // given, is every run's
  int64_t steps = 0;
};

struct ExperimentOptions {
  std::vector<Condition> conditions;
  int runs = 10;                 // seeds first_seed .. first_seed + runs - 1
  uint64_t first_seed = 1;
  int jobs = 1;                  // runs simulated at once
  std::optional<int64_t> steps;  // override every scenario's length
  int error_every = 100;         // steps between two error rows
  // the methods each run estimates with, on the same simulated readings
  // (the paper's first); each condition's options give w, T and the rest
  std::vector<EstimatorMethod> methods = {EstimatorMethod::kPaper};
  // steps at which the aligned positions are kept, per robot, as fractions
  // of the run length: Fig. 5 at 0, 2,000 and 10,000 of 10,000 steps; Fig. 8
  // at 0, 5,000 and 40,000 of 40,000
  std::map<std::string, std::vector<double>> snapshot_fractions = {
      {"khepera", {0.0, 0.2, 1.0}}, {"quadruped", {0.0, 0.125, 1.0}}, {"skin", {0.0, 0.2, 1.0}}};
  // this process's share of the runs (experiment --shard I/N): job k, counted
  // in condition then run order from first_job, runs when
  // k % shard_count == shard_index; each run is the same whichever shard has it
  int shard_index = 0;  // 0 .. shard_count - 1
  int shard_count = 1;
  int64_t first_job = 0;
};

// Both errors at one step of a run (a row of errors.csv).
using ErrorRow = ErrorAtStep;  // not valid before the first update

// The estimate at one step, aligned onto the truth (Procrustes: translation,
// rotation, reflection and scale), in the truth's frame and metres.
struct PositionSnapshot {
  int64_t step = 0;
  Matrix aligned;
};

// The world a run used, from its scenario.
struct RunSetting {
  double step_seconds = 0.0;        // control and recording step, s
  double noise = 0.0;               // sensor noise sigma, fraction of full scale
  std::array<double, 3> light{};    // the point light, m, world frame
};

struct RunResult {
  std::string condition;
  EstimatorMethod method = EstimatorMethod::kPaper;
  int run = 0;  // 1-based
  uint64_t seed = 0;
  int64_t steps = 0;
  RunSetting setting;
  std::vector<std::string> sensor_names;
  Matrix truth;  // n x dim, in the body frame (metres), reduced to the estimate's dim
  std::vector<ErrorRow> error_rows;
  std::vector<PositionSnapshot> snapshots;
  std::vector<int> unmeasured_sensors;  // at the end of the run
  Matrix final_dissimilarity;           // n x n, TDOA samples, at the end of the run
  double shadowed_fraction = 0.0;       // Simulation::shadowed_fraction at the end
  double min_uprightness = 1.0;         // lowest z component of the robot's z axis
  double max_extent = 0.0;              // largest |x| or |y| of the robot (m)
  // body parts at the end of the run (body_parts.hpp): each sensor's body in
  // the model and its position in that body's frame (n x 3, metres), and its
  // estimated part (1..K)
  std::vector<std::string> bodies;
  Matrix positions_in_body;
  std::vector<int> parts;
};

// Everything the report needs.
struct ExperimentResults {
  ExperimentOptions options;
  std::vector<RunResult> runs;  // condition, run, then method order
  // the two-part robots, for body parts only (the paper's method): not in
  // errors.csv or Figs. 5-8, whose one frame for all sensors they lack
  std::vector<Condition> parts_conditions;
  std::vector<RunResult> parts_runs;
  double wall_seconds = 0.0;    // of the runs (merged: the longest shard's)
  std::string command;          // how it was invoked
  int shards = 1;               // merged from this many shards (experiment merge)
};

}  // namespace bodyschema::experiment

#endif  // BODYSCHEMA_SRC_EXPERIMENT_RESULTS_HPP_
