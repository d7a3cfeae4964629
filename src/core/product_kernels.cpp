// AddScaledRows for each instruction set (product_kernels.hpp). Built alone,
// with -ffp-contract=off: a multiply and an add each round as in the generic
// loop, whatever the width.
#include "core/product_kernels.hpp"

#include <cstring>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define BODYSCHEMA_X86_KERNELS 1
#endif

namespace bodyschema::internal {
namespace {

typedef double Eight __attribute__((vector_size(8 * sizeof(double))));

__attribute__((always_inline)) inline void ScaledRows(double* row, const double* const* y,
                                                      const double* scale, int count,
                                                      size_t length) {
  size_t j = 0;
  // four vectors at a time: each sum's adds wait on one another (in order,
  // for the bits), so four independent ones keep the adder busy
  for (; j + 32 <= length; j += 32) {
    Eight sum[4];
    std::memcpy(sum, row + j, sizeof(sum));
    for (int s = 0; s < count; ++s) {
      Eight v[4];
      std::memcpy(v, y[s] + j, sizeof(v));
      for (int q = 0; q < 4; ++q) sum[q] += scale[s] * v[q];
    }
    std::memcpy(row + j, sum, sizeof(sum));
  }
  for (; j + 8 <= length; j += 8) {
    Eight sum;
    std::memcpy(&sum, row + j, sizeof(sum));
    for (int s = 0; s < count; ++s) {
      Eight v;
      std::memcpy(&v, y[s] + j, sizeof(v));
      sum += scale[s] * v;
    }
    std::memcpy(row + j, &sum, sizeof(sum));
  }
  for (; j < length; ++j) {
    double sum = row[j];
    for (int s = 0; s < count; ++s) sum += scale[s] * y[s][j];
    row[j] = sum;
  }
}

void GenericRows(double* row, const double* const* y, const double* scale, int count,
                 size_t length) {
  ScaledRows(row, y, scale, count, length);
}
#if BODYSCHEMA_X86_KERNELS
__attribute__((target("avx2"))) void Avx2Rows(double* row, const double* const* y,
                                              const double* scale, int count, size_t length) {
  ScaledRows(row, y, scale, count, length);
}
__attribute__((target("avx512f"))) void Avx512Rows(double* row, const double* const* y,
                                                   const double* scale, int count, size_t length) {
  ScaledRows(row, y, scale, count, length);
}
#endif

struct Kernel {
  void (*rows)(double*, const double* const*, const double*, int, size_t);
  const char* name;
};

Kernel Chosen() {
#if BODYSCHEMA_X86_KERNELS
  if (__builtin_cpu_supports("avx512f")) return {&Avx512Rows, "avx512f"};
  if (__builtin_cpu_supports("avx2")) return {&Avx2Rows, "avx2"};
#endif
  return {&GenericRows, "generic"};
}

const Kernel& Best() {
  static const Kernel kernel = Chosen();
  return kernel;
}

}  // namespace

void AddScaledRows(double* row, const double* const* y, const double* scale, int count,
                   size_t length) {
  if (count > 0) Best().rows(row, y, scale, count, length);
}

const char* ScaledRowsKernel() { return Best().name; }

}  // namespace bodyschema::internal
