// Mapping thousands of sensors from the pairs a candidate list keeps:
// BM_SparseSmacof/<sensors>/<pairs per sensor>/<warm>: sparse weighted SMACOF
// of each sensor's K nearest pairs (and 2 random far ones), 2D, 5% noise;
// warm = 1 starts from the map of the previous update (the same layout, the
// dissimilarities noised afresh), as an online update does. Beside it, in
// the same run: dense weighted SMACOF of the same pairs, and classical MDS of
// every pair (the paper's mapper), at the sizes they finish in. Compare by
// ratios within one run; absolute times on a shared machine are noise. Both
// fits stop by the dense one's rule (1e-9), so they run the same iterations.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "bodyschema/mds.hpp"
#include "bodyschema/smacof.hpp"

namespace {

using bodyschema::Matrix;

struct Layout {
  Matrix truth;
  bodyschema::SparseDissimilarities pairs;
};

double Distance(const Matrix& x, int i, int j) {
  return std::hypot(x(i, 0) - x(j, 0), x(i, 1) - x(j, 1));
}

// `seed` noises the dissimilarities; the layout and its pairs are seed 1's.
Layout MakeLayout(int n, int nearest, uint64_t seed) {
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Layout layout;
  layout.truth = Matrix(n, 2);
  for (double& v : layout.truth.data) v = unit(random);
  std::set<std::pair<int, int>> kept;
  std::vector<int> others(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) others[j] = j;
    std::nth_element(others.begin(), others.begin() + nearest, others.end(), [&](int a, int b) {
      return Distance(layout.truth, i, a) < Distance(layout.truth, i, b);
    });
    for (int k = 0; k <= nearest; ++k) {
      if (others[k] != i) kept.insert(std::minmax(i, others[k]));
    }
    for (int k = 0; k < 2; ++k) {
      const int j = static_cast<int>(random() % n);
      if (j != i) kept.insert(std::minmax(i, j));
    }
  }
  std::mt19937_64 noise_random(seed);
  std::normal_distribution<double> gauss(0.0, 0.05);
  layout.pairs.num_sensors = n;
  for (const auto& [i, j] : kept) {
    layout.pairs.pairs.push_back(
        {i, j, Distance(layout.truth, i, j) * (1.0 + gauss(noise_random)), 1.0});
  }
  return layout;
}

bodyschema::Dissimilarities Dense(const bodyschema::SparseDissimilarities& sparse) {
  const int n = sparse.num_sensors;
  bodyschema::Dissimilarities d{n, Matrix(n, n), std::vector<double>(size_t(n) * n, 0.0),
                                std::vector<uint8_t>(size_t(n) * n, 0)};
  for (const bodyschema::SparsePair& p : sparse.pairs) {
    for (const auto& [a, b] : {std::pair(p.i, p.j), std::pair(p.j, p.i)}) {
      d.values(a, b) = p.dissimilarity;
      d.weights[size_t(a) * n + b] = p.weight;
      d.known[size_t(a) * n + b] = 1;
    }
  }
  return d;
}

void BM_SparseSmacof(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), k = static_cast<int>(state.range(1));
  const bool warm = state.range(2) != 0;
  const Layout layout = MakeLayout(n, k, 2);
  bodyschema::SparseSmacofOptions options;
  options.relative_tolerance = 1e-9;  // the dense fit's stopping rule: the same iterations
  options.solve_tolerance = 1e-10;    // and the same iterates
  Matrix previous;
  if (warm) {
    previous = bodyschema::SparseWeightedSmacof(MakeLayout(n, k, 3).pairs, 2).positions;
    options.start = &previous;
  }
  bodyschema::SmacofReport report;
  for (auto _ : state) {
    const bodyschema::MappingResult map =
        bodyschema::SparseWeightedSmacof(layout.pairs, 2, options, &report);
    benchmark::DoNotOptimize(map.positions.data.data());
  }
  state.counters["pairs"] = static_cast<double>(layout.pairs.pairs.size());
  state.counters["iterations"] = report.iterations;
  state.counters["stress"] = report.stress.back();
}

void BM_DenseWeightedSmacof(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), k = static_cast<int>(state.range(1));
  const bodyschema::Dissimilarities dense = Dense(MakeLayout(n, k, 2).pairs);
  bodyschema::SmacofReport report;
  for (auto _ : state) {
    const bodyschema::MappingResult map = bodyschema::WeightedSmacof(dense, 2, {}, &report);
    benchmark::DoNotOptimize(map.positions.data.data());
  }
  state.counters["iterations"] = report.iterations;
  state.counters["stress"] = report.stress.back();
}

void BM_ClassicalMds(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Layout layout = MakeLayout(n, 1, 2);
  Matrix all(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) all(i, j) = Distance(layout.truth, i, j);
  }
  for (auto _ : state) {
    const bodyschema::MappingResult map = bodyschema::ClassicalMds(all, 2);
    benchmark::DoNotOptimize(map.positions.data.data());
  }
}

BENCHMARK(BM_SparseSmacof)
    ->ArgNames({"sensors", "nearest", "warm"})
    ->Args({256, 8, 0})
    ->Args({1024, 16, 0})
    ->Args({1024, 16, 1})
    ->Args({4096, 16, 0})
    ->Args({4096, 16, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DenseWeightedSmacof)
    ->ArgNames({"sensors", "nearest"})
    ->Args({256, 8})
    ->Args({1024, 16})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClassicalMds)
    ->ArgNames({"sensors"})
    ->Arg(1024)
    ->Arg(4096)
    ->Unit(benchmark::kMillisecond);

}  // namespace
