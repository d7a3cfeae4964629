// When a window's variance counts as zero (see lag_search.hpp). Internal.
#ifndef BODYSCHEMA_SRC_CORE_FLAT_VARIANCE_HPP_
#define BODYSCHEMA_SRC_CORE_FLAT_VARIANCE_HPP_

namespace bodyschema::internal {

inline constexpr double kFlatVarianceRelative = 1e-12;
inline constexpr double kFlatVarianceRounding = 1e-20;

// The variance at or below which a window of a channel is flat, from that
// channel's variance and mean square over the whole buffer.
inline double FlatVarianceThreshold(double buffer_variance, double buffer_mean_square) {
  return kFlatVarianceRelative * buffer_variance + kFlatVarianceRounding * buffer_mean_square;
}

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_FLAT_VARIANCE_HPP_
