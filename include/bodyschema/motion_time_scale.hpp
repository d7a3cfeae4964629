// The motion's own time scale, beside an estimator that keeps its options'
// (the paper's method): the robust method's period detector run on a copy of
// the samples, so a lag range that does not fit the motion can be named
// (docs/method.md, "The robust method", 1; docs/cli.md, "Diagnostics").
#ifndef BODYSCHEMA_MOTION_TIME_SCALE_HPP_
#define BODYSCHEMA_MOTION_TIME_SCALE_HPP_

#include <cstdint>
#include <span>
#include <vector>

namespace bodyschema {

class MotionTimeScale {
 public:
  // The most channels it watches (evenly spaced over the sensors): a
  // motion's period is shared by the sensors, and a skin's thousands of
  // taxels would cost thousands of autocorrelations.
  static constexpr int kMostChannels = 64;

  // For `num_sensors` sensors and an estimator's window w and lag range T
  // (samples): the robust method's buffer (3w + 6T samples) and its
  // autocorrelation's lags (EstimatorOptions), refreshed every half buffer.
  // std::invalid_argument for num_sensors < 1, w < 1 or T < 1.
  MotionTimeScale(int num_sensors, int window, int max_lag);

  // One sample: num_sensors values (finite).
  void AddSample(std::span<const double> values);

  // The motion's period, samples: half of the watched channels or more
  // within 10% of their median period; 0 while none is found.
  double period() const { return period_; }
  // The lag range the robust method would search for that period,
  // round(0.43 period) samples; 0 while none is found.
  int lag_range() const;

 private:
  void Refresh();

  std::vector<int> channels_;
  int window_, length_, step_, lags_;
  int64_t seen_ = 0;
  std::vector<double> ring_;     // length_ x channels, sample-major
  std::vector<double> sums_;     // channels x lags_ autocorrelation sums
  std::vector<double> history_;  // the ring unrolled, channel-major
  double period_ = 0.0;
};

}  // namespace bodyschema

#endif  // BODYSCHEMA_MOTION_TIME_SCALE_HPP_
