// `bodyschema experiment`: the paper's Figures 5-8 as a report.
#include <chrono>
#include <filesystem>
#include <iostream>

#include "bodyschema/error.hpp"
#include "bodyschema/format.hpp"
#include "bodyschema/output_file.hpp"
#include "cli/commands.hpp"
#include "cli/experiment_plan.hpp"
#include "cli/progress.hpp"
#include "experiment/runner.hpp"
#include "experiment/shard_file.hpp"
#include "report/figures.hpp"
#include "report/report_writer.hpp"

namespace bodyschema::cli {

namespace {

// Of jobs 0 .. total - 1, how many have k % count == index (a shard's share).
int ShareOf(int total, int index, int count) {
  return index < total ? (total - index + count - 1) / count : 0;
}

void PrintRunsLine(const ExperimentArgs& args, const ExperimentPlan& plan, int paper_runs,
                   int total, double seconds) {
  const experiment::ExperimentOptions& options = plan.options;
  const int all_paper_runs = static_cast<int>(options.conditions.size()) * options.runs;
  if (args.shard.empty()) {
    std::cout << "experiment: " << paper_runs << " runs (";
  } else {
    std::cout << "experiment shard " << args.shard << ": " << paper_runs << " of " << all_paper_runs
              << " runs (";
  }
  std::cout << options.conditions.size() << " conditions x " << options.runs << " seeds, "
            << options.jobs << " jobs";
  if (options.methods.size() == 2) std::cout << "; the paper's method and the robust one on each";
  if (options.methods.size() > 2) {
    std::cout << "; the paper's, the robust, the similarity and the fused method on each";
  }
  std::cout << ")";
  if (!plan.parts_options.conditions.empty()) {
    std::cout << " and " << total - paper_runs << " of the two-part robots for body parts";
  }
  std::cout << " in " << FormatNumber(seconds, 3) << " s\n";
}

}  // namespace

int RunExperimentCommand(const ExperimentArgs& args) {
  const ExperimentPlan plan = PlanExperiment(args);
  const experiment::ExperimentOptions& options = plan.options;
  const experiment::ExperimentOptions& parts_options = plan.parts_options;
  const bool sharded = !args.shard.empty();
  // the report is written into a fresh folder beside --out and swapped in at
  // the end, so --out holds one run's files only; made first, so that a bad
  // --out fails before minutes of runs
  OutputFolder folder(args.out);

  const auto start = std::chrono::steady_clock::now();
  const int all_paper_runs = static_cast<int>(options.conditions.size()) * options.runs;
  const int paper_runs = ShareOf(all_paper_runs, options.shard_index, options.shard_count);
  const int total = ShareOf(plan.total_runs(), options.shard_index, options.shard_count);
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
  if (sharded) {
    experiment::ShardFile shard;
    shard.version = BODYSCHEMA_VERSION;
    shard.plan = PlanFields(args);
    shard.index = options.shard_index + 1;
    shard.count = options.shard_count;
    shard.command = args.command;
    shard.wall_seconds = results.wall_seconds;
    shard.runs = std::move(results.runs);
    shard.parts_runs = std::move(results.parts_runs);
    report::WriteReportFile(std::filesystem::path(folder.staging()) / experiment::kShardFileName,
                            experiment::ShardFileText(shard));
  } else {
    report::WriteReport(folder.staging(), results);
  }
  folder.Commit();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  PrintRunsLine(args, plan, paper_runs, total, seconds);
  if (sharded) {
    std::cout << "shard: " << args.out << "/" << experiment::kShardFileName
              << " (join the shards with: bodyschema experiment merge DIR... --out DIR)\n";
  } else {
    std::cout << "report: " << args.out << "/report.html (also report.md, errors.csv, "
              << "the figures as .png and .svg)\n";
  }
  return 0;
}

}  // namespace bodyschema::cli
