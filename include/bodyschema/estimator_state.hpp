// The estimator's whole state as plain data, and its layout: the groups of
// arrays each stage keeps, described once and walked by the estimator (to
// size and check a state) and by the state file (to save and load one).
#ifndef BODYSCHEMA_ESTIMATOR_STATE_HPP_
#define BODYSCHEMA_ESTIMATOR_STATE_HPP_

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "bodyschema/estimator_options.hpp"

namespace bodyschema {

// The estimator's whole state, as plain data: copy it, store it, and resume
// with TdoaEstimator(state). Matrices are n x n row-major.
struct EstimatorState {
  EstimatorOptions options;
  int num_sensors = 0;
  // ring buffer of the newest buffer_length() samples, sample-major:
  // ring[slot * num_sensors + sensor]; `ring_head` is the slot written next
  // (= samples_seen mod buffer_length()).
  std::vector<double> ring;
  int ring_head = 0;
  int64_t samples_seen = 0;
  int64_t updates = 0;
  // eq. (7) with F_hat(0) = 0, applied to |dT_ij| and to R_ij, per ordered
  // pair, and only on updates where the pair had a measurement (the paper's
  // method's; empty for the others). And the updates in which the pair was
  // measured (the methods of lags'; empty for the similarity method's).
  std::vector<double> tdoa_average;
  std::vector<double> correlation_average;
  std::vector<int64_t> valid_count;

