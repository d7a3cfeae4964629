// The estimator's stages that turn each update's lags into per-pair
// statistics, and those into the mapping stage's dissimilarities: one
// implementation per method (docs/method.md). Internal: the estimator
// creates them from EstimatorOptions::method. A stage keeps its numbers in
// its group of the EstimatorState (estimator_state.hpp), so a state stays
// plain data that copies, saves and resumes.
#ifndef BODYSCHEMA_SRC_CORE_PAIR_STATISTICS_HPP_
#define BODYSCHEMA_SRC_CORE_PAIR_STATISTICS_HPP_

#include <memory>
#include <span>
#include <stdexcept>
#include <string>

#include "bodyschema/estimator_state.hpp"
#include "bodyschema/lag_search.hpp"
#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"
#include "core/measured_pairs.hpp"

namespace bodyschema::internal {

// What one update measured.
struct MeasuredUpdate {
  // every pair's lags, or the candidate pairs' (ForEachMeasuredPair)
  MeasuredLags lags;
  int window = 0;   // w searched, samples
  int max_lag = 0;  // T searched, samples
  // with ego_turn, the heading (radians) at each of the w + 2T searched
  // samples, oldest first; else empty
  std::span<const double> headings;
};

class PairStatistics {
 public:
  virtual ~PairStatistics() = default;
  // After each sample is stored in the ring (most methods use updates only;
  // not const: a stage may keep scratch space for it).
  virtual void AddSample(EstimatorState* /*state*/) {}
  // Adds to `state` what AddSample left waiting (the similarity's products,
  // PendingProducts): the estimator calls it before an update and before
  // anything reads its state.
  virtual void Settle(EstimatorState* /*state*/) {}
  // Adds one update's measurements to the method's statistics in `state`.
  virtual void Update(const MeasuredUpdate& update, EstimatorState* state) const = 0;
  // What the mapping stage gets now.
  virtual Dissimilarities CurrentDissimilarities(const EstimatorState& state) const = 0;
  // Snapshot::lag_statistic and correlation_statistic (n x n).
  virtual void SnapshotStatistics(const EstimatorState& state, Matrix* lag,
                                  Matrix* correlation) const = 0;
  // Snapshot::dissimilarities (CurrentDissimilarities), once `correlation`
  // is SnapshotStatistics': a method may derive them from it instead of again
  // from the state (the similarity's n x n correlations).
  virtual Dissimilarities SnapshotDissimilarities(const EstimatorState& state,
                                                  const Matrix& /*correlation*/) const {
    return CurrentDissimilarities(state);
  }
  // Throws std::invalid_argument (through Inconsistent) if the method's
  // statistics in a resumed state are out of the range it can produce; the
  // arrays' sizes are checked before (CheckStateLayout).
  virtual void Check(const EstimatorState& state) const = 0;
  // The positions: `mapper` of `dissimilarities` (CurrentDissimilarities)
  // for most methods; the fused method maps all its cues at once.
  virtual MappingResult Map(const EstimatorState& state, const Dissimilarities& dissimilarities,
                            const Mapper& mapper) const {
    return mapper.Map(dissimilarities, state.options.dim);
  }
};

std::unique_ptr<PairStatistics> CreatePaperStatistics();   // paper_statistics.cpp
std::unique_ptr<PairStatistics> CreateRobustStatistics();  // robust_statistics.cpp
std::unique_ptr<PairStatistics> CreateSimilarityStatistics();  // similarity_statistics.cpp
std::unique_ptr<PairStatistics> CreateFusedStatistics();       // fused_statistics.cpp

// The similarity sums' own checks (similarity_statistics.cpp; the fused
// method runs them too): Inconsistent unless they are what running sums of
// samples_seen samples can hold.
void CheckSimilaritySums(const EstimatorState& state);

// The similarity method's correlations of every pair now (n x n; 0 for a
// flat sensor's pairs): what it maps (similarity_statistics.cpp).
Matrix SimilarityCorrelations(const EstimatorState& state);

// Why a resumed state is refused.
[[noreturn]] inline void Inconsistent(const std::string& what) {
  throw std::invalid_argument("estimator state: " + what);
}

// n x n dissimilarities with no pair known yet.
Dissimilarities NoneKnown(int num_sensors);

// Every group's arrays of the sizes its `length` gives (estimator_state.cpp).
void CheckStateLayout(const EstimatorState& state);

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_PAIR_STATISTICS_HPP_
