// The float32 lag search (LagSearchBackend::kFloat32): its kernels, named so
// that tests can run each one the machine supports against the others.
// Internal: users go through CreateLagSearch.
#ifndef BODYSCHEMA_SRC_CORE_FLOAT32_LAG_SEARCH_HPP_
#define BODYSCHEMA_SRC_CORE_FLOAT32_LAG_SEARCH_HPP_

#include <memory>

#include "bodyschema/lag_search.hpp"

namespace bodyschema::internal {

// Every kernel computes each lag's sum with one fused multiply-add per
// sample, in sample order, so all give the same bits.
enum class Float32Kernel {
  kBest,     // the fastest the CPU supports
  kAvx512,   // 8 templates x 32 lags in registers
  kAvx2,     // 8 templates x 8 lags (AVX2 + FMA)
  kGeneric,  // 8 templates x 8 lags, std::fma
};

bool Float32KernelSupported(Float32Kernel kernel);

std::unique_ptr<LagSearch> CreateFloat32LagSearch(int threads, Float32Kernel kernel);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_FLOAT32_LAG_SEARCH_HPP_
