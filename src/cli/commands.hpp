// The subcommands, as plain functions of plain argument structs, so that the
// CLI11 parsing (a heavy header) stays in main.cpp alone.
#ifndef BODYSCHEMA_SRC_CLI_COMMANDS_HPP_
#define BODYSCHEMA_SRC_CLI_COMMANDS_HPP_

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bodyschema/estimator.hpp"

namespace bodyschema::cli {

// A bad command-line value: what() is "option --name VALUE: constraint".
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The estimator options a user typed, each unset unless given.
struct EstimatorFlags {
  std::string preset;  // "", "khepera" or "quadruped"
  std::optional<int> window, max_lag, stride, dim;
  std::optional<double> rate;
  std::optional<int> threads;  // unset: one per core
  std::string backend;  // "" = auto
  std::string mapper;   // "" = the method's (classical-mds, or weighted-smacof)
  std::string method;   // "" = paper
  std::string follow_changes;  // "" = on (the robust method's), "on" or "off"
  std::optional<int> smoothing, neighbours;  // the similarity method's, isomap's
  std::vector<std::string> pairs;  // empty (all), or all, auto, nearest K
};

// Preset (khepera when none) with explicit flags on top. Throws UsageError.
EstimatorOptions ResolveEstimatorOptions(const EstimatorFlags& flags);
// --pairs: 0 (all), kAutoNearestPairs or K >= 1 (below the sensors: checked
// with them); unset if not given. Throws UsageError.
std::optional<int> ParsePairsFlag(const std::vector<std::string>& pairs);
// "all" or "nearest K", as the summary, --diagnostics and messages name a
// resolved EstimatorOptions::nearest_pairs.
std::string PairsName(int nearest_pairs);
// --follow-changes given for options whose method does not adapt: UsageError.
void CheckFollowChanges(const EstimatorFlags& flags, const EstimatorOptions& options);
// The flag that sets an EstimatorOptions field ("max_lag" -> "--max-lag").
std::string FlagForField(const std::string& field);

// `estimate`'s flags in three groups, each read by the steps that need it.
// What is read: the input, how, and the truth to compare with.
struct EstimateInputArgs {
  std::string path;               // a recording or arrival times; "-" = standard input
  std::string format = "series";  // "series" (a recording) or "arrivals"
  std::string time_column;        // optional: the recording's time column by name
  bool no_time_column = false;    // every column is a sensor
  std::optional<double> sample_rate;  // Hz: the rows' times where there is no time column
  std::string ego_turn_rate;      // optional: the recording column of the robot's turn rate
  std::string truth;              // optional: true positions, CSV
};

// How the positions are found: the estimator, the state it goes on from,
// body parts, the scale, and the arrival times' model.
struct EstimateMethodArgs {
  EstimatorFlags flags;
  std::string resume;                // optional: start from this state file
  std::optional<int> num_parts;      // optional: a fixed number of body parts
  std::string known_distance;        // optional "A,B,D": scale the positions so A and B are D apart
  std::optional<double> max_memory;  // GB an estimator may take (default: the machine's)
  std::string model;  // arrivals: "" or pairwise (the statistics), far-field, point-source or auto
  std::optional<double> speed;     // the models': wave speed, distance per time unit
  std::string statistic = "auto";  // arrivals without a model: auto, mean or upper
};

// What is written: every path is optional.
struct EstimateOutputArgs {
  std::string positions;                   // -o; "-" = standard output
  std::string format;                      // "" = by -o's extension (csv for stdout)
  std::string parent_frame = "base_link";  // URDF output: the sensors' parent link
  std::string frame = "axes";              // --frame: axes, anchor:A,B[,C[,D]], align:FILE, truth
  std::string history;
  int history_every = 100;
  std::string save_state;             // the estimator state at the end
  std::optional<int64_t> save_every;  // ... and every N samples seen
  std::string parts;                  // sensor,part
  std::string plot;                   // the layout as FILE.png or FILE.svg
  std::string report;                 // a report folder for this estimate
  std::string diagnostics;            // what the estimator did, JSON (recordings only)
  std::string sources;                // the point-source model's sources, CSV (arrivals only)
  bool verbose = false;               // the summary's more diagnostic lines (recordings only)
  std::string command;                // the command line, quoted in the report
};

struct EstimateArgs {
  EstimateInputArgs input;
  EstimateMethodArgs method;
  EstimateOutputArgs outputs;
};

// Returns the process exit code; throws InputError / UsageError on bad input.
int RunEstimate(const EstimateArgs& args);
// The --format arrivals path of RunEstimate (estimate_arrivals.cpp).
int RunEstimateArrivals(const EstimateArgs& args);

// The most seeds an experiment may run per condition (the most steps and noise
// are the scenario files', kMaxScenarioSteps and kMaxScenarioNoise in sim.hpp).
inline constexpr int kMaxRuns = 100'000;

struct BenchArgs {
  int sensors = 8;
  EstimatorFlags flags;   // the estimator's options, as for estimate
  double seconds = 1.0;   // time spent on each stage (flags.pairs: unset, auto)
};

// `bodyschema bench`: times one lag search and one whole update on synthetic
// data; the last line is machine-readable.
int RunBench(const BenchArgs& args);

struct SimulateArgs {
  std::string scenario;  // built-in name or path
  std::optional<int64_t> steps;
  std::optional<uint64_t> seed;
  std::optional<double> noise;
  std::string taxels;                 // "ROWSxCOLS": the generated skin's size; "" = the scenario's
  std::optional<double> skin_radius;  // m, the generated skin's cylinder; 0 = flat
  std::optional<int64_t> fingers;     // the generated skin's fingers
  std::string output;      // recording CSV, "-" = standard output
  std::string truth;       // optional positions CSV (the layout the run ends with)
  std::string truth_before_move;  // optional: with a move_sensor, the layout before it
  std::string trajectory;  // optional poses CSV
  bool odometry = false;   // a turn_rate column (rad/s) after the sensors
  bool list = false;
};

int RunSimulate(const SimulateArgs& args);

struct ExperimentArgs {
  std::string which = "all";  // khepera, quadruped or all
  int runs = 10;
  int jobs = 0;               // 0 = one per core
  std::string out = "report";
  std::optional<int64_t> steps;  // shorter runs (tests); default the paper's
  uint64_t seed = 1;             // first seed
  std::string method = "all";    // paper, robust, similarity, fused, both or all (= the four)
  std::string shard;             // "I/N": only the runs of shard I of N; "" = every run
  std::string command;           // the command line, quoted in the report
};

int RunExperimentCommand(const ExperimentArgs& args);

// `experiment merge DIR... --out DIR`: the shards' runs as one report.
struct ExperimentMergeArgs {
  std::vector<std::string> shards;  // folders written by experiment --shard
  std::string out = "report";
  std::string command;
};

int RunExperimentMerge(const ExperimentMergeArgs& args);

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_COMMANDS_HPP_
