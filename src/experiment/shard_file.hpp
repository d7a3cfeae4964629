// One shard of an experiment (experiment --shard I/N) as a file: the runs it
// did with every number as it came out, so that joining the shards
// (experiment merge) gives the report of one unsharded run, bit for bit.
#ifndef BODYSCHEMA_SRC_EXPERIMENT_SHARD_FILE_HPP_
#define BODYSCHEMA_SRC_EXPERIMENT_SHARD_FILE_HPP_

#include <map>
#include <string>
#include <vector>

#include "experiment/results.hpp"

namespace bodyschema::experiment {

// The file in a shard's folder.
inline constexpr const char* kShardFileName = "shard.json";

struct ShardFile {
  std::string version;                      // of the bodyschema that wrote it
  std::map<std::string, std::string> plan;  // the options that chose the runs, by name
  int index = 1;                            // this shard, 1 .. count
  int count = 1;
  std::string command;                // how the shard was invoked
  double wall_seconds = 0.0;          // of its runs
  std::vector<RunResult> runs;        // its share of ExperimentResults::runs, in order
  std::vector<RunResult> parts_runs;  // and of ExperimentResults::parts_runs
};

// JSON (numbers that read back to the same doubles; NaN and infinities as
// the strings "nan", "inf", "-inf").
std::string ShardFileText(const ShardFile& shard);
// Throws InputError(path, line, column, ...) on text that is not a shard
// file of this format (its JSON, a missing field, a value of the wrong type).
ShardFile ParseShardFile(const std::string& text, const std::string& path);

}  // namespace bodyschema::experiment

#endif  // BODYSCHEMA_SRC_EXPERIMENT_SHARD_FILE_HPP_
