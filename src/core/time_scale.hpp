// The robust method's time scale: the window and lag range it searches,
// chosen from the signals' own autocorrelation (docs/method.md, "The robust
// method"). Internal.
#ifndef BODYSCHEMA_SRC_CORE_TIME_SCALE_HPP_
#define BODYSCHEMA_SRC_CORE_TIME_SCALE_HPP_

#include <vector>

namespace bodyschema::internal {

// The robust method refreshes its autocorrelation every this many updates.
inline constexpr int kAutocorrelationEvery = 8;

// Adds to sum[k] the mean over channels of each channel's normalised
// autocorrelation at lag k * step (k = 0 .. sum->size() - 1) over one buffer:
// a_c(lag) = sum_t x_c(t) x_c(t + lag) / (L - lag) / (sum_t x_c(t)^2 / L), x_c
// centred on the buffer's mean. Flat channels add nothing (and do not count).
// samples: channel-major, samples[c * length + t]. Returns false (and adds
// nothing) if every channel is flat.
bool AddAutocorrelation(const double* samples, int num_channels, int length, int step,
                        std::vector<double>* sum);

struct TimeScale {
  int window = 0;       // w used, samples
  int max_lag = 0;      // T used, samples
  double period = 0.0;  // the motion's period, samples; 0 when none was found
};

// From the mean autocorrelation a (a[k] at lag k * step, a[0] = 1) and the
// options' w and T (the starting point):
// - a period P: the first local maximum of a after its first zero crossing
//   that reaches 0.8 a[1] (a[1]: the share of the variance that is not
//   white noise). Then T = round(0.43 P), at most max_lag_limit: below P / 2,
//   so a lag and its image one period away are never both in [-T, T], and the
//   lag of the farthest sensors (P / 2 on a rotating ring) just past the edge.
//   No period: T stays.
// - the noise: q = (1 - a[1]) / a[1], the white noise's variance over the
//   signal's. Above 1, w grows to w sqrt(q) (at most window_limit): the
//   correlation's noise falls as 1 / sqrt(w).
TimeScale ChooseTimeScale(const std::vector<double>& mean_autocorrelation, int step, int window,
                          int max_lag, int window_limit, int max_lag_limit);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_TIME_SCALE_HPP_
