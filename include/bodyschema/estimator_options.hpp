// What the estimator is asked to do: its method, the parameters of Table 1,
// the presets and their resolution (estimator.hpp runs them).
#ifndef BODYSCHEMA_ESTIMATOR_OPTIONS_HPP_
#define BODYSCHEMA_ESTIMATOR_OPTIONS_HPP_

#include <cstdint>
#include <optional>
#include <string>

#include "bodyschema/enum_table.hpp"
#include "bodyschema/error.hpp"
#include "bodyschema/lag_search.hpp"
#include "bodyschema/mapping.hpp"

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
  // the signal-similarity sensor map (Pierce and Kuipers 1997; Olsson,
  // Nehaniv and Polani 2006): no lags at all; sensors whose signals are
  // alike sit close. The Pearson correlation r of each pair's signals, each
  // smoothed over `smoothing` samples, from running sums over every sample
  // seen; dissimilarity sqrt(1 - r); mapped by Isomap (isomap.hpp)
  kSimilarity,
  // ours, every cue in one map: the robust method's lags and the similarity
  // map's correlations, both kept, each a cue that grows with distance at a
  // rate of its own; nonmetric SMACOF fits one layout to both, each cue
  // through a monotone curve of its own, weighted by how well it fits
  // (cue_fusion.hpp; docs/method.md, "The fused method")
  kFused,
};

inline constexpr EnumName<EstimatorMethod> kEstimatorMethodNames[] = {
    {EstimatorMethod::kPaper, "paper"},
    {EstimatorMethod::kRobust, "robust"},
    {EstimatorMethod::kSimilarity, "similarity"},
    {EstimatorMethod::kFused, "fused"}};
// Parses a name of the table; false for anything else.
bool ParseEstimatorMethod(const std::string& name, EstimatorMethod* method);
std::string EstimatorMethodName(EstimatorMethod method);
// The method's own mapper, unless one is asked for: classical MDS for the
// paper's, weighted SMACOF for the robust one, Isomap for the similarity map.
MapperKind DefaultMapper(EstimatorMethod method);
// The samples a signal is smoothed over before it is correlated, unless asked:
// 5 for the similarity map (the peer's), 3 for the fused method (its lines
// follow the near pairs' correlation better: docs/results.md, "Smoothing").
int DefaultSmoothing(EstimatorMethod method);
// The activity window's least (and its value without taxels): the 5 samples
// the smoothing had (3 lost a tenth on the touch generator: docs/results.md).
inline constexpr int kDefaultActivityWindow = 5;

