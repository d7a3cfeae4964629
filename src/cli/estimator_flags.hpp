// A resumed state against the flags (estimator_flags.cpp); the flags'
// resolution itself is in commands.hpp.
#ifndef BODYSCHEMA_SRC_CLI_ESTIMATOR_FLAGS_HPP_
#define BODYSCHEMA_SRC_CLI_ESTIMATOR_FLAGS_HPP_

#include <string>
#include <vector>

#include "bodyschema/estimator.hpp"
#include "bodyschema/state_file.hpp"
#include "cli/commands.hpp"

namespace bodyschema::cli {

// The options of a resumed state, checked against the flags the user gave:
// a flag that contradicts the state is a UsageError (the state's options
// are the ones that produced its averages). The threads are the flags'.
EstimatorOptions CheckResumedOptions(const EstimatorFlags& flags, const EstimatorOptions& saved,
                                     const std::string& file);

// The saved state, for these sensors: the names must be the recording's
// (InputError naming `file` otherwise, or for a state that does not check).
TdoaEstimator ResumeEstimator(const SavedState& saved, const std::vector<std::string>& names,
                              const std::string& file);

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_ESTIMATOR_FLAGS_HPP_
