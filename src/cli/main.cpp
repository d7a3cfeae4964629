// Command-line entry point: parses arguments (CLI11 lives only here); every error becomes one
// line on stderr and a non-zero exit code (cli/exit_codes). `simulate` and `experiment` exist
// when the simulator is built (BODYSCHEMA_WITH_SIM).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#if defined(__GLIBC__) || __has_include(<malloc.h>)
#include <malloc.h>
#endif
#include <optional>

#include "bodyschema/error.hpp"
#include "bodyschema/nearest_name.hpp"
#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "cli/integer_options.hpp"

namespace {

using bodyschema::cli::EstimatorFlags;
using bodyschema::cli::IntegerOptions;
using bodyschema::cli::UsageError;

IntegerOptions integer_options;

void AddEstimatorFlags(CLI::App* command, EstimatorFlags* flags) {
  command->add_option("--preset", flags->preset,
                      "Table 1 parameters: khepera (w 60, T 90, stride 10, lambda 0.001, "
                      "dim 2; the default) or quadruped (w 80, T 200, stride 10, "
                      "lambda 0.001, dim 3). Explicit options override it.");
  integer_options.Add(command, "--window,-w", &flags->window,
                      "Correlation window w, samples (>= 2; default: the preset's, khepera 60, "
                      "quadruped 80)");
  integer_options.Add(command, "--max-lag,-T", &flags->max_lag,
                      "Largest lag searched T, samples (>= 0): lags -T..T (default: the "
                      "preset's, khepera 90, quadruped 200)");
  integer_options.Add(command, "--stride", &flags->stride,
                      "Samples between two TDOA updates (>= 1; default: the preset's, 10)");
  command->add_option("--learning-rate,--rate", flags->rate,
                      "Learning rate lambda of eq. 7, per update (0 < lambda <= 1; default: the "
                      "preset's, 0.001); --rate is its old name (a learning rate, not a sample "
                      "rate)");
  integer_options.Add(command, "--dim", &flags->dim,
                      "Dimension of the positions: 1, 2 or 3 (default: the preset's, khepera 2, "
                      "quadruped 3)");
  integer_options.Add(command, "--threads", &flags->threads,
                      "Threads a lag search may use (default: one per core); never changes a "
                      "result");
  command->add_option("--backend", flags->backend,
                      "Lag-search backend: auto (the default: fft from 32 sensors on, below "
                      "that float32 where the CPU has AVX2+FMA or AVX-512, else direct), fft, "
                      "float32, direct (float64) or reference (slow, from the definition)");
  command->add_option("--method", flags->method,
                      "paper (the default: the paper's method exactly), robust (ours: w and T "
                      "from the signals' autocorrelation, edge and weak peaks as missing, a "
                      "clipped running mean, weighted SMACOF; no tuning of w and T to the "
                      "robot's motion needed), similarity (no lags: sensors whose smoothed "
                      "signals correlate sit close, mapped by isomap; Pierce and Kuipers' "
                      "sensor map) or fused (ours: the robust lags and the similarity as two "
                      "cues, each through a line of its own (a rate and an offset), mapped "
                      "together by SMACOF; the most accurate on our simulated motions and touch)");
  integer_options.Add(
      command, "--smoothing", &flags->smoothing,
      "With --method similarity or fused: samples a signal is averaged over before it is "
      "correlated (5, fused 3; 1 = none), and given, a taxel's activity (default: contacts')");
  integer_options.Add(
      command, "--neighbours", &flags->neighbours,
      "With --mapper isomap (the similarity method's) or --method fused: nearest neighbours each "
      "sensor links to, below the sensor count (default: the graph of least residual "
      "variance among 8 and mutual 4 to 12)");
  const char* pairs_help = "Pairs whose lags are searched: all, nearest K (each sensor's K "
      "partners most correlated at zero lag, 2 random far ones; mapped by sparse-smacof) or auto "
      "(the default: all below 2,048 sensors, else nearest 16)";
  command->add_option("--pairs", flags->pairs, pairs_help)->expected(1, 2);
  command->add_option(
      "--follow-changes", flags->follow_changes,
      "With --method robust or fused: on (the default) or off: a pair whose recent lags "
      "disagree with its average starts a fresh average, so the schema follows "
      "a body that changes");
  command->add_option("--mapper", flags->mapper,
                      "Mapping: default (the method's own: classical-mds for paper, "
                      "weighted-smacof for robust, isomap for similarity, nonmetric-smacof for "
                      "fused, which takes no other), classical-mds (the paper's), landmark-mds "
                      "(classical MDS of 64 landmarks, the rest triangulated: for thousands of "
                      "sensors), weighted-smacof (the robust method's), sparse-smacof (of a list "
                      "of pairs: --pairs nearest), isomap (classical MDS of shortest paths "
                      "through each sensor's nearest pairs: for cues sure of near pairs only) or "
                      "nonmetric-smacof (distances fitted to a monotone curve of the "
                      "dissimilarities: for cues whose rate of growth with distance is unknown)");
}

// The commands' names, in the order --help lists them.
std::vector<std::string> CommandNames(CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
    names.push_back(command->get_name());
  }
  return names;
}

