// The robust method's pair statistics (docs/method.md, "The robust method"):
// edge and weak peaks counted as missing, a clipped running mean of |dT|
// with its spread, the innovation test that follows a changed body, and
// reliability-weighted dissimilarities.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/lag_diagnostics.hpp"
#include "core/measured_pairs.hpp"
#include "core/pair_statistics.hpp"

namespace bodyschema::internal {
namespace {

struct RobustTuning {
  int warmup = 8;                // measured updates before clipping starts
  double clip = 6.0;             // a lag moves the location by at most clip x spread
  double spread_floor = 0.5;     // samples: the spread's floor in the clip (lags are integers)
  double min_measured = 0.2;     // of the updates: rarer pairs (mostly on the edge) are unknown
  // Following a changed body (follow_changes; docs/method.md): a fast mean
  // of the recent lags, each step clipped to recent_clip x spread (a lag far
  // off is an outlier, not news); a pair's evidence counts up on each measured
  // update where that mean is more than change_threshold x spread from the
  // location (tested from test_from_age updates after a (re)start) and down
  // on the others, and the pair changed at change_persistence. A sensor whose
  // pairs changed, half of them or more, while at most 1 in steady_share
  // of the pairs without it did, restarts all its pairs from their recent
  // means, as running means of restart_age lags.
  double recent_rate = 1.0 / 16.0;
  double recent_clip = 1.0;
  double change_threshold = 1.0;
  int change_persistence = 32;
  int test_from_age = 32;
  int restart_age = 4;
  int64_t steady_share = 8;
};

class RobustStatistics final : public PairStatistics {
 public:
  void Update(const MeasuredUpdate& update, EstimatorState* state) const override;
  Dissimilarities CurrentDissimilarities(const EstimatorState& state) const override;
  void SnapshotStatistics(const EstimatorState& state, Matrix* lag,
                          Matrix* correlation) const override {
    lag->rows = lag->cols = correlation->rows = correlation->cols = state.num_sensors;
    lag->data = state.lag_location;
    correlation->data = state.correlation_mean;
  }
  void Check(const EstimatorState& state) const override;

 private:
  void Measure(double x, double peak, size_t ij, double spread_floor, EstimatorState* state) const;
  void RestartChangedSensors(EstimatorState* state) const;
  RobustTuning tuning_;
};

void RobustStatistics::Update(const MeasuredUpdate& update, EstimatorState* state) const {
  const int T = update.max_lag, w = update.window;
  // ego-motion: a lag as the angle turned between the two windows' middles
  const std::span<const double> heading = update.headings;
  const bool ego = state->options.ego_turn;
  double spread_floor = tuning_.spread_floor;
  if (ego) {  // half a sample's worth of turning
    const size_t length = heading.size();
    spread_floor *= std::abs(heading[length - 1] - heading[0]) /
                    std::max<double>(1.0, static_cast<double>(length) - 1.0);
  }
  ForEachMeasuredPair(update.lags, [&](size_t ij, int tdoa, double correlation) {
    // edge and weak peaks are counted, not measured (ClassifyPeak)
    const PeakKind peak = ClassifyPeak(tdoa, correlation, T);
    if (peak == PeakKind::kOnEdge) {
      ++state->edge_count[ij];
      return;
    }
    if (peak == PeakKind::kWeak) {
      ++state->weak_count[ij];
      return;
    }
    const double x = ego ? std::abs(std::remainder(heading[T + w / 2] - heading[T - tdoa + w / 2],
                                                   2.0 * std::numbers::pi))
                         : std::abs(tdoa);
    Measure(x, correlation, ij, spread_floor, state);
  });
  if (state->options.follow_changes) RestartChangedSensors(state);
}

void RobustStatistics::Measure(double x, double peak, size_t ij, double spread_floor,
                               EstimatorState* state) const {
  const double lambda = state->options.rate;
  const int64_t count = state->valid_count[ij];
  int64_t& age = state->lag_age[ij];
  double& location = state->lag_location[ij];
  double& spread = state->lag_spread[ij];
  double& recent = state->recent_lag[ij];
  // a running mean over the first 1 / lambda updates (since the last
  // restart), eq. (7)'s rate after
  const double rate = std::max(1.0 / static_cast<double>(age + 1), lambda);
  const double limit = tuning_.clip * std::max(spread, spread_floor);
  double deviation = x - location;
  if (age >= tuning_.warmup) deviation = std::clamp(deviation, -limit, limit);
  if (count == 0) {
    location = recent = x;
  } else {
    location += rate * deviation;
    spread += rate * (std::abs(deviation) - spread);
    const double recent_limit = tuning_.recent_clip * std::max(spread, spread_floor);
    recent += tuning_.recent_rate * (count >= tuning_.warmup
                                         ? std::clamp(x - recent, -recent_limit, recent_limit)
                                         : x - recent);
  }
  // the innovation test: recent lags far from the location are a change of
  // the body, not noise (noise keeps them within about one spread)
  ++age;
  int64_t& evidence = state->change_evidence[ij];
  const bool changed =
      state->options.follow_changes && age > tuning_.test_from_age &&
      std::abs(recent - location) > tuning_.change_threshold * std::max(spread, spread_floor);
  evidence = std::clamp<int64_t>(evidence + (changed ? 1 : -1), 0, tuning_.change_persistence);
  state->correlation_mean[ij] +=
      std::max(1.0 / static_cast<double>(count + 1), lambda) * (peak - state->correlation_mean[ij]);
  ++state->valid_count[ij];
}

void RobustStatistics::RestartChangedSensors(EstimatorState* state) const {
  // A sensor whose pairs changed, half of them or more, while the pairs
  // without it held: it moved on the body (or its part did), so all its
  // pairs start afresh. A change of the motion instead changes most pairs at
  // once, and their long averages are what the schema wants.
  const int n = state->num_sensors;
  auto flagged = [&](size_t e) { return state->change_evidence[e] >= tuning_.change_persistence; };
  std::vector<int> per_sensor(static_cast<size_t>(n), 0);
  int64_t total = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j || !flagged(static_cast<size_t>(i) * n + j)) continue;
      ++per_sensor[static_cast<size_t>(i)];
      ++per_sensor[static_cast<size_t>(j)];
      ++total;
    }
  }
  if (total == 0) return;
  std::vector<char> moved(static_cast<size_t>(n), 0);
  int num_moved = 0;
  for (size_t s = 0; s < moved.size(); ++s) {
    // half or more of its 2 (n - 1) ordered pairs
    if (per_sensor[s] >= n - 1) moved[s] = 1, ++num_moved;
  }
  if (num_moved == 0 || num_moved > std::max(1, n / 4)) return;
  int64_t others = 0, others_flagged = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j || moved[static_cast<size_t>(i)] || moved[static_cast<size_t>(j)]) continue;
      ++others;
      others_flagged += flagged(static_cast<size_t>(i) * n + j) ? 1 : 0;
    }
  }
  if (others > 0 && others_flagged * tuning_.steady_share > others) return;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j;
      if (i == j || !(moved[static_cast<size_t>(i)] || moved[static_cast<size_t>(j)]) ||
          state->valid_count[ij] == 0) {
        continue;
      }
      state->lag_location[ij] = state->recent_lag[ij];
      state->lag_age[ij] = std::min<int64_t>(state->lag_age[ij], tuning_.restart_age);
      state->change_evidence[ij] = 0;
      ++state->restart_count[ij];
    }
  }
}

