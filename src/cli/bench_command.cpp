// `bodyschema bench`: how long one lag search and one whole update take at a
// given size, on synthetic data with a fixed seed, so a user can choose a
// backend and a thread count for their sensors.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include "bodyschema/candidate_pairs.hpp"
#include "bodyschema/estimator.hpp"
#include "bodyschema/format.hpp"
#include "bodyschema/smacof.hpp"
#include "cli/commands.hpp"
#include "cli/whole_integer.hpp"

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

// The process's peak resident memory so far, MB (0 where it cannot be read).
double PeakMegabytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // KB on Linux
}

void PrintRow(const std::string& stage, const Timing& t) {
  char line[160];
  std::snprintf(line, sizeof line, "%-30s  %-11s  %-11s  %d\n", stage.c_str(),
                Seconds(t.best).c_str(), Seconds(t.median).c_str(), t.runs);
  std::cout << line;
}

// --pairs (unset: auto): 0 for all, else K (auto: EstimatorOptions'
// kAutoNearestPartners from kNearestPairsFromSensors sensors on).
int NearestOf(const std::vector<std::string>& pairs, int n) {
  std::string shown;
  for (const std::string& p : pairs) shown += (shown.empty() ? "" : " ") + p;
  const int k = ParsePairsFlag(pairs).value_or(kAutoNearestPairs);
  if (k == kAutoNearestPairs) return n >= kNearestPairsFromSensors ? kAutoNearestPartners : 0;
  if (k >= n) {
    throw UsageError("option --pairs " + shown + ": K must be 1 to " + std::to_string(n - 1) +
                     " (below the " + std::to_string(n) + " sensors)");
  }
  return k;
}

// The searched windows of rows first .. first + w + 2T - 1 (row-major rows of n).
SensorWindows WindowsAt(const std::vector<double>& rows, int n, const EstimatorOptions& options,
                        int first) {
  SensorWindows windows;
  windows.num_sensors = n;
  windows.window = options.window;
  windows.max_lag = options.max_lag;
  const int length = windows.length();
  windows.samples.resize(static_cast<size_t>(n) * length);
  for (int k = 0; k < length; ++k) {
    for (int c = 0; c < n; ++c) {
      windows.samples[static_cast<size_t>(c) * length + k] = rows[(first + k) * n + c];
    }
  }
  return windows;
}

// One search's lags as dissimilarities: |dT| of the two orders averaged,
// weighted by how many were measured.
SparseDissimilarities PairDissimilarities(const std::vector<SensorPair>& unordered,
                                          const PairLagResult& lags, int n) {
  SparseDissimilarities d;
  d.num_sensors = n;
  for (size_t k = 0; k < unordered.size(); ++k) {
    const int valid = lags.valid[2 * k] + lags.valid[2 * k + 1];
    if (valid == 0) continue;
    const double sum = (lags.valid[2 * k] ? std::abs(lags.tdoa[2 * k]) : 0) +
                       (lags.valid[2 * k + 1] ? std::abs(lags.tdoa[2 * k + 1]) : 0);
    d.pairs.push_back({unordered[k].i, unordered[k].j, sum / valid, static_cast<double>(valid)});
  }
  return d;
}