// No command, or one that does not exist, named with the nearest one
// (CLI11 says "A subcommand is required" for both).
std::optional<std::string> UnknownCommand(CLI::App& app, int argc, char** argv) {
  const std::vector<std::string> commands = CommandNames(app);
  std::string list;
  for (size_t k = 0; k < commands.size(); ++k) {
    list += (k == 0 ? "" : k + 1 == commands.size() ? " and " : ", ") + commands[k];
  }
  if (argc < 2) return "a command is needed: " + list + " (bodyschema --help says more)";
  const std::string first = argv[1];
  if (first.empty() || first[0] == '-') return std::nullopt;  // --help, --version
  if (std::find(commands.begin(), commands.end(), first) != commands.end()) return std::nullopt;
  return "unknown command '" + first + "'" + bodyschema::DidYouMean(first, commands) +
         "; the commands are " + list;
}

// The first --option the command does not have, with the nearest one it has.
std::optional<std::string> UnknownOption(CLI::App& app, int argc, char** argv) {
  if (argc < 2) return std::nullopt;
  CLI::App* command = app.get_subcommand_ptr(argv[1]).get();
  if (!command) return std::nullopt;
  std::string command_name = command->get_name();
  int first = 2;  // a command of the command's (experiment merge) has its own options
  for (CLI::App* own : command->get_subcommands(
           [&](CLI::App* c) { return argc > 2 && c->get_name() == argv[2]; })) {
    command = own;
    command_name += " " + own->get_name();
    first = 3;
  }
  std::vector<std::string> options;
  for (const CLI::Option* option : command->get_options()) {
    for (const std::string& name : option->get_lnames()) options.push_back("--" + name);
  }
  for (int k = first; k < argc; ++k) {
    const std::string argument = argv[k];
    if (argument == "--") break;
    if (argument.size() < 3 || argument.compare(0, 2, "--") != 0) continue;
    const std::string name = argument.substr(0, argument.find('='));
    if (std::find(options.begin(), options.end(), name) != options.end()) continue;
    return "option " + name + ": " + command_name + " has no such option" +
           bodyschema::DidYouMean(name, options) + "; bodyschema " + command_name +
           " --help lists them";
  }
  return std::nullopt;
}

