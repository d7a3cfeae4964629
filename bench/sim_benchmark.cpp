// BM_Simulate/<scenario>: control steps of a built-in scenario; the counter
// "realtime_factor" is simulated seconds per wall-clock second on one core.
#include <benchmark/benchmark.h>

#include "bodyschema/sim.hpp"

namespace {

void BM_Simulate(benchmark::State& state, const char* name) {
  const bodyschema::Scenario scenario = bodyschema::LoadScenario(name);
  const int64_t steps = 2000;
  for (auto _ : state) {
    bodyschema::Simulation sim(scenario);
    for (int64_t k = 1; k < steps; ++k) sim.Step();
    benchmark::DoNotOptimize(sim.readings().data());
  }
  state.counters["realtime_factor"] = benchmark::Counter(
      static_cast<double>(steps) * scenario.step, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK_CAPTURE(BM_Simulate, khepera_rotate, "khepera-rotate")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, khepera_random, "khepera-random")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, khepera_avoid, "khepera-avoid")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, khepera_follow, "khepera-follow")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, quadruped_walk, "quadruped-walk")->Unit(benchmark::kMillisecond);

}  // namespace
