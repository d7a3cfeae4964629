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
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bodyschema/enum_table.hpp"
#include "bodyschema/error.hpp"
#include "bodyschema/lag_search.hpp"
#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

// How a pair's lags become a dissimilarity (docs/method.md).
enum class EstimatorMethod {
  // the paper's: the argmax over [-T, T] every update (eq. 3), its |dT|
  // averaged by eq. (7), classical MDS
  kPaper,
  // ours: w and T from the signals' autocorrelation (w and T of the options
  // are the starting point), peaks on the edge of [-T, T] or weak ones
  // counted as missing, a clipped running mean of |dT|, reliability weights,
  // weighted SMACOF (smacof.hpp)
  kRobust,
};

inline constexpr EnumName<EstimatorMethod> kEstimatorMethodNames[] = {
    {EstimatorMethod::kPaper, "paper"}, {EstimatorMethod::kRobust, "robust"}};
// Parses "paper" or "robust"; false for anything else.
bool ParseEstimatorMethod(const std::string& name, EstimatorMethod* method);
std::string EstimatorMethodName(EstimatorMethod method);
// The method's own mapper, unless one is asked for: classical MDS for the
// paper's, weighted SMACOF for the robust one.
MapperKind DefaultMapper(EstimatorMethod method);

// Parameters of Table 1, and the stages' implementations. All lengths are in
// samples.
struct EstimatorOptions {
  int window = 60;      // w: correlation window, >= 2
  int max_lag = 90;     // T: lags searched are [-T, T], >= 0
  int stride = 10;      // run the SEM every `stride` samples, >= 1
  double rate = 0.001;  // lambda of eq. 7, in (0, 1]
  int dim = 2;          // dimension of the positions, 1..3
  LagSearchBackend backend = LagSearchBackend::kAuto;
  // kMethodDefault: the method's own (DefaultMapper), resolved by the
  // estimator, whose state() names the mapper it uses
  MapperKind mapper = MapperKind::kMethodDefault;
  // threads a lag search may use, 1..1024; changes the speed, never a result
  // (and is not kept in a saved state)
  int threads = 1;
  EstimatorMethod method = EstimatorMethod::kPaper;
  // The robust method with the robot's odometry: every sample comes with the
  // angle the robot turned since the previous one (AddSampleWithTurn), and a
  // pair's lag is measured as the angle turned over it, its dissimilarity the
  // chord 2 sin(angle / 2) of a unit circle (docs/method.md, "Ego-motion").
  bool ego_turn = false;
  // The robust method follows a body that changes: a pair whose recent lags
  // disagree with its location (an innovation test) starts a fresh running
  // mean from them (docs/method.md, "Following a changed body"). The paper's
  // method never adapts, whatever this says.
  bool follow_changes = true;

  // Table 1, experiment I-a (Khepera) and I-b (quadruped).
  static EstimatorOptions Khepera();
  static EstimatorOptions Quadruped();

  // The largest lag range searched: T for the paper's method; 3T for the
  // robust one, whose T follows the motion (up to 3w windows).
  int searched_lag() const { return method == EstimatorMethod::kRobust ? 3 * max_lag : max_lag; }
  int largest_window() const { return method == EstimatorMethod::kRobust ? 3 * window : window; }
  // Samples needed before the first update, and kept: w + 2T for the
  // paper's method, 3w + 6T (the largest window and range) for the robust one.
  int buffer_length() const { return largest_window() + 2 * searched_lag(); }

  // The first constraint broken by the options alone (field and sentence,
  // e.g. "window 1 must be >= 2"), or nothing.
  std::optional<OptionError> Validate() const;
  // The constraints against the data's sensor count (at least dim + 1
  // sensors; field "num_sensors"), or nothing. Assumes Validate() passed.
  std::optional<OptionError> ValidateFor(int num_sensors) const;
  // Why a recording of `num_samples` samples is too short for one update
  // ("239 samples, but window 60 + 2 x max-lag 90 needs at least 240"), or
  // nothing.
  std::optional<std::string> CheckRecordingLength(int64_t num_samples) const;
};

// About the bytes an estimator of `num_sensors` sensors holds with these
// options: its n x n statistics, its ring, and a snapshot's and a mapping's
// n x n matrices. What a caller checks before making one of thousands of
// sensors.
double EstimatorMemoryBytes(int num_sensors, const EstimatorOptions& options);

// options.mapper, or the method's own for kMethodDefault.
MapperKind ResolvedMapper(const EstimatorOptions& options);

// The presets of Table 1 by name.
enum class EstimatorPreset { kKhepera, kQuadruped };
inline constexpr EnumName<EstimatorPreset> kEstimatorPresetNames[] = {
    {EstimatorPreset::kKhepera, "khepera"}, {EstimatorPreset::kQuadruped, "quadruped"}};