  // The robust method's (empty for the paper's). Per ordered pair: the
  // clipped running mean of |dT| over the measured updates (samples), the
  // running mean absolute deviation about it (samples), the running mean of
  // the peak correlation, and the updates whose peak sat on the range's edge
  // or was too weak (tdoa_average and correlation_average are empty). And,
  // per sensor, the sum of the buffers' normalised autocorrelations at lags
  // 0, s, 2s, ... (s = AutocorrelationStep(options); num_sensors x
  // AutocorrelationLags(options), sensor-major; a buffer a sensor was flat in
  // adds nothing, so lag 0 counts the others), refreshed every 8 updates,
  // with the refreshes' count: they choose the window and the lag range.
  std::vector<double> lag_location;
  std::vector<double> lag_spread;
  std::vector<double> correlation_mean;
  std::vector<int64_t> edge_count;
  std::vector<int64_t> weak_count;
  std::vector<double> autocorrelation;
  int64_t autocorrelation_count = 0;
  // The robust method's innovation test (empty for the paper's), per ordered
  // pair: a fast clipped mean of the recent |dT| (samples, or angles), the
  // measured updates the location has averaged since it last (re)started
  // (= valid_count unless a change restarted it), the restarts, and the
  // evidence of a change: +1 on each measured update in which the test found
  // one, -1 on the others, within 0 .. 32.
  std::vector<double> recent_lag;
  std::vector<int64_t> lag_age;
  std::vector<int64_t> restart_count;
  std::vector<int64_t> change_evidence;
  // The methods of lags (empty for the similarity method, which searches
  // none), for body parts (body_parts.hpp), per ordered pair: the
  // updates in which the pair was measured (any peak, edge or weak ones
  // too), the running mean of its |dT| over them (the mean of the first
  // 1 / lambda, then eq. (7)'s rate) and the running mean absolute deviation
  // about it (samples): pairs on one rigid part keep a steady lag.
  std::vector<int64_t> part_count;
  std::vector<double> part_lag_mean;
  std::vector<double> part_lag_spread;
  // Every method, since state version 9, for what body parts split on
  // (TdoaEstimator::PartSpread()), per ordered pair: the updates in which
  // neither sensor's span of the lag search (w + 2T samples) was flat, and
  // over them the running mean of the span's Pearson correlation and its
  // mean absolute deviation, at the rate above: pairs on one rigid part keep
  // a steady correlation whatever the part's speed; across parts it changes
  // with their relative pose.
  std::vector<int64_t> part_similarity_count;
  std::vector<double> part_similarity_mean;
  std::vector<double> part_similarity_spread;
  // Every method, since state version 10, with at most kPartSignalSensors
  // sensors (body_parts.hpp; else empty and 0), for the parts' cuts: running
  // sums over every sample of each raw reading less a shift (its first
  // reading) that keeps them free of cancellation, per sensor the shift and
  // the sum, per pair (i <= j, n x n row-major, 0 below the diagonal) the
  // sum of the products; and the samples they hold (= samples_seen, fewer in
  // a state resumed from an older file: from its next sample).
  std::vector<double> part_signal_shift;
  std::vector<double> part_signal_sum;
  std::vector<double> part_signal_products;
  int64_t part_signal_count = 0;
  // With options.ego_turn (else empty and 0): the robot's heading (radians,
  // the sum of the turns given) at each slot of the ring, and now.
  std::vector<double> heading_ring;
  double heading = 0.0;
  // The similarity method's running sums (empty and 0 for the others), over
  // every sample from the smoothing-th on, of y = each signal averaged over
  // its newest `smoothing` samples, less a shift (its first y) that keeps
  // the sums free of cancellation: per sensor the shift and the sum of
  // y - shift; per pair (i <= j, n x n row-major, 0 below the diagonal) the
  // sum of (y_i - shift_i)(y_j - shift_j); and how many samples they hold
  // (= max(0, samples_seen - smoothing + 1)).
  std::vector<double> similarity_shift;
  std::vector<double> similarity_sum;
  std::vector<double> similarity_products;
  int64_t similarity_count = 0;
  // The similarity method's event-like channels (docs/method.md, "Event-like
  // channels"; empty and 0 for the other methods). Whenever samples_seen is a
  // multiple of buffer_length(), each sensor's ring is a block: its median
  // reading and median |step| between samples take the slot rest_blocks mod
  // 64 of the newest 64 blocks' (sensor-major, 64 per sensor), and the
  // medians of those kept give its rest level and rest step (reading units;
  // derived, not kept; 0 for a binary taxel at rest; Gaussian noise of sigma
  // has a median |step| of 0.954 sigma; a median of m values is the
  // (m/2+1)-th smallest); then the block's readings within 5 noise sigmas of
  // that level, at rest, give
  // the slot's count and the sums of their offsets from similarity_shift and
  // of the offsets' squares; the others, active, the sum of their |reading -
  // rest level|.
  // Per sample from the activity_window-th on (those before the first block
  // once it is measured, with its band): the running sums of each sensor's
  // activity a = the share of its newest `activity_window` readings beyond
  // that band (per sensor the sum of a; per pair, i <= j, n x n row-major,
  // the sum of a_i a_j); activity_count the samples they hold (=
  // samples_seen - activity_window + 1 from the first block on) and
  // rest_blocks the blocks measured (both 0 until the first block; in a state
  // resumed from a file of version 5 they start at its next block and hold
  // fewer samples).
  std::vector<double> activity_sum;
  std::vector<double> block_level;
  std::vector<double> block_step;
  std::vector<int64_t> block_rest_count;
  std::vector<double> block_rest_sum;
  std::vector<double> block_rest_square;
  std::vector<double> block_active_deviation;
  std::vector<double> activity_products;
  int64_t activity_count = 0;
  int64_t rest_blocks = 0;
  // With candidate pairs (options.nearest_pairs = K >= 1; else empty and 0):
  // the unordered pairs i < j the lag search measures, sorted, in the first
  // candidate_count slots of n (K + 2) (the rest -1), chosen at the first
  // update and again every kCandidateRefreshUpdates (none before the first).
  std::vector<int64_t> candidate_first;
  std::vector<int64_t> candidate_second;
  int64_t candidate_count = 0;
};

// One array of a state: a name for messages, the member that holds it
// (exactly one of `reals` and `counts` is set), and whether a state keeps it
// (null: wherever its group runs; else a state whose method never writes it
// holds it empty, since state file version 11).
struct StateArray {
  const char* name;
  std::vector<double> EstimatorState::*reals = nullptr;
  std::vector<int64_t> EstimatorState::*counts = nullptr;
  bool (*kept)(const EstimatorState& state) = nullptr;
};

// A number saved after a group's arrays.
struct StateScalar {
  const char* name;
  double EstimatorState::*real = nullptr;
  int64_t EstimatorState::*count = nullptr;
};

// Arrays of one length, a stage's state (saved as the length, then each
// array in turn, then the scalars). `length` is what a state of these
// options and sensors holds (0 where the stage does not run); `version` the
// state-file version that added the group (a file of an older version
// holds none of it: its arrays stay empty).
struct StateGroup {
  const char* name;  // "the robust method's statistics"
  std::span<const StateArray> arrays;
  std::span<const StateScalar> scalars;
  size_t (*length)(const EstimatorState& state);
  uint32_t version;
};

// The groups, in the order a state file holds them.
std::span<const StateGroup> StateGroups();

// The length `array` of `group` has in `state`: the group's, or 0 where the
// state does not keep it.
size_t ArrayLength(const StateGroup& group, const StateArray& array, const EstimatorState& state);

// Sizes one group's arrays for the state's options and sensors, zeroed, and
// zeroes its scalars (a stage an older state file lacks starts so).
void AllocateGroup(const StateGroup& group, EstimatorState* state);

// The same for every group.
void AllocateState(EstimatorState* state);

}  // namespace bodyschema

#endif  // BODYSCHEMA_ESTIMATOR_STATE_HPP_
