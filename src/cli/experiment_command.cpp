// `bodyschema experiment`: the paper's Figures 5-8 as a report.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include "bodyschema/error.hpp"
#include "bodyschema/format.hpp"
#include "bodyschema/output_file.hpp"
#include "bodyschema/sim.hpp"
#include "cli/commands.hpp"
#include "cli/progress.hpp"
#include "experiment/conditions.hpp"
#include "experiment/runner.hpp"
#include "report/report_writer.hpp"

namespace bodyschema::cli {

namespace {

// --steps: at most the scenarios' limit, and at least every condition's
// buffer with every method (one TDOA update each).
void CheckSteps(const ExperimentArgs& args, const experiment::ExperimentOptions& options) {
  if (!args.steps) return;
  int needed = 0;
  // the method whose buffer is the longest, when its lags are the robust ones
  std::optional<EstimatorMethod> robust_lags_need_more;
  for (const experiment::Condition& c : options.conditions) {
    for (EstimatorMethod method : options.methods) {
      const EstimatorOptions estimator = experiment::OptionsFor(c, method);
      const int length = estimator.buffer_length();
      if (length > needed) {
        robust_lags_need_more =
            estimator.robust_lags() ? std::optional<EstimatorMethod>(method) : std::nullopt;
      }
      needed = std::max(needed, length);
    }
  }
  if (*args.steps > kMaxScenarioSteps) {
    throw UsageError("option --steps " + std::to_string(*args.steps) + ": must be at most " +
                     std::to_string(kMaxScenarioSteps));
  }
  if (*args.steps < needed) {
    throw UsageError(
        "option --steps " + std::to_string(*args.steps) + ": must be >= " + std::to_string(needed) +
        (robust_lags_need_more ? " (the " + EstimatorMethodName(*robust_lags_need_more) +
                                     " method's 3 x window + 6 x max-lag)"
                               : std::string(" (window + 2 x max-lag)")));
  }
}

// The paper's conditions and, for body parts, the two-part robots (with the
// paper's method), as the arguments choose them.
std::pair<experiment::ExperimentOptions, experiment::ExperimentOptions> PlanExperiment(
    const ExperimentArgs& args) {
  if (args.which != "khepera" && args.which != "quadruped" && args.which != "all") {
    throw UsageError("argument " + args.which + ": must be khepera, quadruped or all");
  }
  if (args.runs < 1) throw UsageError("option --runs " + std::to_string(args.runs) + ": must be >= 1");
  if (args.runs > kMaxRuns) {
    throw UsageError("option --runs " + std::to_string(args.runs) + ": must be at most " +
                     std::to_string(kMaxRuns));
  }
  if (args.jobs < 0) throw UsageError("option --jobs " + std::to_string(args.jobs) + ": must be >= 1");
  experiment::ExperimentOptions options;
  EstimatorMethod method;
  if (args.method == "both") {
    options.methods = {EstimatorMethod::kPaper, EstimatorMethod::kRobust};
  } else if (args.method == "all") {
    options.methods = {EstimatorMethod::kPaper, EstimatorMethod::kRobust,
                       EstimatorMethod::kSimilarity, EstimatorMethod::kFused};
  } else if (ParseEstimatorMethod(args.method, &method)) {
    options.methods = {method};
  } else {
    std::string names;
    for (const std::string& name : EnumNames(kEstimatorMethodNames)) names += name + ", ";
    throw UsageError("option --method " + args.method + ": must be " +
                     names.substr(0, names.size() - 2) + ", both or all");
  }
  for (const experiment::Condition& c : experiment::PaperConditions()) {
    if (args.which == "all" || args.which == c.robot) options.conditions.push_back(c);
  }
  // body parts: the two-part robots, with the paper's method
  experiment::ExperimentOptions parts_options;
  for (const experiment::Condition& c : experiment::TwoPartConditions()) {
    if (args.which == "all" || args.which == c.robot) parts_options.conditions.push_back(c);
  }
  CheckSteps(args, options);
  options.runs = args.runs;
  options.first_seed = args.seed;
  options.steps = args.steps;
  options.jobs = args.jobs > 0 ? args.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  parts_options.runs = options.runs;
  parts_options.first_seed = options.first_seed;
  parts_options.steps = options.steps;
  parts_options.jobs = options.jobs;
  return {options, parts_options};
}

}  // namespace

int RunExperimentCommand(const ExperimentArgs& args) {
  auto [options, parts_options] = PlanExperiment(args);
  // the report is written into a fresh folder beside --out and swapped in at
  // the end, so --out holds one run's files only; made first, so that a bad
  // --out fails before minutes of runs
  OutputFolder folder(args.out);

  const auto start = std::chrono::steady_clock::now();
  const int paper_runs = static_cast<int>(options.conditions.size()) * options.runs;
  const int total = paper_runs + static_cast<int>(parts_options.conditions.size()) * options.runs;
  Progress progress("experiment: runs", total);
  experiment::ExperimentResults results;
  results.options = options;
  results.runs = experiment::RunExperiment(options, [&](int done, int) { progress.Update(done); });
  results.parts_conditions = parts_options.conditions;
  results.parts_runs = experiment::RunExperiment(
      parts_options, [&](int done, int) { progress.Update(paper_runs + done); });
  progress.Finish();
  results.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  results.command = args.command;
  report::WriteReport(folder.staging(), results);
  folder.Commit();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "experiment: " << paper_runs << " runs (" << options.conditions.size()
            << " conditions x " << options.runs << " seeds, " << options.jobs << " jobs";
  if (options.methods.size() == 2) std::cout << "; the paper's method and the robust one on each";
  if (options.methods.size() > 2) {
    std::cout << "; the paper's, the robust, the similarity and the fused method on each";
  }
  std::cout << ")";
  if (!parts_options.conditions.empty()) {
    std::cout << " and " << total - paper_runs << " of the two-part robots for body parts";
  }
  std::cout << " in " << FormatNumber(seconds, 3) << " s\n"
            << "report: " << args.out << "/report.html (also report.md, errors.csv, "
            << "fig5-fig9 .png/.svg)\n";
  return 0;
}

}  // namespace bodyschema::cli