// The lag search on candidate pairs and the sparse maps of its lags.
int RunPairBench(const BenchArgs& args, const EstimatorOptions& options,
                 const SensorWindows& windows, const SensorWindows& next_windows, int nearest) {
  const int n = windows.num_sensors;
  CandidatePairOptions candidates;
  candidates.nearest = nearest;
  std::vector<SensorPair> unordered;
  const Timing choosing =
      Time(args.seconds / 2, [&] { unordered = CandidatePairs(windows, candidates); });
  const std::vector<SensorPair> pairs = BothOrders(unordered);
  const auto search = CreateLagSearch(options.backend, options.threads, n);
  PairLagResult lags;
  const Timing lag = Time(args.seconds, [&] { search->SearchPairs(windows, pairs, &lags); });
  // one map of the lags of that search from its own start, and one of the
  // next update's (stride samples on) from that map, as an online update maps
  const SparseDissimilarities d = PairDissimilarities(unordered, lags, n);
  SmacofReport report, warm_report;
  MappingResult map;
  const Timing mapping = Time(args.seconds / 2, [&] {
    map = SparseWeightedSmacof(d, options.dim, {}, &report);
    if (map.status == MappingStatus::kFailed) throw std::runtime_error("bench: " + map.message);
  });
  search->SearchPairs(next_windows, pairs, &lags);
  const SparseDissimilarities next = PairDissimilarities(unordered, lags, n);
  SparseSmacofOptions from_previous;
  from_previous.start = &map.positions;
  const Timing warm_mapping = Time(args.seconds / 2, [&] {
    const MappingResult warm = SparseWeightedSmacof(next, options.dim, from_previous, &warm_report);
    if (warm.status == MappingStatus::kFailed) throw std::runtime_error("bench: " + warm.message);
  });
  const double all_pairs = static_cast<double>(n) * (n - 1);
  std::cout << "bench: " << n << " sensors, window " << options.window << ", max-lag "
            << options.max_lag << ", backend " << LagSearchBackendName(search->backend())
            << (options.backend == LagSearchBackend::kAuto ? " (auto)" : "") << ", "
            << options.threads << " threads\n"
            << "pairs: nearest " << nearest << " and " << candidates.far
            << " far per sensor: " << pairs.size() << " ordered pairs, "
            << FormatNumber(100.0 * pairs.size() / all_pairs, 3) << "% of all\n"
            << "stage                           best (s)     median (s)   runs\n";
  PrintRow("candidate pairs (zero-lag r)", choosing);
  PrintRow("lag search (SEM), pairs", lag);
  PrintRow("mapping (sparse SMACOF)", mapping);
  PrintRow("mapping, from the last map", warm_mapping);
  std::cout << "(the maps: " << report.iterations << " SMACOF iterations from its own start, "
            << warm_report.iterations << " from the map of the update before, stress "
            << FormatNumber(report.stress.back(), 3) << " and "
            << FormatNumber(warm_report.stress.back(), 3) << ")\n";
  const double peak = PeakMegabytes();
  std::cout << "(the estimator keeps n x n statistics: estimate takes no --pairs yet, so there is "
               "no update row)\n"
            << "peak memory: " << FormatNumber(peak, 4) << " MB\n"
            << "bench: sensors " << n << " window " << options.window << " max_lag "
            << options.max_lag << " backend " << LagSearchBackendName(search->backend())
            << " threads " << options.threads << " pairs " << pairs.size() << " lag_search_best "
            << Seconds(lag.best) << " mapping_best " << Seconds(mapping.best) << " peak_mb "
            << FormatNumber(peak, 4) << "\n";
  return 0;
}

}  // namespace

int RunBench(const BenchArgs& args) {
  if (args.sensors < 2 || args.sensors > 100000) {
    throw UsageError("option --sensors " + std::to_string(args.sensors) + ": must be 2..100000");
  }
  if (!(args.seconds > 0.0 && args.seconds <= 3600.0)) {
    throw UsageError("option --seconds " + FormatNumber(args.seconds) + ": must be in (0, 3600]");
  }
  // --pairs is the bench's own choice of path (NearestOf): the estimator
  // timed on the all-pairs path searches every pair
  EstimatorFlags flags = args.flags;
  flags.pairs = {"all"};
  const EstimatorOptions options = ResolveEstimatorOptions(flags);
  CheckFollowChanges(args.flags, options);
  if (auto error = options.ProblemFor(args.sensors)) {
    throw UsageError("option --sensors " + std::to_string(args.sensors) + ": " + error->what());
  }
  const int n = args.sensors, L = options.buffer_length();
  const std::vector<double> rows = SyntheticRows(n, L + 64 * options.stride);

  // one lag search on the options' w and T (the robust method's own may differ)
  const SensorWindows windows = WindowsAt(rows, n, options, 0);
  const int nearest = NearestOf(args.flags.pairs, n);
  if (nearest > 0) {
    return RunPairBench(args, options, windows, WindowsAt(rows, n, options, options.stride),
                        nearest);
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
            << "stage                           best (s)     median (s)   runs\n";
  PrintRow("lag search (SEM)", lag);
  PrintRow("mapping (" + MapperKindName(options.mapper) + ")", mapping);
  PrintRow("update (stride + mapping)", update);
  const double peak = PeakMegabytes();
  std::cout << "(SEM: the paper's Similarity Extraction Module, eqs. 1-6: the lag search)\n"
            << "pairs: all, " << static_cast<int64_t>(n) * (n - 1) << " ordered pairs\n"
            << "peak memory: " << FormatNumber(peak, 4) << " MB\n";
  std::cout << "bench: sensors " << n << " window " << options.window << " max_lag "
            << options.max_lag << " backend " << LagSearchBackendName(search->backend())
            << " threads " << options.threads << " lag_search_best " << Seconds(lag.best)
            << " update_best " << Seconds(update.best) << " pairs "
            << static_cast<int64_t>(n) * (n - 1) << " peak_mb " << FormatNumber(peak, 4) << "\n";
  return 0;
}

}  // namespace bodyschema::cli