// The commands' options, one builder each; the Args they fill outlive the
// parse.
CLI::App* AddEstimateCommand(CLI::App* app, bodyschema::cli::EstimateArgs* estimate) {
  CLI::App* estimate_command = app->add_subcommand(
      "estimate",
      "Estimate sensor positions from a recording CSV (header row, optional first column "
      "t or time in seconds, one column per sensor), or with --format arrivals from the "
      "arrival times of events. Positions are in TDOA samples (arrival-time units; metres "
      "with --known-distance or --model far-field --speed), up to rotation, translation and "
      "mirror image.");
  estimate_command
      ->add_option("recording", estimate->input.path, "Recording CSV, or - for standard input")
      ->required();
  AddEstimatorFlags(estimate_command, &estimate->method.flags);
  estimate_command->add_option("--truth", estimate->input.truth,
                               "True positions CSV (sensor,x,y[,z]; any unit, metres from "
                               "simulate --truth); prints e_r (eq. 8) and the Procrustes error, "
                               "both free of the estimate's scale");
  estimate_command->add_option("-o,--output", estimate->outputs.positions,
                               "Write the positions here, in the format of the extension (.csv "
                               ".json .yaml .urdf .cfg) or of --output-format; - = stdout (CSV)");
  estimate_command->add_option("--history", estimate->outputs.history,
                               "Write a CSV row every --history-every updates: step (samples), "
                               "update, the errors with --truth, every sensor's position");
  integer_options.Add(estimate_command, "--history-every", &estimate->outputs.history_every,
                      "Updates between two history rows (>= 1)");
  estimate_command->add_option("--save-state", estimate->outputs.save_state,
                               "Write the whole estimator state (options included) to this file "
                               "at the end, with the other outputs or not at all (see --resume; it "
                               "may name the resumed state)");
  integer_options.Add(estimate_command, "--save-every", &estimate->outputs.save_every,
                      "With --save-state: also every N samples seen (>= 1)");
  estimate_command->add_option("--known-distance", estimate->method.known_distance,
                               "A,B,D: sensors A and B are D apart (say in metres): the positions "
                               "(-o, the summary, --plot, --report) come out in D's unit");
  estimate_command->add_option("--time-column", estimate->input.time_column,
                               "The recording's time column, by name (default: the first column "
                               "when it is named t, T, time or Time); not a sensor");
  estimate_command->add_flag("--no-time-column", estimate->input.no_time_column,
                             "Every column of the recording is a sensor, a first column named t "
                             "included");
  estimate_command->add_option("--sample-rate", estimate->input.sample_rate,
                               "Hz: the rows' rate, for a recording without a time column (row k "
                               "is at k / rate s): the summary's sample period, --ego-turn-rate");
  estimate_command->add_option("--max-memory", estimate->method.max_memory,
                               "GB the estimator's n x n statistics may take (default: this "
                               "machine's memory, or ulimit -v's limit); checked before the work");
  estimate_command->add_option("--plot", estimate->outputs.plot,
                               "Draw the layout into FILE.png or FILE.svg (with --truth: aligned "
                               "onto the truth, both errors in the title; 3D as three views)");
  estimate_command->add_flag("--verbose", estimate->outputs.verbose,
                             "More diagnostic lines in the summary (recordings): the time scale, "
                             "the map's stress, the unknown pairs, the least measured sensors");
  estimate_command->add_option("--diagnostics", estimate->outputs.diagnostics,
                               "Write what the estimator did as JSON (recordings): the time scale, "
                               "the shares of the lags measured, on the edge and weak, the unknown "
                               "pairs, the warnings (docs/cli.md, \"Diagnostics\")");
  estimate_command->add_option("--report", estimate->outputs.report,
                               "Write a report folder: report.html (self-contained) with the "
                               "layout, the averaged TDOA matrix, the error curves (with --truth "
                               "and --history) and the summary. A folder that exists is replaced "
                               "only if bodyschema wrote it (a folder with other files is "
                               "refused)");
  return estimate_command;
}

