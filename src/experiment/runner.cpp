// Experiment runner: one simulation feeding one estimator per run, runs in
// parallel on a small pool of threads.
#include "experiment/runner.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "bodyschema/body_parts.hpp"
#include "bodyschema/evaluation.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/sim.hpp"

namespace bodyschema::experiment {

EstimatorOptions OptionsFor(const Condition& condition, EstimatorMethod method) {
  EstimatorOptions options = condition.options;
  options.method = method;
  options.mapper = ResolvedMapper(options);  // the method's own
  return options;
}

std::vector<RunResult> RunCondition(const Condition& condition, int run, uint64_t seed,
                                    std::optional<int64_t> steps, int error_every,
                                    const std::vector<double>& snapshot_fractions,
                                    const std::vector<EstimatorMethod>& methods) {
  Scenario scenario = LoadScenario(condition.scenario);
  scenario.seed = seed;
  if (const int64_t length = steps ? *steps : condition.steps; length > 0) scenario.steps = length;
  Simulation simulation(scenario);

  RunResult common;
  common.condition = condition.name;
  common.run = run;
  common.seed = seed;
  common.steps = scenario.steps;
  common.setting = {scenario.step, scenario.noise, scenario.light};
  common.sensor_names = simulation.sensor_names();
  common.bodies = simulation.sensor_bodies();
  common.positions_in_body = simulation.SensorPositionsInBody();
  // the truth as `estimate --truth` reads it: reduced to the estimate's dimension
  common.truth = TruthForEstimate(simulation.SensorPositionsInBody(), condition.options.dim);
  const int n = static_cast<int>(common.sensor_names.size());

  EvaluationSchedule schedule;
  schedule.unit = EvaluationSchedule::Unit::kSamples;
  schedule.every = error_every;
  schedule.at_end = true;
  for (double f : snapshot_fractions) {
    schedule.extra_samples.push_back(
        static_cast<int64_t>(f * static_cast<double>(scenario.steps) + 0.5));
  }

  std::vector<RunResult> results(methods.size(), common);
  std::vector<TdoaEstimator> estimators;
  std::vector<std::unique_ptr<EvaluationLoop>> loops;
  estimators.reserve(methods.size());
  for (size_t m = 0; m < methods.size(); ++m) {
    RunResult& result = results[m];
    result.method = methods[m];
    estimators.emplace_back(n, OptionsFor(condition, methods[m]));
    // step s of a run: the estimator has seen the readings of steps 0 .. s-1
    loops.push_back(std::make_unique<EvaluationLoop>(
        &estimators.back(), schedule, &result.truth, [&, m](const Evaluation& e) {
          RunResult& r = results[m];
          const int64_t step = e.snapshot.samples_seen;
          if (e.snapshot.status == MappingStatus::kFailed) {
            throw std::runtime_error(condition.name + " run " + std::to_string(run) + ", step " +
                                     std::to_string(step) + ": " + e.snapshot.message);
          }
          if (e.on_schedule) r.error_rows.push_back({step, e.errors});
          if (e.extra) {
            r.snapshots.push_back({step, AlignProcrustes(r.truth, e.snapshot.positions).aligned});
          }
          if (step == scenario.steps) {
            r.unmeasured_sensors = e.snapshot.unmeasured_sensors;
            r.final_dissimilarity = e.snapshot.dissimilarities.values;
            r.shadowed_fraction = simulation.shadowed_fraction();
            r.parts = FindBodyParts(estimators[m].PartSpread()).part;
          }
        }));
  }
  std::vector<double> row(n);
  double min_uprightness = 1.0, max_extent = 0.0;
  for (int64_t s = 0; s < scenario.steps; ++s) {
    if (s > 0) simulation.Step();
    const Pose pose = simulation.base_pose();
    min_uprightness = std::min(min_uprightness, simulation.base_uprightness());
    max_extent = std::max({max_extent, std::abs(pose.position[0]), std::abs(pose.position[1])});
    // the values a recording file would hold, so that `estimate` on the
    // recording of this run gives the same errors
    const auto readings = simulation.readings();
    for (int i = 0; i < n; ++i) row[i] = RecordingWriter::QuantiseReading(readings[i]);
    for (auto& loop : loops) loop->AddSample(row);
  }
  for (auto& loop : loops) loop->Finish();
  for (RunResult& result : results) {
    result.min_uprightness = min_uprightness;
    result.max_extent = max_extent;
  }
  return results;
}

namespace {

struct Job {
  size_t condition;
  int run;
};

// The options' shard of the (condition, run) jobs, in condition then run order.
std::vector<Job> ShardJobs(const ExperimentOptions& options) {
  std::vector<Job> jobs;
  const int64_t count = std::max(1, options.shard_count);
  int64_t job_index = options.first_job;
  for (size_t c = 0; c < options.conditions.size(); ++c) {
    for (int r = 1; r <= options.runs; ++r, ++job_index) {
      if (job_index % count == options.shard_index) jobs.push_back({c, r});
    }
  }
  return jobs;
}

}  // namespace

std::vector<RunResult> RunExperiment(const ExperimentOptions& options,
                                     const std::function<void(int, int)>& progress) {
  const std::vector<Job> jobs = ShardJobs(options);
  // longest first (the quadruped), so the pool finishes together
  std::vector<size_t> order(jobs.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return (options.conditions[jobs[a].condition].robot == "quadruped") >
           (options.conditions[jobs[b].condition].robot == "quadruped");
  });

  std::vector<std::vector<RunResult>> results(jobs.size());
  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::condition_variable finished;
  int done = 0;
  std::exception_ptr failure;
  auto worker = [&] {
    for (size_t k; (k = next.fetch_add(1)) < order.size();) {
      const Job& job = jobs[order[k]];
      const Condition& condition = options.conditions[job.condition];
      bool skip = false;
      {
        std::lock_guard<std::mutex> lock(mutex);
        skip = failure != nullptr;  // after a failure the rest only count down
      }
      if (!skip) {
        try {
          const std::vector<double>& fractions = options.snapshot_fractions.at(condition.robot);
          results[order[k]] = RunCondition(
              condition, job.run, options.first_seed + static_cast<uint64_t>(job.run - 1),
              options.steps, condition.ErrorEvery(options.error_every), fractions, options.methods);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!failure) failure = std::current_exception();
        }
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      finished.notify_one();
    }
  };
  const int threads = std::max(1, std::min<int>(options.jobs, static_cast<int>(jobs.size())));
  std::vector<std::thread> pool;
  try {
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  } catch (const std::system_error&) {
    // a memory or process limit: fewer runs at once, the same results
  }
  if (pool.empty()) worker();  // not one thread: the runs one after another, here
  {
    std::unique_lock<std::mutex> lock(mutex);
    int reported = -1;
    while (done < static_cast<int>(jobs.size())) {
      if (reported != done) {
        reported = done;
        lock.unlock();
        progress(reported, static_cast<int>(jobs.size()));
        lock.lock();
      }
      finished.wait(lock, [&] { return done != reported; });
    }
  }
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  progress(static_cast<int>(jobs.size()), static_cast<int>(jobs.size()));
  std::vector<RunResult> flat;
  for (std::vector<RunResult>& job : results) {
    for (RunResult& r : job) flat.push_back(std::move(r));
  }
  return flat;
}

}  // namespace bodyschema::experiment