EstimatorOptions PresetOptions(EstimatorPreset preset);

// What a user asks for: a preset, and any option that overrides it. One
// resolution for the CLI, Python and the experiment.
struct EstimatorChoices {
  EstimatorPreset preset = EstimatorPreset::kKhepera;
  std::optional<int> window, max_lag, stride, dim, threads;
  std::optional<double> rate;
  std::optional<LagSearchBackend> backend;
  std::optional<EstimatorMethod> method;
  std::optional<MapperKind> mapper;  // unset or kMethodDefault: the method's own
  std::optional<bool> follow_changes;
};

// The preset, then the overrides, then the method's defaults (its mapper).
// Throws OptionError: Validate()'s, or field "follow_changes" when it is
// given with the paper's method (which never adapts).
EstimatorOptions ResolveEstimatorOptions(const EstimatorChoices& choices);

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
  // pair, and only on updates where the pair had a measurement.
  std::vector<double> tdoa_average;
  std::vector<double> correlation_average;
  std::vector<int64_t> valid_count;  // updates in which the pair was measured

  // The robust method's (empty for the paper's). Per ordered pair: the
  // clipped running mean of |dT| over the measured updates (samples), the
  // running mean absolute deviation about it (samples), the running mean of
  // the peak correlation, and the updates whose peak sat on the range's edge
  // or was too weak; tdoa_average and correlation_average stay zero. And,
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
  // Both methods, for body parts (body_parts.hpp), per ordered pair: the
  // updates in which the pair was measured (any peak, edge or weak ones
  // too), the running mean of its |dT| over them (the mean of the first
  // 1 / lambda, then eq. (7)'s rate) and the running mean absolute deviation
  // about it (samples): pairs on one rigid part keep a steady lag.
  std::vector<int64_t> part_count;
  std::vector<double> part_lag_mean;
  std::vector<double> part_lag_spread;
  // With options.ego_turn (else empty and 0): the robot's heading (radians,
  // the sum of the turns given) at each slot of the ring, and now.
  std::vector<double> heading_ring;
  double heading = 0.0;
};

// The robust method's autocorrelation: lags 0, step, ... while at least w
// samples of the buffer overlap (periods up to 2w + 6T), step = max(1, T / 45);
// the number of lags.
int AutocorrelationStep(const EstimatorOptions& options);
int AutocorrelationLags(const EstimatorOptions& options);

// What the estimator knows now.
struct Snapshot {
  int num_sensors = 0;
  int64_t samples_seen = 0;
  int64_t updates = 0;
  // F_hat of eq. (7) (EMA of |dT_ij|, zero start), samples, n x n; the robust
  // method: its running location of |dT_ij|
  Matrix tdoa_average;
  // EMA of R_ij (zero start), n x n; the robust method: its running mean
  Matrix correlation_average;
  std::vector<int64_t> valid_count;  // n x n, row-major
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
  // the robust method with follow_changes: per ordered pair, how often a
  // change restarted its running mean (n x n, row-major; empty otherwise)
  std::vector<int64_t> restart_count;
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
  const EstimatorState& state() const { return state_; }
  // The SEM result of the latest update (empty before the first).
  const LagSearchResult& last_lag_search() const { return last_; }

  // The dissimilarities the mapping stage would get now.
  Dissimilarities CurrentDissimilarities() const;
  // The averages, the dissimilarities and the mapping stage's positions. Not
  // to be called from two threads at once (the mapper may keep a warm start).
  Snapshot TakeSnapshot() const;
  // TakeSnapshot().positions.
  Matrix Positions() const;
  // Each pair's lag spread (samples, symmetric n x n, zero diagonal): the
  // mean of the measured ordered pairs' part_lag_spread, the largest of
  // those for a pair never measured; what body parts cluster (body_parts.hpp).
  Matrix LagSpread() const;

 private:
  void CreateStages();
  void ChooseScale();
  void RunUpdate();
  bool Add(std::span<const double> values, double turn);
  void UpdatePaperAverages();
  void UpdateRobustPairs(int max_lag, int skip);
  void RestartChangedSensors();
  void UpdatePartStatistics();
  Dissimilarities RobustDissimilarities() const;

  EstimatorState state_;
  std::unique_ptr<LagSearch> lag_search_;
  std::vector<double> history_;  // the robust method's unrolled ring, channel-major
  int window_used_ = 0, max_lag_used_ = 0;
  double period_ = 0.0;
  std::unique_ptr<Mapper> mapper_;
  SensorWindows windows_;
  LagSearchResult last_;
};

}  // namespace bodyschema

#endif  // BODYSCHEMA_ESTIMATOR_HPP_
