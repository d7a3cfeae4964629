// The FFT lag search (LagSearchBackend::kFft): its kernels and transform
// length, named so that tests can run each kernel the machine supports
// against the others and check the near-tie bound. Internal: users go through
// CreateLagSearch.
#ifndef BODYSCHEMA_SRC_CORE_FFT_LAG_SEARCH_HPP_
#define BODYSCHEMA_SRC_CORE_FFT_LAG_SEARCH_HPP_

#include <memory>

#include "bodyschema/lag_search.hpp"

namespace bodyschema::internal {

// Every kernel runs the same float32 operations in the same order (no fused
// multiply-adds: the file is compiled with -ffp-contract=off), so all give
// the same bits; they differ only in how many lanes one instruction holds.
enum class FftKernel {
  kBest,     // the widest the CPU supports
  kAvx512,
  kAvx2,
  kGeneric,  // the compiler's baseline vectors
};

bool FftKernelSupported(FftKernel kernel);

// N: the smallest power of two >= w + 2T (the buffer), so that the circular
// correlation of a template with the buffer never wraps for slides 0..2T.
int FftLength(int window, int max_lag);

std::unique_ptr<LagSearch> CreateFftLagSearch(int threads, FftKernel kernel);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_FFT_LAG_SEARCH_HPP_
