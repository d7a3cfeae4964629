// The streaming body-schema estimator: SEM (eqs. 1-6) every `stride` samples,
// then the Incremental Mapping Module (eq. 7) and classical MDS on request.
//
// Example:
//   bodyschema::EstimatorOptions options = bodyschema::EstimatorOptions::Khepera();
//   bodyschema::TdoaEstimator estimator(8, options);   // throws on bad options
//   for (const auto& row : samples) estimator.AddSample(row);  // 8 values each
//   bodyschema::Matrix positions = estimator.Positions();      // 8 x 2
#ifndef BODYSCHEMA_ESTIMATOR_HPP_
#define BODYSCHEMA_ESTIMATOR_HPP_

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bodyschema/lag_search.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

// Parameters of Table 1. All lengths are in samples.
struct EstimatorOptions {
  int window = 60;      // w: correlation window, >= 2
  int max_lag = 90;     // T: lags searched are [-T, T], >= 0
  int stride = 10;      // run the SEM every `stride` samples, >= 1
  double rate = 0.001;  // lambda of eq. 7, in (0, 1]
  int dim = 2;          // MDS output dimension, 1..3
  LagSearchBackend backend = LagSearchBackend::kDirect;

  // Table 1, experiment I-a (Khepera) and I-b (quadruped).
  static EstimatorOptions Khepera();
  static EstimatorOptions Quadruped();

  // Samples needed before the first update: w + 2T.
  int buffer_length() const { return window + 2 * max_lag; }
};

// Which constraint an option broke. `field` is the option's name as spelled in
// EstimatorOptions ("window", "max_lag", "stride", "rate", "dim") or
// "num_sensors"; `message` is a sentence naming the value and the constraint.
struct OptionError {
  std::string field;
  std::string message;
};

// Checks every constraint; returns the first one broken, or nothing.
std::optional<OptionError> ValidateOptions(const EstimatorOptions& options,
                                           int num_sensors);

// The estimator's whole state, as plain data: copy it, store it, and resume
// with TdoaEstimator(state). Matrices are n x n row-major.
struct EstimatorState {
  EstimatorOptions options;
  int num_sensors = 0;
  // ring buffer of the newest buffer_length() samples, sample-major:
  // ring[slot * num_sensors + sensor]; `ring_head` is the slot written next.
  std::vector<double> ring;
  int ring_head = 0;
  int64_t samples_seen = 0;
  int64_t updates = 0;
  // eq. (7) with F_hat(0) = 0, applied to |dT_ij| and to R_ij, per ordered
  // pair, and only on updates where the pair had a measurement.
  std::vector<double> tdoa_average;
  std::vector<double> correlation_average;
  std::vector<int64_t> valid_count;  // updates in which the pair was measured
};

// What the estimator knows now.
struct Snapshot {
  int num_sensors = 0;
  int64_t samples_seen = 0;
  int64_t updates = 0;
  // F_hat of eq. (7) (EMA of |dT_ij|, zero start), samples, n x n
  Matrix tdoa_average;
  // EMA of R_ij (zero start), n x n
  Matrix correlation_average;
  // symmetrised, bias-corrected dissimilarity fed to MDS, samples:
  // D_ij = (F_hat_ij / c_ij + F_hat_ji / c_ji) / 2 with c = 1 - (1 - lambda)^count;
  // pairs never measured are filled in (see ClassicalMdsWithGaps)
  Matrix dissimilarity;
  std::vector<int64_t> valid_count;  // n x n, row-major
  // positions from classical MDS, n x dim (only when asked for)
  Matrix positions;
  // sensors that never got a measurement with any other sensor; they sit at
  // the origin (the centroid of the others) in `positions`
  std::vector<int> unmeasured_sensors;
};

class TdoaEstimator {
 public:
  // Throws std::invalid_argument with OptionError's message on bad options.
  TdoaEstimator(int num_sensors, const EstimatorOptions& options);
  // Resumes from a state. Throws std::invalid_argument if it is inconsistent.
  explicit TdoaEstimator(EstimatorState state);
  ~TdoaEstimator();
  TdoaEstimator(TdoaEstimator&&) noexcept;
  TdoaEstimator& operator=(TdoaEstimator&&) noexcept;

  // Adds one sample (num_sensors values, finite). Returns true if an update
  // (SEM + EMA) ran: first when buffer_length() samples have been seen, then
  // every `stride` samples.
  bool AddSample(std::span<const double> values);
  // Adds num_rows samples stored row-major; returns the number of updates run.
  int AddBlock(std::span<const double> rows);

  int num_sensors() const { return state_.num_sensors; }
  int64_t samples_seen() const { return state_.samples_seen; }
  int64_t updates() const { return state_.updates; }
  const EstimatorOptions& options() const { return state_.options; }
  const EstimatorState& state() const { return state_; }
  // The SEM result of the latest update (empty before the first).
  const LagSearchResult& last_lag_search() const { return last_; }

  // Runs classical MDS on the current dissimilarity: n x dim.
  Matrix Positions() const;
  Snapshot TakeSnapshot(bool with_positions = true) const;

 private:
  void RunUpdate();

  EstimatorState state_;
  std::unique_ptr<LagSearch> lag_search_;
  SensorWindows windows_;
  LagSearchResult last_;
};

}  // namespace bodyschema

#endif  // BODYSCHEMA_ESTIMATOR_HPP_
