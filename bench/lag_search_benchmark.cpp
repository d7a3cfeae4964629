// BM_LagSearch/<backend>/<sensors>/<window>/<lag>: one SEM update (eqs. 1-3).
// backend 0 = reference, 1 = direct. Compare backends by the ratio of their
// times in the same run; absolute times on a shared machine are noise.
#include <benchmark/benchmark.h>

#include <random>

#include "bodyschema/lag_search.hpp"

namespace {

void BM_LagSearch(benchmark::State& state) {
  const auto backend = static_cast<bodyschema::LagSearchBackend>(state.range(0));
  const int n = static_cast<int>(state.range(1)), w = static_cast<int>(state.range(2)),
            T = static_cast<int>(state.range(3));
  bodyschema::SensorWindows windows{n, w, T, {}};
  windows.samples.resize(static_cast<size_t>(n) * windows.length());
  std::mt19937_64 rng(1);
  std::normal_distribution<double> gauss;
  for (double& v : windows.samples) v = gauss(rng);
  auto search = bodyschema::CreateLagSearch(backend);
  bodyschema::LagSearchResult result;
  for (auto _ : state) {
    search->Search(windows, &result);
    benchmark::DoNotOptimize(result.tdoa.data());
  }
  // multiply-adds of the correlations: n^2 (2T + 1) w
  state.counters["MAC/s"] = benchmark::Counter(
      static_cast<double>(n) * n * (2 * T + 1) * w, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(bodyschema::LagSearchBackendName(backend));
}

BENCHMARK(BM_LagSearch)
    ->ArgNames({"backend", "sensors", "window", "lag"})
    ->Args({0, 8, 60, 90})
    ->Args({1, 8, 60, 90})
    ->Args({0, 8, 80, 200})
    ->Args({1, 8, 80, 200})
    ->Args({1, 64, 80, 200})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
