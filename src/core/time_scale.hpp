// The robust method's time scale: the window and lag range it searches,
// chosen from the signals' own autocorrelation (docs/method.md, "The robust
// method"). Internal.
#ifndef BODYSCHEMA_SRC_CORE_TIME_SCALE_HPP_
#define BODYSCHEMA_SRC_CORE_TIME_SCALE_HPP_

#include <vector>

#include "bodyschema/estimator_state.hpp"

namespace bodyschema::internal {

// The robust method refreshes its autocorrelation every this many updates.
inline constexpr int kAutocorrelationEvery = 8;

// Adds to sums[c * lags + k] each channel c's normalised autocorrelation at
// lag k * step (k = 0 .. lags - 1, lags = sums->size() / num_channels) over
// one buffer: a_c(lag) = sum_t x_c(t) x_c(t + lag) / (L - lag) /
// (sum_t x_c(t)^2 / L), x_c centred on the buffer's mean. A flat channel adds
// nothing, so sums[c * lags] counts the buffers that channel was not flat in.
// samples: channel-major, samples[c * length + t]. Returns false (and adds
// nothing) if every channel is flat.
bool AddAutocorrelation(const double* samples, int num_channels, int length, int step,
                        std::vector<double>* sums);

struct TimeScale {
  int window = 0;       // w used, samples
  int max_lag = 0;      // T used, samples
  double period = 0.0;  // the motion's period, samples; 0 when none was found
};

// One channel's period from its mean normalised autocorrelation a (a[k] at
// lag k * step, a[0] = 1): the first local maximum of a after its first zero
// crossing that reaches 0.8 a[1] (a[1]: the share of the variance that is not
// white noise), in samples; 0 when there is none, or when a[1] <= 0.1 (white
// noise 9 times the signal's variance or more: its bumps are noise).
double ChannelPeriod(const double* a, int lags, int step);

// From the channels' autocorrelation sums (as AddAutocorrelation adds them,
// num_channels x lags) and the options' w and T (the starting point):
// - a period P: the median of the channels' periods (ChannelPeriod; the
//   lower one of an even count; a channel with none counts as longer than
//   any), kept only if half of the channels or more are within 10% of it.
//   Then T = round(0.43 P), at most max_lag_limit. No period: T stays.
// - the noise: q = (1 - a1) / a1, a1 the channels' mean a[1]. Above 1, w
//   grows to w sqrt(q) (at most window_limit).
// Why the median, 0.43 and sqrt(q): docs/method.md, "The robust method", 1.
// Channels never measured (flat in every buffer) are left out.
TimeScale ChooseTimeScale(const std::vector<double>& sums, int num_channels, int step,
                          int window, int max_lag, int window_limit, int max_lag_limit);

// The estimator's time-scale stage: the w and T each update searches (the
// options' for the paper's method) and the period found.
class TimeScaleTracker {
 public:
  // Chosen from a state's autocorrelation sums (a resumed state's too).
  explicit TimeScaleTracker(const EstimatorState& state) { Choose(state); }
  // Before each update: the robust method adds the ring's autocorrelation
  // every kAutocorrelationEvery updates, and chooses again.
  void BeforeUpdate(EstimatorState* state);
  const TimeScale& scale() const { return scale_; }

 private:
  void Choose(const EstimatorState& state);
  TimeScale scale_;
  std::vector<double> history_;  // the unrolled ring, channel-major
};

// Throws (Inconsistent) if the autocorrelation sums or their count are out
// of what AddAutocorrelation can produce.
void CheckAutocorrelation(const EstimatorState& state);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_TIME_SCALE_HPP_
