// How the fast lag-search backends split one search over threads: by lagged
// channel j (thread t takes j = t, t + threads, ...), each writing its own
// entries of the result, so any thread count gives the same bits.
#ifndef BODYSCHEMA_SRC_CORE_CHANNEL_THREADS_HPP_
#define BODYSCHEMA_SRC_CORE_CHANNEL_THREADS_HPP_

#include <algorithm>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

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

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_CHANNEL_THREADS_HPP_