// EstimatorOptions::nearest_pairs: "auto", and what it means (the sizes at
// which sparse maps of the pairs overtake classical MDS of all: docs/results.md,
// "Candidate pairs").
inline constexpr int kAutoNearestPairs = -1;
inline constexpr int kNearestPairsFromSensors = 2048;
inline constexpr int kAutoNearestPartners = 16;
inline constexpr int kCandidateFarPartners = 2;
inline constexpr int kCandidateRefreshUpdates = 16;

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
  // The similarity and the fused method: each signal is averaged over this
  // many samples (1 = none) before it is correlated, 1..buffer_length();
  // 0 = the method's own (DefaultSmoothing).
  int smoothing = 0;
  // And an event-like channel's activity (activation_statistics.hpp) is the
  // share of its newest `activity_window` readings that are active,
  // 1..buffer_length(); 0 = `smoothing` when that is given, else chosen at
  // the first block from the taxels' contacts (the median length of their
  // runs of active readings, at least kDefaultActivityWindow); the state
  // keeps it (the two were one number until state version 8).
  int activity_window = 0;
  // Isomap (MapperKind::kIsomap) and the fused method's geodesics: the
  // nearest neighbours each sensor links to, 1..num_sensors - 1; 0 = the
  // graph the data choose (isomap.hpp, ChooseNeighbourGraph).
  int neighbours = 0;
  // Candidate pairs (candidate_pairs.hpp), for thousands of sensors: 0
  // searches every pair's lag; K >= 1 only each sensor's K partners of
  // largest zero-lag correlation and 2 random far ones, chosen at the first
  // update and again every kCandidateRefreshUpdates (from the buffer; the
  // similarity and fused methods from their sums, the whole history), so
  // that a lag search costs O(n K) instead of O(n^2); kAutoNearestPairs (the
  // default): all below kNearestPairsFromSensors sensors, else
  // kAutoNearestPartners (the similarity method's lags are its body parts').
  // The statistics stay n x n (a pair searched once keeps its averages).
  int nearest_pairs = kAutoNearestPairs;

  // Table 1, experiment I-a (Khepera) and I-b (quadruped).
  static EstimatorOptions Khepera();
  static EstimatorOptions Quadruped();

  // The robust method's lag statistics run (the robust and the fused method):
  // the time scale from the autocorrelation, the clipped means.
  bool robust_lags() const {
    return method == EstimatorMethod::kRobust || method == EstimatorMethod::kFused;
  }
  // Each update searches the pairs' lags (every method but the similarity
  // map, whose positions and body parts take none).
  bool searches_lags() const { return method != EstimatorMethod::kSimilarity; }
  // The similarity map's running sums run (the similarity and the fused method).
  bool similarity_sums() const {
    return method == EstimatorMethod::kSimilarity || method == EstimatorMethod::kFused;
  }
  // The largest lag range searched: T for the paper's method; 3T for the
  // robust lags, whose T follows the motion (up to 3w windows).
  int searched_lag() const { return robust_lags() ? 3 * max_lag : max_lag; }
  int largest_window() const { return robust_lags() ? 3 * window : window; }
  // Samples needed before the first update, and kept: w + 2T for the
  // paper's method, 3w + 6T (the largest window and range) for robust lags.
  int buffer_length() const { return largest_window() + 2 * searched_lag(); }

  // The first constraint broken by the options alone (field and sentence,
  // e.g. "window 1 must be >= 2"), or nothing.
  std::optional<OptionError> Problem() const;
  // The constraints against the data's sensor count (at least dim + 1
  // sensors, field "num_sensors"; fewer neighbours than sensors, field
  // "neighbours"; nearest_pairs below the sensors, field "pairs"), or nothing.
  // Assumes Problem() found nothing.
  std::optional<OptionError> ProblemFor(int num_sensors) const;
  // Why a recording of `num_samples` samples is too short for one update
  // ("239 samples, but window 60 + 2 x max-lag 90 needs at least 240"), or
  // nothing.
  std::optional<std::string> RecordingLengthProblem(int64_t num_samples) const;
};

// The K an estimator of `num_sensors` sensors searches with these options:
// options.nearest_pairs, auto resolved.
int ResolvedNearestPairs(const EstimatorOptions& options, int num_sensors);

// About the bytes an estimator of `num_sensors` sensors holds with these
// options: its n x n statistics, its ring, and a snapshot's and a mapping's
// n x n matrices. What a caller checks before making one of thousands of
// sensors.
double EstimatorMemoryBytes(int num_sensors, const EstimatorOptions& options);

// options.mapper, or the method's own for kMethodDefault: with nearest pairs
// (nearest_pairs >= 1), sparse SMACOF for the paper's and the robust method
// (classical MDS would fill the pairs never searched with the mean).
MapperKind ResolvedMapper(const EstimatorOptions& options);
// options.smoothing, or the method's own for 0.
int ResolvedSmoothing(const EstimatorOptions& options);
// options.activity_window, or the smoothing when that is given (read it
// before resolving the smoothing); 0: chosen from the data.
int ResolvedActivityWindow(const EstimatorOptions& options);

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
  std::optional<int> smoothing, neighbours;
  std::optional<int> nearest_pairs;  // EstimatorOptions::nearest_pairs
};

// The preset, then the overrides, then the method's defaults (its mapper;
// with the paper's or the robust method and pairs auto, the default, the
// mapper stays kMethodDefault: it depends on the sensors, and the estimator
// resolves it, TdoaEstimator::options()). Throws OptionError: Problem()'s; field "follow_changes"
// when it is given without the robust method (the others never adapt), "smoothing" without the
// similarity method, "neighbours" with a mapper other than Isomap.
EstimatorOptions ResolveEstimatorOptions(const EstimatorChoices& choices);

// The robust method's autocorrelation: lags 0, step, ... while at least w
// samples of the buffer overlap (periods up to 2w + 6T), step = max(1, T / 45);
// the number of lags.
int AutocorrelationStep(const EstimatorOptions& options);
int AutocorrelationLags(const EstimatorOptions& options);

}  // namespace bodyschema

#endif  // BODYSCHEMA_ESTIMATOR_OPTIONS_HPP_
