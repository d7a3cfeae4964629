// The lag search over candidate pairs (EstimatorOptions::nearest_pairs): the
// estimator's stage that chooses which pairs an update measures and searches
// only those, so that an update of thousands of sensors costs O(n K) lag
// searches instead of O(n^2). Internal.
#ifndef BODYSCHEMA_SRC_CORE_CANDIDATE_SEARCH_HPP_
#define BODYSCHEMA_SRC_CORE_CANDIDATE_SEARCH_HPP_

#include <cstdint>
#include <span>
#include <vector>

#include "bodyschema/estimator_state.hpp"
#include "bodyschema/lag_search.hpp"
#include "core/measured_pairs.hpp"

namespace bodyschema::internal {

class CandidatePairSearch {
 public:
  // At the first update and every kCandidateRefreshUpdates, chooses the
  // state's candidates (CandidatePairs of the buffer, seed 1 + updates; the
  // similarity and fused methods' from their sums); then searches both orders of
  // each (the same bits LagSearch::Search gives on those pairs). Returns the
  // ordered pairs searched.
  int64_t Search(const SensorWindows& windows, LagSearch* search, EstimatorState* state);
  // The choice alone, for a method that searches no lags but measures its
  // candidates otherwise (the similarity method's body parts).
  void Choose(const SensorWindows& windows, EstimatorState* state);
  // The last Search's lags, entry k of pair searched()[k]: no n x n result,
  // which at thousands of sensors outweighed the candidates' statistics.
  MeasuredLags lags(int num_sensors) const {
    return MeasuredLags::Listed(num_sensors, ordered_, lags_);
  }
  // The ordered pairs the last Search searched.
  std::span<const SensorPair> searched() const { return ordered_; }
  // The last Search as an n x n result: its pairs' entries, every other pair
  // invalid (TdoaEstimator::last_lag_search).
  void Scatter(int num_sensors, LagSearchResult* result) const;

 private:
  std::vector<SensorPair> ordered_;  // both orders of the state's candidates
  bool stale_ = true;                // ordered_ not yet built from the state
  PairLagResult lags_;
};

// Throws std::invalid_argument (Inconsistent) unless a resumed state's
// candidates are sorted pairs i < j of its sensors, each once, padded with -1.
void CheckCandidates(const EstimatorState& state);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_CANDIDATE_SEARCH_HPP_
