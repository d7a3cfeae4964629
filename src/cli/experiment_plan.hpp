// `experiment`'s options as the runs they choose, shared by the command, its
// shards and their merge.
#ifndef BODYSCHEMA_SRC_CLI_EXPERIMENT_PLAN_HPP_
#define BODYSCHEMA_SRC_CLI_EXPERIMENT_PLAN_HPP_

#include <map>
#include <string>

#include "cli/commands.hpp"
#include "experiment/results.hpp"

namespace bodyschema::cli {

struct ExperimentPlan {
  experiment::ExperimentOptions options;        // the paper's conditions
  experiment::ExperimentOptions parts_options;  // the two-part robots, for body parts
  int total_runs() const {
    return static_cast<int>(options.conditions.size() + parts_options.conditions.size()) *
           options.runs;
  }
};

// The conditions, methods, seeds and steps the arguments choose, with
// --shard's share set in both option sets (the two-part robots' runs count
// on after the paper's). Throws UsageError naming the option at fault.
ExperimentPlan PlanExperiment(const ExperimentArgs& args);

// The options that choose the runs (not --jobs, --out or --shard), by name,
// as a shard file keeps them; and back (throws InputError(path, ...) on a
// field that is missing or not a number).
std::map<std::string, std::string> PlanFields(const ExperimentArgs& args);
ExperimentArgs ArgsFromPlanFields(const std::map<std::string, std::string>& fields,
                                  const std::string& path);

// --shard "I/N" (1 <= I <= N <= kMaxShards) as {I, N}; {1, 1} for "".
struct ShardSpec {
  int index = 1;
  int count = 1;
};
inline constexpr int kMaxShards = 100000;
ShardSpec ParseShard(const std::string& text);

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_EXPERIMENT_PLAN_HPP_
