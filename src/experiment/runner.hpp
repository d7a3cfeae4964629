// Running the experiment: the simulation feeds the estimator directly, runs
// in parallel on a small pool of threads.
#ifndef BODYSCHEMA_SRC_EXPERIMENT_RUNNER_HPP_
#define BODYSCHEMA_SRC_EXPERIMENT_RUNNER_HPP_

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "experiment/results.hpp"

namespace bodyschema::experiment {

// Runs every condition x run of the options' shard, `jobs` at a time; the
// results come back in condition then run order whatever `jobs` is. `progress(done, total)` is
// called from the calling thread after each run.
std::vector<RunResult> RunExperiment(const ExperimentOptions& options,
                                     const std::function<void(int, int)>& progress);

// One run: one simulation, one estimate per method (in `methods` order);
// deterministic in (condition, seed, steps), and each method's result the
// same whatever the others are.
std::vector<RunResult> RunCondition(const Condition& condition, int run, uint64_t seed,
                                    std::optional<int64_t> steps, int error_every,
                                    const std::vector<double>& snapshot_fractions,
                                    const std::vector<EstimatorMethod>& methods = {
                                        EstimatorMethod::kPaper});

// A condition's options for a method: the robust one maps with weighted SMACOF.
EstimatorOptions OptionsFor(const Condition& condition, EstimatorMethod method);

}  // namespace bodyschema::experiment

#endif  // BODYSCHEMA_SRC_EXPERIMENT_RUNNER_HPP_
