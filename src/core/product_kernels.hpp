// The running products' inner loop (PendingProducts), one build per
// instruction set: each lane adds its own terms in turn, and the file is
// built without fused multiply-adds, so every width gives the same bits.
#ifndef BODYSCHEMA_SRC_CORE_PRODUCT_KERNELS_HPP_
#define BODYSCHEMA_SRC_CORE_PRODUCT_KERNELS_HPP_

#include <cstddef>

namespace bodyschema::internal {

// row[j] += scale[0] y[0][j], then += scale[1] y[1][j], ... in that order,
// for j in [0, length): the samples' terms of one row of the sums.
void AddScaledRows(double* row, const double* const* y, const double* scale, int count,
                   size_t length);

// The instruction set AddScaledRows runs with ("avx512f", "avx2" or "generic").
const char* ScaledRowsKernel();

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_PRODUCT_KERNELS_HPP_
