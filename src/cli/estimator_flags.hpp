// A resumed state against the flags (estimator_flags.cpp); the flags'
// resolution itself is in commands.hpp.
#ifndef BODYSCHEMA_SRC_CLI_ESTIMATOR_FLAGS_HPP_
#define BODYSCHEMA_SRC_CLI_ESTIMATOR_FLAGS_HPP_

#include <optional>
#include <string>
#include <vector>

#include "bodyschema/estimator.hpp"
#include "bodyschema/state_file.hpp"
#include "cli/commands.hpp"

namespace bodyschema::cli {

// The options of a resumed state, checked against the flags the user gave:
// a flag that contradicts the state is a UsageError (the state's options
// are the ones that produced its averages). The threads are the flags'.
// saved_sensors: the state's, by which --pairs auto resolves.
EstimatorOptions CheckResumedOptions(const EstimatorFlags& flags, const EstimatorOptions& saved,
                                     int saved_sensors, const std::string& file);

// The saved state, for these sensors: the names must be the recording's
// (InputError naming `file` otherwise, or for a state that does not check).
// The summary's "options: window 60, max-lag 90, ..." line (no newline):
// what the estimator ran with, and the graph its Isomap chose.
std::string EstimatorOptionsLine(const EstimatorOptions& options,
                                 const std::optional<NeighbourGraph>& graph);

TdoaEstimator ResumeEstimator(const SavedState& saved, const std::vector<std::string>& names,
                              const std::string& file);

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_ESTIMATOR_FLAGS_HPP_
