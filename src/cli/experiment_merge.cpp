// `bodyschema experiment merge DIR... --out DIR`: the shards of one experiment
// (experiment --shard I/N) joined into the report one unsharded run writes.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <tuple>

#include "bodyschema/error.hpp"
#include "bodyschema/format.hpp"
#include "bodyschema/output_file.hpp"
#include "cli/commands.hpp"
#include "cli/experiment_plan.hpp"
#include "experiment/shard_file.hpp"
#include "report/report_writer.hpp"

namespace bodyschema::cli {

namespace fs = std::filesystem;

namespace {

struct ReadShard {
  std::string folder;
  experiment::ShardFile file;
};

ReadShard ReadShardFolder(const std::string& folder) {
  const std::string path = (fs::path(folder) / experiment::kShardFileName).string();
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(folder, 0, 0,
                     std::string("not a shard folder: no ") + experiment::kShardFileName +
                         " (experiment --shard I/N --out FOLDER writes one)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return {folder, experiment::ParseShardFile(text.str(), path)};
}

// Every shard of one experiment, each once, written by this bodyschema.
void CheckShards(const std::vector<ReadShard>& shards) {
  const ReadShard& first = shards.front();
  std::vector<const ReadShard*> by_index(first.file.count, nullptr);
  for (const ReadShard& s : shards) {
    if (s.file.version != BODYSCHEMA_VERSION) {
      throw InputError(s.folder, 0, 0,
                       "a shard of bodyschema " + s.file.version + ", this is " +
                           BODYSCHEMA_VERSION + ": run every shard with one version");
    }
    for (const auto& [name, value] : first.file.plan) {
      const auto it = s.file.plan.find(name);
      if (it == s.file.plan.end() || it->second != value) {
        throw InputError(s.folder, 0, 0,
                         "a shard of another experiment: its " + name + " is " +
                             (it == s.file.plan.end() ? "missing" : it->second) + ", " +
                             first.folder + "'s " + value);
      }
    }
    if (s.file.count != first.file.count) {
      throw InputError(s.folder, 0, 0,
                       "shard " + std::to_string(s.file.index) + "/" +
                           std::to_string(s.file.count) + ", but " + first.folder + " is one of " +
                           std::to_string(first.file.count));
    }
    const ReadShard*& seen = by_index[s.file.index - 1];
    if (seen) {
      throw InputError(s.folder, 0, 0,
                       "shard " + std::to_string(s.file.index) + "/" +
                           std::to_string(s.file.count) + " again (" + seen->folder + " is too)");
    }
    seen = &s;
  }
  std::string missing;
  int missing_count = 0;
  for (size_t k = 0; k < by_index.size(); ++k) {
    if (by_index[k]) continue;
    missing += (missing.empty() ? "" : ", ") + std::to_string(k + 1);
    ++missing_count;
  }
  if (missing_count > 0) {
    throw UsageError("experiment merge: " + std::string(missing_count > 1 ? "shards " : "shard ") +
                     missing + " of " + std::to_string(first.file.count) +
                     (missing_count > 1 ? " are missing" : " is missing"));
  }
}

// The shards' runs in the order of one unsharded run's (condition, run,
// method), each exactly once.
std::vector<experiment::RunResult> JoinRuns(std::vector<experiment::RunResult> runs,
                                            const experiment::ExperimentOptions& options,
                                            const std::string& where) {
  auto position = [&](const experiment::RunResult& r) {
    const auto c =
        std::find_if(options.conditions.begin(), options.conditions.end(),
                     [&](const experiment::Condition& x) { return x.name == r.condition; });
    const auto m = std::find(options.methods.begin(), options.methods.end(), r.method);
    if (c == options.conditions.end() || m == options.methods.end() || r.run < 1 ||
        r.run > options.runs) {
      throw InputError(where, 0, 0,
                       "a run the plan does not have: " + r.condition + " run " +
                           std::to_string(r.run) + ", " + EstimatorMethodName(r.method));
    }
    return std::make_tuple(c - options.conditions.begin(), r.run, m - options.methods.begin());
  };
  std::stable_sort(runs.begin(), runs.end(),
                   [&](const auto& a, const auto& b) { return position(a) < position(b); });
  const size_t expected = options.conditions.size() * options.methods.size() * options.runs;
  for (size_t k = 1; k < runs.size(); ++k) {
    if (position(runs[k]) == position(runs[k - 1])) {
      throw InputError(
          where, 0, 0,
          runs[k].condition + " run " + std::to_string(runs[k].run) + " is in two shards");
    }
  }
  if (runs.size() != expected) {
    throw InputError(where, 0, 0,
                     "the shards hold " + std::to_string(runs.size()) + " runs, the plan " +
                         std::to_string(expected));
  }
  return runs;
}

}  // namespace

int RunExperimentMerge(const ExperimentMergeArgs& args) {
  if (args.shards.empty()) throw UsageError("experiment merge: no shard folders given");
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(args.out, ec);
  for (const std::string& folder : args.shards) {
    if (!ec && fs::weakly_canonical(folder, ec) == out) {
      throw UsageError("option --out " + args.out + ": is one of the shards to merge");
    }
  }
  OutputFolder folder(args.out);
  std::vector<ReadShard> shards;
  for (const std::string& s : args.shards) shards.push_back(ReadShardFolder(s));
  CheckShards(shards);

  const ReadShard& first = shards.front();
  const ExperimentArgs plan_args = ArgsFromPlanFields(
      first.file.plan, (fs::path(first.folder) / experiment::kShardFileName).string());
  const ExperimentPlan plan = PlanExperiment(plan_args);
  experiment::ExperimentResults results;
  results.options = plan.options;
  results.options.shard_count = 1;
  results.parts_conditions = plan.parts_options.conditions;
  std::vector<experiment::RunResult> runs, parts_runs;
  for (ReadShard& s : shards) {
    results.wall_seconds = std::max(results.wall_seconds, s.file.wall_seconds);
    for (auto& r : s.file.runs) runs.push_back(std::move(r));
    for (auto& r : s.file.parts_runs) parts_runs.push_back(std::move(r));
  }
  results.runs = JoinRuns(std::move(runs), plan.options, "experiment merge");
  results.parts_runs = JoinRuns(std::move(parts_runs), plan.parts_options, "experiment merge");
  results.command = args.command;
  results.shards = first.file.count;
  report::WriteReport(folder.staging(), results);
  folder.Commit();
  // runs as `experiment` counts them: simulations, each estimated by every method
  const size_t paper_runs = results.runs.size() / plan.options.methods.size();
  const size_t parts_runs_done = results.parts_runs.size() / plan.parts_options.methods.size();
  std::cout << "experiment merge: " << paper_runs + parts_runs_done << " runs from "
            << shards.size() << " shards (" << paper_runs << " of the paper's conditions, "
            << parts_runs_done << " of the two-part robots)\n"
            << "report: " << args.out << "/report.html (also report.md, errors.csv, "
            << "the figures as .png and .svg)\n";
  return 0;
}

}  // namespace bodyschema::cli
