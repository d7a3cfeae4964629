// The streaming body-schema estimator: SEM (eqs. 1-6) every `stride` samples,
// the Incremental Mapping Module (eq. 7), then the mapping stage (mapping.hpp)
// on request.
//
// Example:
//   bodyschema::EstimatorOptions options = bodyschema::EstimatorOptions::Khepera();
//   bodyschema::TdoaEstimator estimator(8, options);   // throws OptionError on bad options
//   for (const auto& row : samples) estimator.AddSample(row);  // 8 finite values each
//   bodyschema::Snapshot snapshot = estimator.TakeSnapshot();
//   if (snapshot.status == bodyschema::MappingStatus::kOk) use(snapshot.positions);  // 8 x 2
#ifndef BODYSCHEMA_ESTIMATOR_HPP_
#define BODYSCHEMA_ESTIMATOR_HPP_

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bodyschema/body_parts.hpp"
#include "bodyschema/estimator_options.hpp"
#include "bodyschema/estimator_state.hpp"
#include "bodyschema/lag_search.hpp"
#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {
namespace internal {
class CandidatePairSearch;
class PairStatistics;
class TimeScaleTracker;
}  // namespace internal

// How the lag searches went, over the updates an estimator ran since it was
// made or resumed (not saved with the state): counts of ordered pairs i != j
// summed over those updates. What tells a user that the options do not fit
// the motion (most lags on the edge of [-T, T]) or the signals (most windows
// flat).
struct LagDiagnostics {
  int64_t updates = 0;
  int64_t pair_updates = 0;  // ordered pairs searched: n (n - 1) per update, or the candidates'
  int64_t measured = 0;      // neither window flat
  int64_t on_edge = 0;       // of the measured: |dT_ij| = T, the lag range's edge
  int64_t weak = 0;          // of the measured, not on the edge: peak R_ij < 0
  double measured_share() const { return Share(measured, pair_updates); }
  double on_edge_share() const { return Share(on_edge, measured); }  // of the measured
  double weak_share() const { return Share(weak, measured); }        // of the measured

 private:
  static double Share(int64_t part, int64_t whole) {
    return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
  }
};

// What the estimator knows now.
struct Snapshot {
  int num_sensors = 0;
  int64_t samples_seen = 0;
  int64_t updates = 0;
  // Each ordered pair's statistic of its lags |dT_ij| (samples, or radians
  // with ego turns), n x n: the paper's method F_hat of eq. (7) (an EMA, zero
  // start); the robust method its running location; empty for the
  // similarity method, which searches no lags
  Matrix lag_statistic;
  // ... and of the signals' likeness, n x n: the paper's method the EMA of
  // the peak correlation R_ij (zero start); the robust method its running
  // mean; the similarity method Pearson's r of the smoothed signals
  Matrix correlation_statistic;
  // the updates in which each ordered pair was measured, n x n row-major
  // (empty for the similarity method, which keeps no such counts)
  std::vector<int64_t> valid_count;
  // what the mapping stage got: the symmetrised, bias-corrected averages
  // D_ij = (F_hat_ij / c_ij + F_hat_ji / c_ji) / 2, c = 1 - (1 - lambda)^count
  // (over the ordered pairs that were measured), samples; the robust method:
  // its two locations averaged by their counts (with ego_turn, the angle's
  // chord), its weights and unknown pairs as docs/method.md says
  Dissimilarities dissimilarities;
  // the window and lag range the latest update searched (the options' for
  // the paper's method), and the motion's period the robust method found
  // (samples; 0 when none)
  int window_used = 0;
  int max_lag_used = 0;
  double period = 0.0;
  // the mapping stage's outcome: positions n x dim, zeros unless status kOk
  MappingStatus status = MappingStatus::kNotEnoughData;
  std::string message;  // why, when status != kOk
  Matrix positions;
  // sensors that never got a measurement with any other sensor; they sit at
  // the origin (the centroid of the others) in `positions`
  std::vector<int> unmeasured_sensors;
  // the graph of Isomap's geodesics (the Isomap mapper and the fused method;
  // isomap.hpp, ChooseNeighbourGraph), else empty
  std::optional<NeighbourGraph> neighbour_graph;
  // the similarity and fused methods: the sensors whose readings rest at a
  // level until an event (a touch) moves them; for two of them the similarity
  // cue is how alike their activity is (docs/method.md, "Event-like channels")
  std::vector<int> event_like_sensors;
  // the robust method with follow_changes: per ordered pair, how often a
  // change restarted its running mean (n x n, row-major; empty otherwise)
  std::vector<int64_t> restart_count;
  LagDiagnostics lag_diagnostics;
};

