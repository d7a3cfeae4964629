// The estimator's first stage: the ring of the newest buffer_length()
// samples (and, with ego_turn, the heading at each), and the windows an
// update searches. Internal.
#ifndef BODYSCHEMA_SRC_CORE_SAMPLE_RING_HPP_
#define BODYSCHEMA_SRC_CORE_SAMPLE_RING_HPP_

#include <span>
#include <vector>

#include "bodyschema/estimator_state.hpp"
#include "bodyschema/lag_search.hpp"

namespace bodyschema::internal {

// Stores one sample (num_sensors finite values, checked by the caller) and
// the robot's turn since the previous one (used with ego_turn only).
void PushSample(std::span<const double> values, double turn, EstimatorState* state);

// True when the sample just pushed completes an update: buffer_length()
// samples seen, then every `stride` samples.
bool UpdateDue(const EstimatorState& state);

// The newest w + 2T samples of the ring, oldest first and channel-major,
// each channel conditioned (offset and power-of-two scale: the correlations
// stay, nothing overflows); with ego_turn, the headings of
// the same samples (else `headings` is emptied).
void SearchedWindows(const EstimatorState& state, int window, int max_lag,
                     SensorWindows* windows, std::vector<double>* headings);

// The whole ring, oldest first, channel-major: history[c * L + k].
void UnrollRing(const EstimatorState& state, std::vector<double>* history);
// The same for any ring of `length` samples of `channels` values each,
// sample-major (ring[s * channels + c]), its oldest sample at `head`.
void UnrollRing(const double* ring, int64_t head, int length, int channels,
                std::vector<double>* history);

// Throws (Inconsistent) if the ring's counters disagree, or a value or
// heading is not finite.
void CheckRing(const EstimatorState& state);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_SAMPLE_RING_HPP_
