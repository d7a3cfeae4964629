// The robust method's period detector on a copy of the samples
// (motion_time_scale.hpp).
#include "bodyschema/motion_time_scale.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bodyschema/estimator_options.hpp"
#include "core/sample_ring.hpp"
#include "core/time_scale.hpp"

namespace bodyschema {

MotionTimeScale::MotionTimeScale(int num_sensors, int window, int max_lag) {
  if (num_sensors < 1 || window < 1 || max_lag < 1) {
    throw std::invalid_argument("MotionTimeScale: sensors, window and max-lag must be >= 1");
  }
  const int watched = std::min(num_sensors, kMostChannels);
  for (int c = 0; c < watched; ++c) {
    channels_.push_back(static_cast<int>(static_cast<int64_t>(c) * num_sensors / watched));
  }
  window_ = window;
  // the robust method's buffer and autocorrelation lags for these w and T
  EstimatorOptions robust;
  robust.method = EstimatorMethod::kRobust;
  robust.window = window;
  robust.max_lag = max_lag;
  length_ = robust.buffer_length();
  step_ = AutocorrelationStep(robust);
  lags_ = AutocorrelationLags(robust);
  ring_.assign(static_cast<size_t>(length_) * watched, 0.0);
  sums_.assign(static_cast<size_t>(watched) * lags_, 0.0);
}

void MotionTimeScale::AddSample(std::span<const double> values) {
  const size_t watched = channels_.size();
  double* row = ring_.data() + static_cast<size_t>(seen_ % length_) * watched;
  for (size_t c = 0; c < watched; ++c) row[c] = values[channels_[c]];
  ++seen_;
  if (seen_ >= length_ && (seen_ - length_) % std::max(1, length_ / 2) == 0) Refresh();
}

void MotionTimeScale::Refresh() {
  const int watched = static_cast<int>(channels_.size());
  // the oldest sample is the next one to be overwritten
  internal::UnrollRing(ring_.data(), seen_ % length_, length_, watched, &history_);
  internal::AddAutocorrelation(history_.data(), watched, length_, step_, &sums_);
  // the period only: no limit on the lag it implies
  constexpr int kNoLimit = std::numeric_limits<int>::max() / 4;
  period_ = internal::ChooseTimeScale(sums_, watched, step_, window_, 1, kNoLimit, kNoLimit).period;
}

int MotionTimeScale::lag_range() const { return static_cast<int>(std::lround(0.43 * period_)); }

}  // namespace bodyschema
