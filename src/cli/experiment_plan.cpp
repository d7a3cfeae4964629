// `experiment`'s options as the runs they choose.
#include "cli/experiment_plan.hpp"

#include <algorithm>
#include <optional>
#include <thread>

#include "bodyschema/error.hpp"
#include "bodyschema/sim.hpp"
#include "cli/whole_integer.hpp"
#include "experiment/conditions.hpp"
#include "experiment/runner.hpp"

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

}  // namespace

ShardSpec ParseShard(const std::string& text) {
  if (text.empty()) return {};
  const size_t slash = text.find('/');
  const std::optional<int> index =
      slash == std::string::npos ? std::nullopt : WholeInteger<int>(text.substr(0, slash));
  const std::optional<int> count =
      slash == std::string::npos ? std::nullopt : WholeInteger<int>(text.substr(slash + 1));
  if (!index || !count) {
    throw UsageError("option --shard " + text + ": must be I/N, e.g. 2/4 (shard 2 of 4)");
  }
  if (*count < 1 || *count > kMaxShards) {
    throw UsageError("option --shard " + text + ": N must be 1 to " + std::to_string(kMaxShards));
  }
  if (*index < 1 || *index > *count) {
    throw UsageError("option --shard " + text + ": I must be 1 to N (" + std::to_string(*count) +
                     ")");
  }
  return {*index, *count};
}

// The paper's conditions and, for body parts, the two-part robots (with the
// paper's method, and the fused one when it runs), as the arguments choose
// them; or the touch conditions.
ExperimentPlan PlanExperiment(const ExperimentArgs& args) {
  if (args.which != "khepera" && args.which != "quadruped" && args.which != "all" &&
      args.which != "skin") {
    throw UsageError("argument " + args.which + ": must be khepera, quadruped, all or skin");
  }
  if (args.runs < 1)
    throw UsageError("option --runs " + std::to_string(args.runs) + ": must be >= 1");
  if (args.runs > kMaxRuns) {
    throw UsageError("option --runs " + std::to_string(args.runs) + ": must be at most " +
                     std::to_string(kMaxRuns));
  }
  if (args.jobs < 0)
    throw UsageError("option --jobs " + std::to_string(args.jobs) + ": must be >= 1");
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
  for (const experiment::Condition& c : experiment::SkinConditions()) {
    if (args.which == c.robot) options.conditions.push_back(c);
  }
  // body parts: the two-part robots, with the paper's method and, when it
  // runs, the fused one (whose span follows the motion's period)
  experiment::ExperimentOptions parts_options;
  if (std::count(options.methods.begin(), options.methods.end(), EstimatorMethod::kFused)) {
    parts_options.methods = {EstimatorMethod::kPaper, EstimatorMethod::kFused};
  }
  for (const experiment::Condition& c : experiment::TwoPartConditions()) {
    if (args.which == "all" || args.which == c.robot) parts_options.conditions.push_back(c);
  }
  CheckSteps(args, options);
  options.runs = args.runs;
  options.first_seed = args.seed;
  options.steps = args.steps;
  options.jobs = args.jobs > 0
                     ? args.jobs
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  parts_options.runs = options.runs;
  parts_options.first_seed = options.first_seed;
  parts_options.steps = options.steps;
  parts_options.jobs = options.jobs;
  const ShardSpec shard = ParseShard(args.shard);
  for (experiment::ExperimentOptions* o : {&options, &parts_options}) {
    o->shard_index = shard.index - 1;
    o->shard_count = shard.count;
  }
  parts_options.first_job = static_cast<int64_t>(options.conditions.size()) * options.runs;
  return {options, parts_options};
}

std::map<std::string, std::string> PlanFields(const ExperimentArgs& args) {
  return {{"robots", args.which},
          {"runs", std::to_string(args.runs)},
          {"seed", std::to_string(args.seed)},
          {"steps", args.steps ? std::to_string(*args.steps) : "scenario"},
          {"method", args.method}};
}

ExperimentArgs ArgsFromPlanFields(const std::map<std::string, std::string>& fields,
                                  const std::string& path) {
  auto field = [&](const std::string& name) {
    const auto it = fields.find(name);
    if (it == fields.end()) throw InputError(path, 0, 0, "the plan has no '" + name + "'");
    return it->second;
  };
  auto number = [&]<typename Integer>(const std::string& name, Integer* value) {
    const std::optional<Integer> parsed = WholeInteger<Integer>(field(name));
    if (!parsed) {
      throw InputError(path, 0, 0, "the plan's " + name + " '" + field(name) + "' is not a number");
    }
    *value = *parsed;
  };
  ExperimentArgs args;
  args.which = field("robots");
  args.method = field("method");
  number("runs", &args.runs);
  number("seed", &args.seed);
  if (field("steps") != "scenario") {
    int64_t steps = 0;
    number("steps", &steps);
    args.steps = steps;
  }
  if (fields.size() != PlanFields(args).size()) {
    throw InputError(path, 0, 0, "the plan has fields this bodyschema does not know");
  }
  return args;
}

}  // namespace bodyschema::cli
