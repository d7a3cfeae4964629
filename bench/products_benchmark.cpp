// BM_Products/<sensors>/<batched>/<nonzero %>: 32 samples' products added to
// the upper triangle of an n x n running sum (the similarity method's, per
// sample), one sample at a time (batched 0, AddUpperProducts) or in one batch
// (1, PendingProducts: the same bits). Samples with values at a share of the
// sensors (100: a pressure skin's noise everywhere; 5: a few taxels touched).
// Compare by the ratio of the two in one run; absolute times on a shared
// machine are noise.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "core/activation_statistics.hpp"
#include "core/product_kernels.hpp"

namespace {

constexpr int kSamples = 32;

void BM_Products(benchmark::State& state) {
  const size_t n = static_cast<size_t>(state.range(0));
  const bool batched = state.range(1) != 0;
  const double share = static_cast<double>(state.range(2)) / 100.0;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> samples(kSamples, std::vector<double>(n));
  for (auto& y : samples) {
    for (double& v : y) v = unit(rng) < share ? gauss(rng) : 0.0;
  }
  std::vector<double> products(n * n, 0.0);
  std::vector<int> nonzero;
  bodyschema::internal::PendingProducts pending;
  for (auto _ : state) {
    for (const auto& y : samples) {
      if (batched) {
        pending.Add(y, products.data());
      } else {
        bodyschema::internal::AddUpperProducts(y, products.data(), &nonzero);
      }
    }
    pending.AddTo(products.data());
    benchmark::DoNotOptimize(products.data());
  }
  state.counters["samples/s"] =
      benchmark::Counter(kSamples, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(batched ? bodyschema::internal::ScaledRowsKernel() : "per sample");
}

BENCHMARK(BM_Products)
    ->ArgsProduct({{256, 1024, 4096}, {0, 1}, {100, 5}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
