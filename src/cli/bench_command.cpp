// `bodyschema bench`: how long one lag search and one whole update take at a
// given size, on synthetic data with a fixed seed, so a user can choose a
// backend and a thread count for their sensors.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <vector>

#include "bodyschema/estimator.hpp"
#include "bodyschema/format.hpp"
#include "cli/commands.hpp"

namespace bodyschema::cli {
namespace {

using Clock = std::chrono::steady_clock;

// Smooth random signals sweeping across random sensor positions: every pair
// has a real lag, as in a recording (fixed seed: the same data every run).
std::vector<double> SyntheticRows(int n, int rows) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), period(40.0, 400.0);
  std::vector<double> x(n), y(n), omega(8), phase(8);
  for (int i = 0; i < n; ++i) x[i] = unit(rng), y[i] = unit(rng);
  for (int k = 0; k < 8; ++k) omega[k] = 2 * M_PI / period(rng), phase[k] = M_PI * unit(rng);
  std::vector<double> out(static_cast<size_t>(n) * rows);
  for (int t = 0; t < rows; ++t) {
    const double angle = 2 * M_PI * t / 2000.0;
    for (int i = 0; i < n; ++i) {
      const double delay = 30.0 * (x[i] * std::cos(angle) + y[i] * std::sin(angle));
      double v = 0.0;
      for (int k = 0; k < 8; ++k) v += std::sin(omega[k] * (t - delay) + phase[k]);
      out[static_cast<size_t>(t) * n + i] = v;
    }
  }
  return out;
}

struct Timing {
  double best = 0.0, median = 0.0;
  int runs = 0;
};

// Runs `work` for about `seconds` (at least 3 times); the best and the median.
template <typename F>
Timing Time(double seconds, F work) {
  std::vector<double> times;
  const auto start = Clock::now();
  while (times.size() < 3 ||
         std::chrono::duration<double>(Clock::now() - start).count() < seconds) {
    const auto before = Clock::now();
    work();
    times.push_back(std::chrono::duration<double>(Clock::now() - before).count());
  }
  std::sort(times.begin(), times.end());
  return {times.front(), times[times.size() / 2], static_cast<int>(times.size())};
}

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", s);
  return text;
}

}  // namespace

int RunBench(const BenchArgs& args) {
  if (args.sensors < 2 || args.sensors > 100000) {
    throw UsageError("option --sensors " + std::to_string(args.sensors) + ": must be 2..100000");
  }
  if (!(args.seconds > 0.0 && args.seconds <= 3600.0)) {
    throw UsageError("option --seconds " + FormatNumber(args.seconds) + ": must be in (0, 3600]");
  }
  const EstimatorOptions options = ResolveEstimatorOptions(args.flags);
  CheckFollowChanges(args.flags, options);
  if (auto error = options.ProblemFor(args.sensors)) {
    throw UsageError("option --sensors " + std::to_string(args.sensors) + ": " + error->what());
  }
  const int n = args.sensors, L = options.buffer_length();
  const std::vector<double> rows = SyntheticRows(n, L + 64 * options.stride);

  // one lag search on the options' w and T (the robust method's own may differ)
  SensorWindows windows;
  windows.num_sensors = n;
  windows.window = options.window;
  windows.max_lag = options.max_lag;
  const int length = windows.length();
  windows.samples.resize(static_cast<size_t>(n) * length);
  for (int k = 0; k < length; ++k) {
    for (int c = 0; c < n; ++c) windows.samples[static_cast<size_t>(c) * length + k] = rows[k * n + c];
  }
  const auto search = CreateLagSearch(options.backend, options.threads, n);
  LagSearchResult result;
  const Timing lag = Time(args.seconds, [&] { search->Search(windows, &result); });

  // one whole update: `stride` samples in (the lag search and eq. 7), then the mapping
  TdoaEstimator estimator(n, options);
  estimator.AddBlock(std::span(rows).first(static_cast<size_t>(L) * n));
  size_t next = static_cast<size_t>(L) * n;
  const size_t stride_values = static_cast<size_t>(options.stride) * n;
  const Timing mapping = Time(args.seconds / 2, [&] { estimator.TakeSnapshot(); });
  const Timing update = Time(args.seconds, [&] {
    if (next + stride_values > rows.size()) next = static_cast<size_t>(L) * n;  // loop the data
    estimator.AddBlock(std::span(rows).subspan(next, stride_values));
    next += stride_values;
    estimator.TakeSnapshot();
  });

  std::cout << "bench: " << n << " sensors, window " << options.window << ", max-lag "
            << options.max_lag << ", stride " << options.stride << ", backend "
            << LagSearchBackendName(search->backend())
            << (options.backend == LagSearchBackend::kAuto ? " (auto)" : "") << ", "
            << options.threads << " threads\n"
            << "stage                       best (s)     median (s)   runs\n";
  auto row = [](const char* stage, const Timing& t) {
    char line[128];
    std::snprintf(line, sizeof line, "%-26s  %-11s  %-11s  %d\n", stage, Seconds(t.best).c_str(),
                  Seconds(t.median).c_str(), t.runs);
    std::cout << line;
  };
  row("lag search (SEM)", lag);
  const std::string mapping_stage = "mapping (" + MapperKindName(options.mapper) + ")";
  row(mapping_stage.c_str(), mapping);
  row("update (stride + mapping)", update);
  std::cout << "(SEM: the paper's Similarity Extraction Module, eqs. 1-6: the lag search)\n";
  std::cout << "bench: sensors " << n << " window " << options.window << " max_lag "
            << options.max_lag << " backend " << LagSearchBackendName(search->backend())
            << " threads " << options.threads << " lag_search_best " << Seconds(lag.best)
            << " update_best " << Seconds(update.best) << "\n";
  return 0;
}

}  // namespace bodyschema::cli