// estimate's input formats, output formats, ego-motion, parts and resuming.
void AddEstimateInputOptions(CLI::App* estimate_command, bodyschema::cli::EstimateArgs* estimate) {
  estimate_command->add_option("--format", estimate->input.format,
                               "Input: series (a recording, the default) or arrivals (one row per "
                               "event, the time each sensor saw it; empty where it did not)");
  estimate_command->add_option("--model", estimate->method.model,
                               "Arrivals: pairwise (the default: each pair's statistic, up to "
                               "scale), far-field (plane waves from unknown directions), "
                               "point-source (sources at unknown places and times: touches on a "
                               "skin, claps in a room) or auto (the one the table follows, and "
                               "why, in the summary); the models give metric positions, 3D with "
                               "--dim 3");
  estimate_command->add_option(
      "--speed", estimate->method.speed,
      "With a model (not pairwise): the wave speed, distance per time unit (343 for "
      "sound in m/s): positions in metres");
  estimate_command->add_option("--sources", estimate->outputs.sources,
                               "With --model point-source: write each event's source (place, "
                               "direction, emission time) as CSV");
  estimate_command->add_option("--statistic", estimate->method.statistic,
                               "Arrivals without a model: auto (default), mean or upper: how a "
                               "pair's |t_j - t_i| become its dissimilarity");
  estimate_command->add_option("--output-format", estimate->outputs.format,
                               "csv, json, yaml, urdf or odas (default: by -o's extension: .csv "
                               ".json .yaml .urdf .cfg)");
  estimate_command
      ->add_option("--parent-frame", estimate->outputs.parent_frame,
                   "URDF output: the link the sensors are fixed to")
      ->capture_default_str();
  estimate_command
      ->add_option("--frame", estimate->outputs.frame,
                   "The frame of the positions written: axes (the estimate's own), "
                   "anchor:A,B[,C[,D]] (origin at sensor A, x towards B, C in the xy plane at "
                   "y > 0, D at z > 0), align:FILE or truth (a positions CSV in metres, by "
                   "least squares; scaled too when the estimate is not in metres)")
      ->capture_default_str();
  estimate_command->add_option(
      "--ego-turn-rate", estimate->input.ego_turn_rate,
      "With --method robust: the recording column that holds the robot's own turn rate (rad per "
      "second of the time column, either sign; not a sensor): each lag is measured as the angle "
      "the robot turned over it, a pair's dissimilarity as its chord on a unit circle");
  estimate_command->add_option("--parts", estimate->outputs.parts,
                               "Find the body parts (sensors of parts that move apart are "
                               "uncorrelated given the others) and write sensor,part here; -o "
                               "then gives each part's positions in a frame of its own");
  integer_options.Add(estimate_command, "--num-parts", &estimate->method.num_parts,
                      "Body parts: this many (>= 1) instead of the number chosen from the data "
                      "(by the cuts, or the mean silhouette)");
  estimate_command->add_option("--resume", estimate->method.resume,
                               "Start from a state file written by --save-state, then read the "
                               "rest of the recording (same sensors; options from the file)");
}

CLI::App* AddBenchCommand(CLI::App* app, bodyschema::cli::BenchArgs* bench) {
  CLI::App* bench_command = app->add_subcommand(
      "bench",
      "Time one lag search and one whole update on synthetic data (fixed seed) at a given size, "
      "to choose a backend and a thread count. The last line is machine-readable.");
  integer_options.Add(bench_command, "--sensors", &bench->sensors, "Sensors");
  AddEstimatorFlags(bench_command, &bench->flags);
  bench_command->add_option("--seconds", bench->seconds, "Seconds spent timing each stage")
      ->capture_default_str();
  return bench_command;
}

