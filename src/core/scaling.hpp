// Exact normalisation by powers of two, shared by the error measures, MDS and
// the lag search's window conditioning. Internal.
#ifndef BODYSCHEMA_SRC_CORE_SCALING_HPP_
#define BODYSCHEMA_SRC_CORE_SCALING_HPP_

#include <cmath>

namespace bodyschema::internal {

// The k for which largest x 2^k lies in [0.5, 1); 0 when `largest` is not
// finite and > 0. Scaling by 2^k is exact and commutes with rounding, so a
// computation on normalised data gives the same bits as on the raw data
// whenever that neither overflows nor underflows.
inline int NormalisingShift(double largest) {
  return largest > 0.0 && std::isfinite(largest) ? -std::ilogb(largest) - 1 : 0;
}

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_SCALING_HPP_
