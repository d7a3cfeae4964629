// The ring of samples and the windows an update searches.
#include "core/sample_ring.hpp"

#include <algorithm>
#include <cmath>

#include "core/pair_statistics.hpp"
#include "core/scaling.hpp"

namespace bodyschema::internal {
namespace {

// Brings one channel's buffer to a size where its statistics can neither
// overflow nor underflow, without changing any correlation.
// Pearson's correlation is invariant to an offset and a positive scale, so:
// - a channel whose spread is tiny against its magnitude (a signal riding on
//   a large offset) has its first value subtracted, exactly (Sterbenz: the
//   values are within a factor 2 of it), or rounding would call it flat;
// - then it is scaled by the power of two that brings its largest |value|
//   into [0.5, 1), which is exact and commutes with rounding, so buffers of
//   ordinary size give the same bits as unscaled ones.
void ConditionChannel(double* x, int count) {
  double lo = x[0], hi = x[0], largest = 0.0;
  for (int k = 0; k < count; ++k) {
    lo = std::min(lo, x[k]);
    hi = std::max(hi, x[k]);
    largest = std::max(largest, std::abs(x[k]));
  }
  if (!(largest > 0.0)) return;
  if (hi - lo <= std::ldexp(largest, -20)) {
    const double offset = x[0];
    largest = 0.0;
    for (int k = 0; k < count; ++k) {
      x[k] -= offset;
      largest = std::max(largest, std::abs(x[k]));
    }
    if (!(largest > 0.0)) return;
  }
  const int shift = NormalisingShift(largest);
  if (shift == 0) return;
  if (std::abs(shift) < 1000) {
    const double scale = std::ldexp(1.0, shift);
    for (int k = 0; k < count; ++k) x[k] *= scale;
  } else {  // 2^shift itself is not representable
    for (int k = 0; k < count; ++k) x[k] = std::ldexp(x[k], shift);
  }
}

}  // namespace

void PushSample(std::span<const double> values, double turn, EstimatorState* state) {
  const int n = state->num_sensors;
  const int L = state->options.buffer_length();
  std::copy(values.begin(), values.end(),
            state->ring.begin() + static_cast<ptrdiff_t>(state->ring_head) * n);
  if (state->options.ego_turn) {
    state->heading += turn;
    state->heading_ring[state->ring_head] = state->heading;
  }
  state->ring_head = (state->ring_head + 1) % L;
  ++state->samples_seen;
}

bool UpdateDue(const EstimatorState& state) {
  const int L = state.options.buffer_length();
  return state.samples_seen >= L && (state.samples_seen - L) % state.options.stride == 0;
}

void SearchedWindows(const EstimatorState& state, int window, int max_lag,
                     SensorWindows* windows, std::vector<double>* headings) {
  // for the paper's method the whole ring, from the slot about to be overwritten
  const int n = state.num_sensors;
  const int L = state.options.buffer_length();
  const int length = window + 2 * max_lag, skip = L - length;
  windows->num_sensors = n;
  windows->window = window;
  windows->max_lag = max_lag;
  windows->samples.resize(static_cast<size_t>(n) * length);
  for (int k = 0; k < length; ++k) {
    const double* row =
        state.ring.data() + static_cast<size_t>((state.ring_head + skip + k) % L) * n;
    for (int c = 0; c < n; ++c) windows->samples[static_cast<size_t>(c) * length + k] = row[c];
  }
  for (int c = 0; c < n; ++c) {
    ConditionChannel(windows->samples.data() + static_cast<size_t>(c) * length, length);
  }
  headings->clear();
  if (!state.options.ego_turn) return;
  headings->resize(static_cast<size_t>(length));
  for (int k = 0; k < length; ++k) {
    (*headings)[k] = state.heading_ring[static_cast<size_t>((state.ring_head + skip + k) % L)];
  }
}

void UnrollRing(const EstimatorState& state, std::vector<double>* history) {
  UnrollRing(state.ring.data(), state.ring_head, state.options.buffer_length(), state.num_sensors,
             history);
}

void UnrollRing(const double* ring, int64_t head, int length, int channels,
                std::vector<double>* history) {
  history->resize(static_cast<size_t>(channels) * length);
  for (int k = 0; k < length; ++k) {
    const double* row = ring + static_cast<size_t>((head + k) % length) * channels;
    for (int c = 0; c < channels; ++c) (*history)[static_cast<size_t>(c) * length + k] = row[c];
  }
}

void CheckRing(const EstimatorState& s) {
  const int L = s.options.buffer_length();
  if (s.samples_seen < 0) Inconsistent("samples_seen is negative");
  // 2^62 samples is 146,000 years at 1 MHz; beyond it the counts could overflow
  if (s.samples_seen > (int64_t{1} << 62)) Inconsistent("samples_seen is beyond 2^62");
  if (s.ring_head != s.samples_seen % L) Inconsistent("ring_head disagrees with samples_seen");
  const int64_t expected_updates =
      s.samples_seen >= L ? (s.samples_seen - L) / s.options.stride + 1 : 0;
  if (s.updates != expected_updates) Inconsistent("updates disagrees with samples_seen");
  auto finite = [](double v) { return std::isfinite(v); };
  if (!std::all_of(s.ring.begin(), s.ring.end(), finite)) {
    Inconsistent("ring holds a value that is not finite");
  }
  if (!s.options.ego_turn && s.heading != 0.0) Inconsistent("heading_ring has the wrong size");
  if (!std::isfinite(s.heading) || !std::all_of(s.heading_ring.begin(), s.heading_ring.end(), finite)) {
    Inconsistent("a heading is not finite");
  }
}


}  // namespace bodyschema::internal
