// How the fast lag-search backends split one search over threads: by lagged
// channel j (thread t takes j = t, t + threads, ...), each writing its own
// entries of the result, so any thread count gives the same bits.
#ifndef BODYSCHEMA_SRC_CORE_CHANNEL_THREADS_HPP_
#define BODYSCHEMA_SRC_CORE_CHANNEL_THREADS_HPP_

#include <algorithm>
#include <exception>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "bodyschema/lag_search.hpp"

namespace bodyschema::internal {

// Multiply-adds below which one thread does the whole search: starting a
// thread would cost more than it saves.
inline constexpr double kWorkPerThread = 4e6;

// The threads a search of `work` multiply-adds over `channels` lagged
// channels uses, at most `requested`.
inline int ThreadsFor(double work, int requested, int channels) {
  return work < kWorkPerThread ? 1 : std::max(1, std::min(requested, channels));
}

// Runs search(thread, first, step) for thread = 0 .. threads - 1, the last
// ones on new threads and thread 0 on the caller's. A thread that cannot
// start (a memory or process limit) is no error: the caller runs its share
// and the rest's after its own, which gives the same bits. An exception of
// any share (std::bad_alloc) reaches the caller once every thread is joined.
template <typename Search>
void SplitOverChannels(int threads, Search search) {
  std::vector<std::thread> pool;
  std::mutex mutex;
  std::exception_ptr failure;
  auto run = [&](int t) {
    try {
      search(t, t, threads);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  int started = 1;
  try {
    for (; started < threads; ++started) pool.emplace_back(run, started);
  } catch (const std::system_error&) {
  }
  run(0);
  for (int t = started; t < threads; ++t) run(t);
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

// Throws std::invalid_argument for a pair with a sensor outside 0 .. n - 1.
inline void CheckPairsInRange(std::span<const SensorPair> pairs, int n) {
  for (const SensorPair& p : pairs) {
    if (p.i < 0 || p.i >= n || p.j < 0 || p.j >= n) {
      throw std::invalid_argument("SearchPairs: pair (" + std::to_string(p.i) + ", " +
                                  std::to_string(p.j) + ") is outside the " + std::to_string(n) +
                                  " sensors");
    }
  }
}

// A list of pairs (LagSearch::SearchPairs) grouped by lagged channel j, as
// the backends split their work: the indices of channel j's pairs are
// order[offsets[j] .. offsets[j + 1]), in list order. Throws
// std::invalid_argument for a sensor outside 0 .. n - 1.
struct PairsByChannel {
  std::vector<int> offsets, order;

  void Build(std::span<const SensorPair> pairs, int n) {
    CheckPairsInRange(pairs, n);
    offsets.assign(static_cast<size_t>(n) + 1, 0);
    for (const SensorPair& p : pairs) ++offsets[p.j + 1];
    for (int j = 0; j < n; ++j) offsets[j + 1] += offsets[j];
    order.resize(pairs.size());
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (size_t k = 0; k < pairs.size(); ++k) order[fill[pairs[k].j]++] = static_cast<int>(k);
  }
  int count(int j) const { return offsets[j + 1] - offsets[j]; }
  const int* of(int j) const { return order.data() + offsets[j]; }
};

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_CHANNEL_THREADS_HPP_
