// Experiment runner: one simulation feeding one estimator per run, runs in
// parallel on a small pool of threads.
#include "experiment/runner.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "bodyschema/evaluation.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/sim.hpp"

namespace bodyschema::experiment {

RunResult RunCondition(const Condition& condition, int run, uint64_t seed,
                       std::optional<int64_t> steps, int error_every,
                       const std::vector<double>& snapshot_fractions) {
  Scenario scenario = LoadScenario(condition.scenario);
  scenario.seed = seed;
  if (steps) scenario.steps = *steps;
  Simulation simulation(scenario);

  RunResult result;
  result.condition = condition.name;
  result.run = run;
  result.seed = seed;
  result.steps = scenario.steps;
  result.setting = {scenario.step, scenario.noise, scenario.light};
  result.sensor_names = simulation.sensor_names();
  // the truth as `estimate --truth` reads it: reduced to the estimate's dimension
  result.truth = TruthForEstimate(simulation.SensorPositionsInBody(), condition.options.dim);
  const int n = static_cast<int>(result.sensor_names.size());

  EvaluationSchedule schedule;
  schedule.unit = EvaluationSchedule::Unit::kSamples;
  schedule.every = error_every;
  schedule.at_end = true;
  for (double f : snapshot_fractions) {
    schedule.extra_samples.push_back(
        static_cast<int64_t>(f * static_cast<double>(scenario.steps) + 0.5));
  }

  TdoaEstimator estimator(n, condition.options);
  // step s of a run: the estimator has seen the readings of steps 0 .. s-1
  EvaluationLoop loop(&estimator, schedule, &result.truth, [&](const Evaluation& e) {
    const int64_t step = e.snapshot.samples_seen;
    if (e.snapshot.status == MappingStatus::kFailed) {
      throw std::runtime_error(condition.name + " run " + std::to_string(run) + ", step " +
                               std::to_string(step) + ": " + e.snapshot.message);
    }
    if (e.on_schedule) result.error_rows.push_back({step, e.errors});
    if (e.extra) {
      result.snapshots.push_back({step, AlignProcrustes(result.truth, e.snapshot.positions).aligned});
    }
    if (step == scenario.steps) {
      result.unmeasured_sensors = e.snapshot.unmeasured_sensors;
      result.final_dissimilarity = e.snapshot.dissimilarities.values;
      result.shadowed_fraction = simulation.shadowed_fraction();
    }
  });
  std::vector<double> row(n);
  for (int64_t s = 0; s < scenario.steps; ++s) {
    if (s > 0) simulation.Step();
    const Pose pose = simulation.base_pose();
    result.min_uprightness = std::min(result.min_uprightness, simulation.base_uprightness());
    result.max_extent = std::max(
        {result.max_extent, std::abs(pose.position[0]), std::abs(pose.position[1])});
    // the values a recording file would hold, so that `estimate` on the
    // recording of this run gives the same errors
    const auto readings = simulation.readings();
    for (int i = 0; i < n; ++i) row[i] = RecordingWriter::QuantiseReading(readings[i]);
    loop.AddSample(row);
  }
  loop.Finish();
  return result;
}

std::vector<RunResult> RunExperiment(const ExperimentOptions& options,
                                     const std::function<void(int, int)>& progress) {
  struct Job {
    size_t condition;
    int run;
  };
  std::vector<Job> jobs;
  for (size_t c = 0; c < options.conditions.size(); ++c) {
    for (int r = 1; r <= options.runs; ++r) jobs.push_back({c, r});
  }
  // longest first (the quadruped), so the pool finishes together
  std::vector<size_t> order(jobs.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return (options.conditions[jobs[a].condition].robot == "quadruped") >
           (options.conditions[jobs[b].condition].robot == "quadruped");
  });

  std::vector<RunResult> results(jobs.size());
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
          results[order[k]] = RunCondition(condition, job.run,
                                           options.first_seed + static_cast<uint64_t>(job.run - 1),
                                           options.steps, options.error_every, fractions);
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
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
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
  return results;
}

}  // namespace bodyschema::experiment
