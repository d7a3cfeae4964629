// Command-line entry point: parses arguments (CLI11 lives only here) and
// turns every error into one line on stderr and a non-zero exit code.
// `simulate` and `experiment` exist when the simulator is built
// (BODYSCHEMA_WITH_SIM).
#include <CLI/CLI.hpp>
#include <iostream>

#include "bodyschema/error.hpp"
#include "cli/commands.hpp"

namespace {

using bodyschema::cli::EstimatorFlags;

void AddEstimatorFlags(CLI::App* command, EstimatorFlags* flags) {
  command->add_option("--preset", flags->preset,
                      "Table 1 parameters: khepera (w 60, T 90, stride 10, lambda 0.001, "
                      "dim 2; the default) or quadruped (w 80, T 200, stride 10, "
                      "lambda 0.001, dim 3). Explicit options override it.");
  command->add_option("--window,-w", flags->window,
                      "Correlation window w, samples (>= 2)");
  command->add_option("--max-lag,-T", flags->max_lag,
                      "Largest lag searched T, samples (>= 0): lags -T..T");
  command->add_option("--stride", flags->stride,
                      "Samples between two TDOA updates (>= 1)");
  command->add_option("--rate", flags->rate,
                      "Learning rate lambda of eq. 7, per update (0 < lambda <= 1)");
  command->add_option("--dim", flags->dim, "Dimension of the positions: 1, 2 or 3");
  command->add_option("--backend", flags->backend,
                      "Lag-search backend: direct (fast, default) or reference (slow, "
                      "from the definition)");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bodyschema: learn where a robot's sensors are from the time differences of "
      "arrival (TDOA) of the changes they see (Sugiura et al.)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("bodyschema ") + BODYSCHEMA_VERSION);

  bodyschema::cli::EstimateArgs estimate;
  CLI::App* estimate_command = app.add_subcommand(
      "estimate",
      "Estimate sensor positions from a recording CSV (header row, optional first column "
      "t or time in seconds, one column per sensor). Positions are in arbitrary units "
      "(TDOA samples), up to rotation, translation and mirror image.");
  estimate_command->add_option("recording", estimate.recording,
                               "Recording CSV, or - for standard input")
      ->required();
  AddEstimatorFlags(estimate_command, &estimate.flags);
  estimate_command->add_option("--truth", estimate.truth,
                               "True positions CSV (sensor,x,y[,z]); prints e_r (eq. 8) and "
                               "the Procrustes error");
  estimate_command->add_option("-o,--output", estimate.output,
                               "Write positions CSV (sensor,x,y[,z]) here; - = stdout");
  estimate_command->add_option("--history", estimate.history,
                               "Write a CSV row every --history-every updates: step (samples), "
                               "update, the errors with --truth, every sensor's position");
  estimate_command->add_option("--history-every", estimate.history_every,
                               "Updates between two history rows (>= 1)")
      ->capture_default_str();

#if BODYSCHEMA_WITH_SIM
  bodyschema::cli::SimulateArgs simulate;
  CLI::App* simulate_command = app.add_subcommand(
      "simulate",
      "Simulate a scenario in MuJoCo and write a recording CSV (time column in seconds, one "
      "column per light sensor, readings in [0, 1] plus noise).");
  simulate_command->add_option("scenario", simulate.scenario,
                               "A built-in scenario name (see --list) or a scenario JSON file");
  simulate_command->add_flag("--list", simulate.list,
                            "List the built-in scenarios and behaviours (with their parameters' "
                            "defaults) and exit");
  simulate_command->add_option("--steps", simulate.steps,
                               "Control steps to record (default: the scenario's)");
  simulate_command->add_option("--seed", simulate.seed,
                               "Random seed: start pose, behaviour, terrain, noise (default: the "
                               "scenario's)");
  simulate_command->add_option("--noise", simulate.noise,
                               "Gaussian noise sigma, fraction of full scale (0.1 = 10%; 0 = none)");
  simulate_command->add_option("-o,--output", simulate.output, "Recording CSV; - = stdout");
  simulate_command->add_option("--truth", simulate.truth,
                               "Write each sensor's position in its body's frame (m): "
                               "sensor,x,y,z");
  simulate_command->add_option("--trajectory", simulate.trajectory,
                               "Write the robot's pose per step: step,t (s),x,y,z (m),qw,qx,qy,qz");

  bodyschema::cli::ExperimentArgs experiment;
  CLI::App* experiment_command = app.add_subcommand(
      "experiment",
      "Reproduce the paper's experiment I (Figures 5-8): simulate every condition for several "
      "seeds, estimate the body schema as the robot moves, write a report.");
  experiment_command->add_option("robots", experiment.which,
                                 "khepera (conditions a, b, c and following), quadruped (d) or "
                                 "all")
      ->capture_default_str();
  experiment_command->add_option("--runs", experiment.runs, "Seeds per condition (>= 1)")
      ->capture_default_str();
  experiment_command->add_option("--jobs", experiment.jobs,
                                 "Runs simulated at once (default: one per core)");
  experiment_command->add_option("--out", experiment.out, "Report folder")->capture_default_str();
  experiment_command->add_option("--steps", experiment.steps,
                                 "Steps per run instead of the paper's 10,000 / 40,000 (shorter "
                                 "runs for a quick look)");
  experiment_command->add_option("--seed", experiment.seed,
                                 "First seed; run r uses seed + r - 1")
      ->capture_default_str();

#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "bodyschema: error: " << e.what() << "\n";
    return 2;
  }

  try {
    if (estimate_command->parsed()) return bodyschema::cli::RunEstimate(estimate);
#if BODYSCHEMA_WITH_SIM
    if (simulate_command->parsed()) return bodyschema::cli::RunSimulate(simulate);
    if (experiment_command->parsed()) {
      experiment.command = "bodyschema";
      for (int k = 1; k < argc; ++k) experiment.command += std::string(" ") + argv[k];
      return bodyschema::cli::RunExperimentCommand(experiment);
    }
#endif
  } catch (const bodyschema::cli::UsageError& e) {
    std::cerr << "bodyschema: error: " << e.what() << "\n";
    return 2;
  } catch (const bodyschema::InputError& e) {
    std::cerr << "bodyschema: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "bodyschema: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