#if BODYSCHEMA_WITH_SIM
CLI::App* AddSimulateCommand(CLI::App* app, bodyschema::cli::SimulateArgs* simulate) {
  CLI::App* simulate_command = app->add_subcommand(
      "simulate",
      "Simulate a scenario in MuJoCo and write a recording CSV (time column in seconds, one column "
      "per light sensor or taxel, readings in [0, 1] plus noise).");
  simulate_command->add_option("scenario", simulate->scenario,
                               "A built-in scenario name (see --list) or a scenario JSON file");
  simulate_command->add_flag("--list", simulate->list,
                            "List the built-in scenarios and behaviours (with their parameters' "
                            "defaults) and exit");
  integer_options.Add(simulate_command, "--steps", &simulate->steps,
                               "Control steps to record (default: the scenario's)");
  integer_options.Add(simulate_command, "--seed", &simulate->seed,
                               "Random seed: start pose, behaviour, terrain, noise (default: the "
                               "scenario's)");
  simulate_command->add_option("--noise", simulate->noise,
                               "Gaussian noise sigma, fraction of full scale (0.1 = 10%; 0 = none)");
  simulate_command->add_option("--taxels", simulate->taxels,
                               "ROWSxCOLS: a generated skin's size (at most 65536 taxels)");
  simulate_command->add_option("--skin-radius", simulate->skin_radius,
                               "m: a generated skin round a cylinder along x; 0 = flat");
  integer_options.Add(simulate_command, "--fingers", &simulate->fingers,
                      "Fingers stroking a generated skin, each on its own (1 to 10)");
  simulate_command->add_option("-o,--output", simulate->output, "Recording CSV; - = stdout");
  simulate_command->add_option("--truth", simulate->truth,
                               "Write each sensor's position in its body's frame (m): "
                               "sensor,x,y,z (with a move_sensor: where the run ends)");
  simulate_command->add_option("--truth-before-move", simulate->truth_before_move,
                               "With a scenario's move_sensor: write the layout before the move");
  simulate_command->add_option("--trajectory", simulate->trajectory,
                               "Write the robot's pose per step: step,t (s),x,y,z (m),qw,qx,qy,qz");
  simulate_command->add_flag("--odometry", simulate->odometry,
                             "Add a column turn_rate after the sensors: the base's yaw rate (rad/s, "
                             "counter-clockwise positive), for estimate --ego-turn-rate turn_rate");
  return simulate_command;
}

CLI::App* AddExperimentCommand(CLI::App* app, bodyschema::cli::ExperimentArgs* experiment) {
  CLI::App* experiment_command = app->add_subcommand(
      "experiment",
      "Reproduce the paper's experiment I (Figures 5-8): simulate every condition for several "
      "seeds, estimate the body schema as the robot moves, write a report.");
  experiment_command
      ->add_option("robots", experiment->which,
                   "khepera (a, b, c and following), quadruped (d), all (both) or skin (touch)")
      ->capture_default_str();
  integer_options.Add(experiment_command, "--runs", &experiment->runs,
                      "Seeds per condition (1 to 100000)");
  integer_options.Add(experiment_command, "--jobs", &experiment->jobs,
                      "Runs simulated at once (default: one per core)")
      ->default_str("one per core");
  experiment_command
      ->add_option("--out", experiment->out,
                   "Report folder; one that exists is replaced only if bodyschema wrote it "
                   "(a folder with other files is refused)")
      ->capture_default_str();
  integer_options.Add(experiment_command, "--steps", &experiment->steps,
                                 "Steps per run instead of the paper's 10,000 / 40,000 (shorter "
                                 "runs for a quick look)");
  integer_options.Add(experiment_command, "--seed", &experiment->seed,
                      "First seed; run r uses seed + r - 1");
  experiment_command
      ->add_option("--method", experiment->method,
                   "paper (the paper's method, as the paper ran it), robust (ours, on the same "
                   "presets), similarity (the signal-similarity sensor map), fused (ours: every "
                   "cue), both (paper and robust) or all four, side by side on the same simulated "
                   "readings")
      ->capture_default_str();
  experiment_command->add_option(
      "--shard", experiment->shard,
      "I/N: run only shard I of N (every N-th run, from the I-th) and write its runs to "
      "--out/shard.json, for experiment merge (docs/cli.md: GNU parallel, Slurm)");
  return experiment_command;
}