Dissimilarities RobustStatistics::CurrentDissimilarities(const EstimatorState& state) const {
  const int n = state.num_sensors;
  Dissimilarities d = NoneKnown(n);
  const double updates = static_cast<double>(state.updates);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j, ji = static_cast<size_t>(j) * n + i;
      const double count = static_cast<double>(state.valid_count[ij] + state.valid_count[ji]);
      if (count == 0.0 || count < tuning_.min_measured * 2.0 * updates) continue;
      double value = 0.0, correlation = 0.0;
      for (size_t e : {ij, ji}) {
        const double share = static_cast<double>(state.valid_count[e]) / count;
        value += share * state.lag_location[e];
        correlation += share * state.correlation_mean[e];
      }
      // ego-motion: the angle between two facing directions, as the chord of a unit circle
      if (state.options.ego_turn) value = 2.0 * std::sin(0.5 * std::min(value, std::numbers::pi));
      // how often the pair is measured and how well it correlates; and D^2,
      // as classical MDS weighs pairs (through squared dissimilarities): a
      // short pair's |dT| is the least sure, folded noise lifting it
      const double measured = count / (2.0 * updates);
      double weight = measured * std::max(correlation, 0.0) * value * value;
      // a pair that restarted after a change has averaged only its lags since
      const double age = static_cast<double>(state.lag_age[ij] + state.lag_age[ji]);
      if (age < count) weight *= age / count;
      d.values(i, j) = d.values(j, i) = value;
      d.weights[ij] = d.weights[ji] = weight;
      d.known[ij] = d.known[ji] = weight > 0.0;
    }
  }
  return d;
}

void RobustStatistics::Check(const EstimatorState& s) const {
  // |dT| <= the searched lag (an angle: <= pi) and |R| <= 1, so their
  // averages are too (up to rounding)
  const size_t n = s.num_sensors;
  const double tdoa_limit =
      (s.options.ego_turn ? std::numbers::pi : s.options.searched_lag()) * (1.0 + 1e-9);
  for (size_t ij = 0; ij < n * n; ++ij) {
    const bool diagonal = ij % (n + 1) == 0;
    const int64_t count = s.valid_count[ij];
    const double location = s.lag_location[ij], spread = s.lag_spread[ij];
    if (!(location >= 0.0 && location <= tdoa_limit) || (count == 0 && location != 0.0)) {
      Inconsistent("lag_location out of range");
    }
    if (!(spread >= 0.0 && spread <= tdoa_limit) || (count == 0 && spread != 0.0)) {
      Inconsistent("lag_spread out of range");
    }
    const double mean_r = s.correlation_mean[ij];
    if (!(std::abs(mean_r) <= 1.0 + 1e-9) || (count == 0 && mean_r != 0.0)) {
      Inconsistent("correlation_mean out of range");
    }
    const int64_t edges = s.edge_count[ij], weak = s.weak_count[ij];
    if (edges < 0 || weak < 0 || count + edges + weak > s.updates ||
        (diagonal && edges + weak != 0)) {
      Inconsistent("edge_count or weak_count out of range");
    }
    const double recent = s.recent_lag[ij];
    if (!(recent >= 0.0 && recent <= tdoa_limit) || (count == 0 && recent != 0.0)) {
      Inconsistent("recent_lag out of range");
    }
    const int64_t age = s.lag_age[ij], restarts = s.restart_count[ij];
    const int64_t evidence = s.change_evidence[ij];
    if (age < 0 || age > count || restarts < 0 || restarts > count ||
        (restarts == 0 && age != count) || evidence < 0 ||
        evidence > tuning_.change_persistence || evidence > count ||
        (!s.options.follow_changes && (restarts != 0 || evidence != 0))) {
      Inconsistent("lag_age, restart_count or change_evidence out of range");
    }
  }
}

}  // namespace

std::unique_ptr<PairStatistics> CreateRobustStatistics() {
  return std::make_unique<RobustStatistics>();
}

}  // namespace bodyschema::internal
