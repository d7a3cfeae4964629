// The statistics of body parts (body_parts.hpp), for every method, per
// ordered pair: the running mean of every measured |dT| (edge and weak peaks
// too) and its mean absolute deviation, and the same of the pair's
// correlation over the lag search's span, which the parts are split on.
// Internal.
#ifndef BODYSCHEMA_SRC_CORE_PART_STATISTICS_HPP_
#define BODYSCHEMA_SRC_CORE_PART_STATISTICS_HPP_

#include <span>
#include <vector>

#include "bodyschema/estimator_state.hpp"
#include "bodyschema/lag_search.hpp"
#include "bodyschema/matrix.hpp"
#include "core/measured_pairs.hpp"

namespace bodyschema::internal {

// Adds one update's lags (every pair's, or the candidates': MeasuredLags):
// the mean of the first 1 / lambda, then eq. (7)'s rate.
void UpdatePartStatistics(const MeasuredLags& lags, EstimatorState* state);

// Each pair's lag spread (samples, symmetric n x n, zero diagonal): the mean
// of the measured ordered pairs' part_lag_spread, the largest of those for a
// pair never measured.
Matrix PartLagSpread(const EstimatorState& state);

// The parts' correlation statistics (every method's): adds one update's
// correlations over each channel's span of `windows` (the lag search's, w +
// 2T samples), for the ordered pairs in `searched` or, empty, all; a pair
// with a flat span is not measured. Needs the state's part_similarity arrays.
void UpdatePartSimilarity(const SensorWindows& windows, std::span<const SensorPair> searched,
                          EstimatorState* state);

// Each pair's correlation spread (unitless, symmetric n x n, zero diagonal),
// as PartLagSpread of part_similarity_spread.
Matrix PartSimilaritySpread(const EstimatorState& state);

// The part signals' sums (every method, up to kPartSignalSensors sensors;
// nothing beyond): adds one sample's raw readings. `shifted` and `nonzero`
// are scratch.
void AddPartSignalSample(std::span<const double> values, EstimatorState* state,
                         std::vector<double>* shifted, std::vector<int>* nonzero);

// Pearson's r of every pair's readings over the samples the sums hold (n x
// n, 1 on the diagonal, a flat sensor's row 0, as PartEvidence's
// signal_correlation); empty where the state keeps no sums or they hold
// fewer than two samples.
Matrix PartSignalCorrelations(const EstimatorState& state);

// Throws (Inconsistent) if a count or an average is out of range; checks
// valid_count too, which every method keeps.
void CheckPairCounts(const EstimatorState& state);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_PART_STATISTICS_HPP_