CLI::App* AddExperimentMergeCommand(CLI::App* experiment_command,
                                    bodyschema::cli::ExperimentMergeArgs* merge) {
  CLI::App* merge_command = experiment_command->add_subcommand(
      "merge",
      "Join the shards of one experiment (experiment --shard I/N) into the report one unsharded "
      "run writes: the same errors files, byte for byte");
  merge_command->add_option("shards", merge->shards, "Every shard's --out folder")->required();
  merge_command
      ->add_option("--out", merge->out,
                   "Report folder; one that exists is replaced only if bodyschema wrote it")
      ->capture_default_str();
  return merge_command;
}

// `experiment merge` takes the plan from its shards: experiment's options would go unused.
void RefuseExperimentOptions(const CLI::App& experiment_command) {
  for (const CLI::Option* option : experiment_command.get_options()) {
    if (option->count() == 0) continue;
    throw UsageError((option->nonpositional() ? "option " + option->get_name()
                                              : "argument " + option->results().front()) +
                     ": not with experiment merge (the shards' own options make the report)");
  }
}
#endif

// CLI11's parse, its errors as one line each; an exit code when the parse
// ends the run (an error, --help, --version), else nothing.
std::optional<int> ParseCommandLine(CLI::App& app, int argc, char** argv) {
  if (const std::optional<std::string> error = UnknownCommand(app, argc, argv)) {
    std::cerr << "bodyschema: error: " << *error << "\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError& e) {
    std::cerr << "bodyschema: error: " << UnknownOption(app, argc, argv).value_or(e.what()) << "\n";
    return 2;
  } catch (const CLI::Success& e) {  // --help, --help-all, --version: CLI11's own ends
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "bodyschema: error: " << e.what() << "\n";
    return 2;
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef M_TRIM_THRESHOLD
  // Keep freed memory for the next update (every block in the heap, up to 1 GB kept when freed):
  // n x n matrices would come back as fresh pages, faulted in one by one (docs/results.md).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
  CLI::App app{
      "bodyschema: learn where a robot's sensors are from the time differences of "
      "arrival (TDOA) of the changes they see (Sugiura et al.)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("bodyschema ") + BODYSCHEMA_VERSION);
  bodyschema::cli::EstimateArgs estimate;
  CLI::App* estimate_command = AddEstimateCommand(&app, &estimate);
  AddEstimateInputOptions(estimate_command, &estimate);
  bodyschema::cli::BenchArgs bench;
  CLI::App* bench_command = AddBenchCommand(&app, &bench);
#if BODYSCHEMA_WITH_SIM
  bodyschema::cli::SimulateArgs simulate;
  CLI::App* simulate_command = AddSimulateCommand(&app, &simulate);
  bodyschema::cli::ExperimentArgs experiment;
  CLI::App* experiment_command = AddExperimentCommand(&app, &experiment);
  bodyschema::cli::ExperimentMergeArgs merge;
  CLI::App* merge_command = AddExperimentMergeCommand(experiment_command, &merge);
#endif
  if (const std::optional<int> code = ParseCommandLine(app, argc, argv)) return *code;
  return bodyschema::cli::RunReportingErrors([&] {
    integer_options.ParseAll();
    if (estimate_command->parsed()) {
      estimate.outputs.command = bodyschema::cli::QuotedCommandLine(argc, argv);
      return bodyschema::cli::RunEstimate(estimate);
    }
    if (bench_command->parsed()) return bodyschema::cli::RunBench(bench);
#if BODYSCHEMA_WITH_SIM
    if (simulate_command->parsed()) return bodyschema::cli::RunSimulate(simulate);
    if (merge_command->parsed()) {
      RefuseExperimentOptions(*experiment_command);
      merge.command = bodyschema::cli::QuotedCommandLine(argc, argv);
      return bodyschema::cli::RunExperimentMerge(merge);
    }
    if (experiment_command->parsed()) {
      experiment.command = bodyschema::cli::QuotedCommandLine(argc, argv);
      return bodyschema::cli::RunExperimentCommand(experiment);
    }
#endif
    return 0;
  });
}