class TdoaEstimator {
 public:
  // Throws OptionError on bad options or too few sensors.
  TdoaEstimator(int num_sensors, const EstimatorOptions& options);
  // Resumes from a state. Throws OptionError on bad options, and
  // std::invalid_argument naming the field if the state is inconsistent.
  explicit TdoaEstimator(EstimatorState state);
  ~TdoaEstimator();
  TdoaEstimator(TdoaEstimator&&) noexcept;
  TdoaEstimator& operator=(TdoaEstimator&&) noexcept;

  // Adds one sample (num_sensors values). Returns true if an update (SEM +
  // eq. 7) ran: first when buffer_length() samples have been seen, then every
  // `stride` samples. Throws std::invalid_argument, and leaves the state as it
  // was, if the size is wrong or a value is NaN or infinite (the message names
  // the sensor and the sample).
  bool AddSample(std::span<const double> values);
  // The same with the angle the robot turned since the previous sample
  // (radians, either sign), for options.ego_turn, which AddSample and
  // AddBlock refuse (std::invalid_argument); a turn that is not finite too.
  bool AddSampleWithTurn(std::span<const double> values, double turn);
  // Adds num_rows samples stored row-major; returns the number of updates run.
  int64_t AddBlock(std::span<const double> rows);

  int num_sensors() const { return state_.num_sensors; }
  int64_t samples_seen() const { return state_.samples_seen; }
  int64_t updates() const { return state_.updates; }
  const EstimatorOptions& options() const { return state_.options; }
  // The state now (the sums the similarity defers to batches settled first).
  const EstimatorState& state() const;
  // The SEM result of the latest update (empty before the first, and for the
  // similarity method, which searches no lags). With
  // candidate pairs only theirs are kept, and this n x n result is built
  // from them on its first call after an update (every other pair invalid).
  const LagSearchResult& last_lag_search() const;

  // The dissimilarities the mapping stage would get now.
  Dissimilarities CurrentDissimilarities() const;
  // The averages, the dissimilarities and the mapping stage's positions. It
  // changes nothing (the mappers keep no state), so readers may call it from
  // several threads at once while nobody adds samples.
  Snapshot TakeSnapshot() const;
  // TakeSnapshot().positions.
  Matrix Positions() const;
  // Each pair's lag spread (samples, symmetric n x n, zero diagonal): the
  // mean of the measured ordered pairs' part_lag_spread, the largest of
  // those for a pair never measured (FindBodyParts takes it with
  // kPartSilhouette; a lag swings with a part's speed, so PartSpread() is
  // what the command line splits on). Zeros for the similarity method,
  // which searches no lags.
  Matrix LagSpread() const;
  // What body parts are found on, every method: each pair's correlation
  // spread (unitless: the running mean absolute deviation of its correlation
  // over the lag search's span, the largest for a pair never measured), with
  // the silhouette a split of it needs. FindBodyParts(PartSpread()) splits.
  PartEvidence PartSpread() const;

 private:
  void CreateStages();
  bool Add(std::span<const double> values, double turn);
  void RunUpdate();
  // Adds what the stages' per-sample path left waiting to state_ (logically
  // const: the state already describes those samples), once, whoever calls.
  void Settle() const;

  EstimatorState state_;
  std::unique_ptr<std::mutex> settle_mutex_ = std::make_unique<std::mutex>();
  // the part signals' sums' scratch (AddPartSignalSample): no allocation per sample
  std::vector<double> part_signal_values_;
  std::vector<int> part_signal_nonzero_;
  // the stages (docs/architecture.md): the ring is state_'s; then the time
  // scale, the lag search (of every pair, or of the candidates), the
  // method's pair statistics, the mapper
  std::unique_ptr<internal::TimeScaleTracker> time_scale_;
  std::unique_ptr<LagSearch> lag_search_;
  // with candidate pairs (options.nearest_pairs >= 1), the search over them
  std::unique_ptr<internal::CandidatePairSearch> candidate_search_;
  std::unique_ptr<internal::PairStatistics> pair_statistics_;
  std::unique_ptr<const Mapper> mapper_;
  SensorWindows windows_;
  std::vector<double> headings_;
  // every pair's last search; with candidate pairs built on demand from
  // theirs (last_lag_search), scattered_ once it holds the latest
  mutable LagSearchResult last_;
  mutable bool scattered_ = true;
  LagDiagnostics lag_diagnostics_;
};

}  // namespace bodyschema

#endif  // BODYSCHEMA_ESTIMATOR_HPP_
