// Streaming estimator: ring buffer, SEM every stride samples, EMA (eq. 7),
// the mapping stage on request.
#include "bodyschema/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/scaling.hpp"
#include "core/time_scale.hpp"

namespace bodyschema {
namespace {

void ThrowIfInvalid(const EstimatorOptions& options, int num_sensors) {
  if (auto error = options.Validate()) throw *error;
  if (auto error = options.ValidateFor(num_sensors)) throw *error;
}

// The robust method's constants (docs/method.md, "The robust method").
struct RobustTuning {
  double min_correlation = 0.0;  // below: weak (anti-correlated at every lag), not measured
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

[[noreturn]] void Inconsistent(const std::string& what) {
  throw std::invalid_argument("estimator state: " + what);
}

// The checks a resumed state must pass beyond its options: sizes, counters
// that agree with each other, and averages that eq. (7) can produce.
void CheckState(const EstimatorState& s) {
  const size_t n = s.num_sensors, nn = n * n;
  const int L = s.options.buffer_length();
  if (s.ring.size() != static_cast<size_t>(L) * n) Inconsistent("ring has the wrong size");
  if (s.tdoa_average.size() != nn || s.correlation_average.size() != nn ||
      s.valid_count.size() != nn) {
    Inconsistent("averages are not num_sensors x num_sensors");
  }
  if (s.part_count.size() != nn || s.part_lag_mean.size() != nn ||
      s.part_lag_spread.size() != nn) {
    Inconsistent("the part statistics are not num_sensors x num_sensors");
  }
  if (s.samples_seen < 0) Inconsistent("samples_seen is negative");
  // 2^62 samples is 146,000 years at 1 MHz; beyond it the counts could overflow
  if (s.samples_seen > (int64_t{1} << 62)) Inconsistent("samples_seen is beyond 2^62");
  if (s.ring_head != s.samples_seen % L) Inconsistent("ring_head disagrees with samples_seen");
  const int64_t expected_updates =
      s.samples_seen >= L ? (s.samples_seen - L) / s.options.stride + 1 : 0;
  if (s.updates != expected_updates) Inconsistent("updates disagrees with samples_seen");
  if (!std::all_of(s.ring.begin(), s.ring.end(), [](double v) { return std::isfinite(v); })) {
    Inconsistent("ring holds a value that is not finite");
  }
  const bool robust = s.options.method == EstimatorMethod::kRobust;
  const size_t robust_size = robust ? nn : 0;
  if (s.lag_location.size() != robust_size || s.lag_spread.size() != robust_size ||
      s.correlation_mean.size() != robust_size || s.edge_count.size() != robust_size ||
      s.weak_count.size() != robust_size || s.recent_lag.size() != robust_size ||
      s.lag_age.size() != robust_size || s.restart_count.size() != robust_size ||
      s.change_evidence.size() != robust_size) {
    Inconsistent(robust ? "the robust method's statistics are not num_sensors x num_sensors"
                        : "the paper's method carries the robust method's statistics");
  }
  const size_t lags = robust ? static_cast<size_t>(AutocorrelationLags(s.options)) : 0;
  if (s.autocorrelation.size() != lags * n) {
    Inconsistent("autocorrelation is not num_sensors x its lags");
  }
  const int64_t refreshes =
      (s.updates + internal::kAutocorrelationEvery - 1) / internal::kAutocorrelationEvery;
  if (s.autocorrelation_count < 0 || s.autocorrelation_count > refreshes ||
      (!robust && s.autocorrelation_count != 0)) {
    Inconsistent("autocorrelation_count disagrees with updates");
  }
  // each refresh adds to each channel not flat in it a normalised
  // autocorrelation: 1 at lag 0, and at most L / (L - lag) in size
  // (Cauchy-Schwarz over the L - lag products)
  for (size_t c = 0; lags > 0 && c < n; ++c) {
    const double* a = s.autocorrelation.data() + c * lags;
    const double counted = a[0];  // the refreshes it was not flat in, to rounding
    if (!(counted >= -1e-9 &&
          counted <= static_cast<double>(s.autocorrelation_count) * (1.0 + 1e-9) + 1e-9 &&
          std::abs(counted - std::round(counted)) <= 1e-9 * (counted + 1.0))) {
      Inconsistent("autocorrelation out of range");
    }
    for (size_t k = 0; k < lags; ++k) {
      const double overlap =
          static_cast<double>(L) - static_cast<double>(k) * AutocorrelationStep(s.options);
      const double limit = counted * (static_cast<double>(L) / overlap) * (1.0 + 1e-9);
      if (!(std::abs(a[k]) <= limit)) Inconsistent("autocorrelation out of range");
    }
  }
  const size_t headings = s.options.ego_turn ? static_cast<size_t>(L) : 0;
  if (s.heading_ring.size() != headings || (!s.options.ego_turn && s.heading != 0.0)) {
    Inconsistent("heading_ring has the wrong size");
  }
  if (!std::isfinite(s.heading) ||
      !std::all_of(s.heading_ring.begin(), s.heading_ring.end(),
                   [](double v) { return std::isfinite(v); })) {
    Inconsistent("a heading is not finite");
  }
  // |dT| <= the searched lag (an angle: <= pi) and |R| <= 1, so their
  // averages are too (up to rounding)
  const double tdoa_limit =
      (s.options.ego_turn ? std::numbers::pi : s.options.searched_lag()) * (1.0 + 1e-9);
  const double correlation_limit = 1.0 + 1e-9;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      const size_t ij = i * n + j;
      const double f = s.tdoa_average[ij], r = s.correlation_average[ij];
      const int64_t count = s.valid_count[ij];
      if (count < 0 || count > s.updates || (i == j && count != 0)) {
        Inconsistent("valid_count out of range");
      }
      const int64_t parts = s.part_count[ij];
      const double part_mean = s.part_lag_mean[ij], part_spread = s.part_lag_spread[ij];
      if (parts < 0 || parts > s.updates || (i == j && parts != 0) ||
          !(part_mean >= 0.0 && part_mean <= s.options.searched_lag() * (1.0 + 1e-9)) ||
          !(part_spread >= 0.0 && part_spread <= s.options.searched_lag() * (1.0 + 1e-9)) ||
          (parts == 0 && (part_mean != 0.0 || part_spread != 0.0))) {
        Inconsistent("part statistics out of range");
      }
      if (!(f >= 0.0 && f <= s.options.max_lag * (1.0 + 1e-9)) || (i == j && f != 0.0)) {
        Inconsistent("tdoa_average out of range");
      }
      if (!(std::abs(r) <= correlation_limit) || (i == j && r != 0.0)) {
        Inconsistent("correlation_average out of range");
      }
      if (!robust) continue;
      if (f != 0.0 || r != 0.0) Inconsistent("the robust method keeps no eq. (7) averages");
      const double location = s.lag_location[ij], spread = s.lag_spread[ij];
      const double mean_r = s.correlation_mean[ij];
      if (!(location >= 0.0 && location <= tdoa_limit) || (count == 0 && location != 0.0)) {
        Inconsistent("lag_location out of range");
      }
      if (!(spread >= 0.0 && spread <= tdoa_limit) || (count == 0 && spread != 0.0)) {
        Inconsistent("lag_spread out of range");
      }
      if (!(std::abs(mean_r) <= correlation_limit) || (count == 0 && mean_r != 0.0)) {
        Inconsistent("correlation_mean out of range");
      }
      const int64_t edges = s.edge_count[ij], weak = s.weak_count[ij];
      if (edges < 0 || weak < 0 || count + edges + weak > s.updates ||
          (i == j && edges + weak != 0)) {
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
          evidence > RobustTuning().change_persistence ||
          evidence > count || (!s.options.follow_changes && (restarts != 0 || evidence != 0))) {
        Inconsistent("lag_age, restart_count or change_evidence out of range");
      }
    }
  }
}

// Brings one channel's buffer to a size where its statistics can neither
// overflow nor underflow, without changing any correlation (Pearson's is
// invariant to an offset and a positive scale):
// - a channel whose spread is tiny against its magnitude (a signal riding on
//   a large offset) has its first value subtracted, exactly (Sterbenz: the
//   values are within a factor 2 of it), or rounding would call it flat;
// - then it is scaled by the power of two that brings its largest |value|
//   into [0.5, 1), which is exact and commutes with rounding, so buffers of
//   ordinary size give the same bits as unscaled ones.
void ConditionChannel(double* x, int count) {
  double lo = x[0], hi = x[0], largest = 0.0;
  for (int k = 0; k < count; ++k) {
    lo = std::min(lo, x[k]);
    hi = std::max(hi, x[k]);
    largest = std::max(largest, std::abs(x[k]));
  }
  if (!(largest > 0.0)) return;
  if (hi - lo <= std::ldexp(largest, -20)) {
    const double offset = x[0];
    largest = 0.0;
    for (int k = 0; k < count; ++k) {
      x[k] -= offset;
      largest = std::max(largest, std::abs(x[k]));
    }
    if (!(largest > 0.0)) return;
  }
  const int shift = internal::NormalisingShift(largest);
  if (shift == 0) return;
  if (std::abs(shift) < 1000) {
    const double scale = std::ldexp(1.0, shift);
    for (int k = 0; k < count; ++k) x[k] *= scale;
  } else {  // 2^shift itself is not representable
    for (int k = 0; k < count; ++k) x[k] = std::ldexp(x[k], shift);
  }
}

// 1 - (1 - lambda)^count: the weight an EMA started at zero has accumulated.
double AccumulatedWeight(double lambda, int64_t count) {
  if (count <= 0) return 0.0;
  if (lambda >= 1.0) return 1.0;
  return -std::expm1(static_cast<double>(count) * std::log1p(-lambda));
}

}  // namespace

TdoaEstimator::TdoaEstimator(int num_sensors, const EstimatorOptions& options) {
  ThrowIfInvalid(options, num_sensors);
  state_.options = options;
  state_.options.mapper = ResolvedMapper(options);
  state_.num_sensors = num_sensors;
  const size_t nn = static_cast<size_t>(num_sensors) * num_sensors;
  state_.ring.assign(static_cast<size_t>(options.buffer_length()) * num_sensors, 0.0);
  state_.tdoa_average.assign(nn, 0.0);
  state_.correlation_average.assign(nn, 0.0);
  state_.valid_count.assign(nn, 0);
  state_.part_count.assign(nn, 0);
  state_.part_lag_mean.assign(nn, 0.0);
  state_.part_lag_spread.assign(nn, 0.0);
  if (options.method == EstimatorMethod::kRobust) {
    state_.lag_location.assign(nn, 0.0);
    state_.lag_spread.assign(nn, 0.0);
    state_.correlation_mean.assign(nn, 0.0);
    state_.edge_count.assign(nn, 0);
    state_.weak_count.assign(nn, 0);
    state_.recent_lag.assign(nn, 0.0);
    state_.lag_age.assign(nn, 0);
    state_.restart_count.assign(nn, 0);
    state_.change_evidence.assign(nn, 0);
    state_.autocorrelation.assign(
        static_cast<size_t>(AutocorrelationLags(options)) * state_.num_sensors, 0.0);
  }
  if (options.ego_turn) state_.heading_ring.assign(options.buffer_length(), 0.0);
  CreateStages();
}

void TdoaEstimator::CreateStages() {
  const EstimatorOptions& options = state_.options;
  lag_search_ = CreateLagSearch(options.backend, options.threads, state_.num_sensors);
  mapper_ = CreateMapper(options.mapper);
  ChooseScale();
}

void TdoaEstimator::ChooseScale() {
  const EstimatorOptions& options = state_.options;
  window_used_ = options.window;
  max_lag_used_ = options.max_lag;
  period_ = 0.0;
  if (options.method != EstimatorMethod::kRobust || state_.autocorrelation_count == 0) return;
  const internal::TimeScale scale = internal::ChooseTimeScale(
      state_.autocorrelation, state_.num_sensors, AutocorrelationStep(options), options.window,
      options.max_lag, options.largest_window(), options.searched_lag());
  window_used_ = scale.window;
  max_lag_used_ = scale.max_lag;
  period_ = scale.period;
}

TdoaEstimator::TdoaEstimator(EstimatorState state) : state_(std::move(state)) {
  ThrowIfInvalid(state_.options, state_.num_sensors);
  state_.options.mapper = ResolvedMapper(state_.options);
  CheckState(state_);
  CreateStages();
}

TdoaEstimator::~TdoaEstimator() = default;
TdoaEstimator::TdoaEstimator(TdoaEstimator&&) noexcept = default;
TdoaEstimator& TdoaEstimator::operator=(TdoaEstimator&&) noexcept = default;

bool TdoaEstimator::AddSample(std::span<const double> values) {
  if (state_.options.ego_turn) {
    throw std::invalid_argument(
        "AddSample: this estimator measures lags as turns (ego_turn): use AddSampleWithTurn");
  }
  return Add(values, 0.0);
}

bool TdoaEstimator::AddSampleWithTurn(std::span<const double> values, double turn) {
  if (!state_.options.ego_turn) {
    throw std::invalid_argument("AddSampleWithTurn: the options do not ask for ego_turn");
  }
  if (!std::isfinite(turn)) {
    throw std::invalid_argument("AddSampleWithTurn: the turn of sample " +
                                std::to_string(state_.samples_seen) + " is not finite");
  }
  return Add(values, turn);
}

bool TdoaEstimator::Add(std::span<const double> values, double turn) {
  const int n = state_.num_sensors;
  if (static_cast<int>(values.size()) != n) {
    throw std::invalid_argument("AddSample: expected " + std::to_string(n) + " values, got " +
                                std::to_string(values.size()));
  }
  // checked before anything is stored: one NaN would poison the averages for good
  for (int s = 0; s < n; ++s) {
    if (!std::isfinite(values[s])) {
      throw std::invalid_argument(
          "AddSample: sensor " + std::to_string(s) + " of sample " +
          std::to_string(state_.samples_seen) + " is " + (std::isnan(values[s]) ? "NaN" : "infinite") +
          " (sensors and samples count from 0); values must be finite");
    }
  }
  const int L = state_.options.buffer_length();
  std::copy(values.begin(), values.end(),
            state_.ring.begin() + static_cast<ptrdiff_t>(state_.ring_head) * n);
  if (state_.options.ego_turn) {
    state_.heading += turn;
    state_.heading_ring[state_.ring_head] = state_.heading;
  }
  state_.ring_head = (state_.ring_head + 1) % L;
  ++state_.samples_seen;
  if (state_.samples_seen >= L && (state_.samples_seen - L) % state_.options.stride == 0) {
    RunUpdate();
    return true;
  }
  return false;
}

int64_t TdoaEstimator::AddBlock(std::span<const double> rows) {
  const size_t n = state_.num_sensors;
  if (rows.size() % n != 0) {
    throw std::invalid_argument("AddBlock: size is not a multiple of the sensor count");
  }
  if (state_.options.ego_turn) {
    throw std::invalid_argument(
        "AddBlock: this estimator measures lags as turns (ego_turn): use AddSampleWithTurn");
  }
  int64_t updates = 0;
  for (size_t offset = 0; offset < rows.size(); offset += n) {
    updates += AddSample(rows.subspan(offset, n)) ? 1 : 0;
  }
  return updates;
}

void TdoaEstimator::RunUpdate() {
  const int n = state_.num_sensors;
  const int L = state_.options.buffer_length();
  const bool robust = state_.options.method == EstimatorMethod::kRobust;
  if (robust && state_.updates % internal::kAutocorrelationEvery == 0) {
    history_.resize(static_cast<size_t>(n) * L);
    for (int k = 0; k < L; ++k) {
      const double* row = state_.ring.data() + static_cast<size_t>((state_.ring_head + k) % L) * n;
      for (int c = 0; c < n; ++c) history_[static_cast<size_t>(c) * L + k] = row[c];
    }
    if (internal::AddAutocorrelation(history_.data(), n, L, AutocorrelationStep(state_.options),
                                     &state_.autocorrelation)) {
      ++state_.autocorrelation_count;
    }
    ChooseScale();
  }
  // the newest w + 2T samples of the ring, oldest first (for the paper's
  // method the whole ring, from the slot about to be overwritten)
  const int w = window_used_, T = max_lag_used_;
  const int length = w + 2 * T, skip = L - length;
  windows_.num_sensors = n;
  windows_.window = w;
  windows_.max_lag = T;
  windows_.samples.resize(static_cast<size_t>(n) * length);
  for (int k = 0; k < length; ++k) {
    const double* row =
        state_.ring.data() + static_cast<size_t>((state_.ring_head + skip + k) % L) * n;
    for (int c = 0; c < n; ++c) windows_.samples[static_cast<size_t>(c) * length + k] = row[c];
  }
  for (int c = 0; c < n; ++c) {
    ConditionChannel(windows_.samples.data() + static_cast<size_t>(c) * length, length);
  }
  lag_search_->Search(windows_, &last_);
  if (robust) {
    UpdateRobustPairs(T, skip);
  } else {
    UpdatePaperAverages();
  }
  UpdatePartStatistics();
  ++state_.updates;
}

void TdoaEstimator::UpdatePartStatistics() {
  // every measured lag, whatever the method makes of it: the same statistic
  // for both methods (its running mean as the robust method's, unclipped)
  const int n = state_.num_sensors;
  const double lambda = state_.options.rate;
  for (size_t ij = 0; ij < static_cast<size_t>(n) * n; ++ij) {
    if (!last_.valid[ij] || ij % (static_cast<size_t>(n) + 1) == 0) continue;
    const double x = std::abs(static_cast<double>(last_.tdoa[ij]));
    int64_t& count = state_.part_count[ij];
    double& mean = state_.part_lag_mean[ij];
    double& spread = state_.part_lag_spread[ij];
    if (count == 0) {
      mean = x;
    } else {
      const double rate = std::max(1.0 / static_cast<double>(count + 1), lambda);
      spread += rate * (std::abs(x - mean) - spread);
      mean += rate * (x - mean);
    }
    ++count;
  }
}

void TdoaEstimator::UpdatePaperAverages() {
  // eq. (7) on |dT| and on R, per ordered pair, where the pair was measured
  const int n = state_.num_sensors;
  const double lambda = state_.options.rate;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j;
      if (i == j || !last_.valid[ij]) continue;
      state_.tdoa_average[ij] =
          (1.0 - lambda) * state_.tdoa_average[ij] + lambda * std::abs(last_.tdoa[ij]);
      state_.correlation_average[ij] =
          (1.0 - lambda) * state_.correlation_average[ij] + lambda * last_.peak_correlation[ij];
      ++state_.valid_count[ij];
    }
  }
}

namespace {

// n x n dissimilarities with no pair known yet.
Dissimilarities NoneKnown(int n) {
  const size_t nn = static_cast<size_t>(n) * n;
  Dissimilarities d;
  d.num_sensors = n;
  d.values = Matrix(n, n);
  d.weights.assign(nn, 0.0);
  d.known.assign(nn, 0);
  return d;
}

}  // namespace

void TdoaEstimator::UpdateRobustPairs(int max_lag, int skip) {
  const int n = state_.num_sensors;
  const RobustTuning tuning;
  const double lambda = state_.options.rate;
  // ego-motion: a lag as the angle turned between the two windows' middles
  // (slot k of the searched samples is ring slot ring_head + skip + k)
  const bool ego = state_.options.ego_turn;
  const bool follow_changes = state_.options.follow_changes;
  const int L = state_.options.buffer_length(), w = window_used_;
  auto heading_at = [&](int k) {
    return state_.heading_ring[static_cast<size_t>((state_.ring_head + skip + k) % L)];
  };
  double spread_floor = tuning.spread_floor;
  if (ego) {  // half a sample's worth of turning
    const int length = w + 2 * max_lag;
    spread_floor *= std::abs(heading_at(length - 1) - heading_at(0)) / std::max(1, length - 1);
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j;
      if (i == j || !last_.valid[ij]) continue;
      // on the edge: the lag is at least T, its size unknown
      if (max_lag > 0 && std::abs(last_.tdoa[ij]) == max_lag) {
        ++state_.edge_count[ij];
        continue;
      }
      if (last_.peak_correlation[ij] < tuning.min_correlation) {
        ++state_.weak_count[ij];
        continue;
      }
      const double x =
          ego ? std::abs(std::remainder(heading_at(max_lag + w / 2) -
                                            heading_at(max_lag - last_.tdoa[ij] + w / 2),
                                        2.0 * std::numbers::pi))
              : std::abs(last_.tdoa[ij]);
      const int64_t count = state_.valid_count[ij];
      int64_t& age = state_.lag_age[ij];
      double& location = state_.lag_location[ij];
      double& spread = state_.lag_spread[ij];
      double& recent = state_.recent_lag[ij];
      // a running mean over the first 1 / lambda updates (since the last
      // restart), eq. (7)'s rate after
      const double rate = std::max(1.0 / static_cast<double>(age + 1), lambda);
      const double limit = tuning.clip * std::max(spread, spread_floor);
      double deviation = x - location;
      if (age >= tuning.warmup) deviation = std::clamp(deviation, -limit, limit);
      if (count == 0) {
        location = recent = x;
      } else {
        location += rate * deviation;
        spread += rate * (std::abs(deviation) - spread);
        const double recent_limit = tuning.recent_clip * std::max(spread, spread_floor);
        recent += tuning.recent_rate * (count >= tuning.warmup
                                            ? std::clamp(x - recent, -recent_limit, recent_limit)
                                            : x - recent);
      }
      // the innovation test: recent lags far from the location are a change
      // of the body, not noise (noise keeps them within about one spread)
      ++age;
      int64_t& evidence = state_.change_evidence[ij];
      const bool changed =
          follow_changes && age > tuning.test_from_age &&
          std::abs(recent - location) > tuning.change_threshold * std::max(spread, spread_floor);
      evidence = std::clamp<int64_t>(evidence + (changed ? 1 : -1), 0, tuning.change_persistence);
      state_.correlation_mean[ij] +=
          std::max(1.0 / static_cast<double>(count + 1), lambda) *
          (last_.peak_correlation[ij] - state_.correlation_mean[ij]);
      ++state_.valid_count[ij];
    }
  }
  if (follow_changes) RestartChangedSensors();
}

void TdoaEstimator::RestartChangedSensors() {
  // A sensor whose pairs changed, half of them or more, while the pairs
  // without it held: it moved on the body (or its part did), so all its
  // pairs start afresh. A change of the motion instead changes most pairs at
  // once, and their long averages are what the schema wants.
  const int n = state_.num_sensors;
  const RobustTuning tuning;
  auto flagged = [&](size_t e) { return state_.change_evidence[e] >= tuning.change_persistence; };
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
  if (others > 0 && others_flagged * tuning.steady_share > others) return;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j;
      if (i == j || !(moved[static_cast<size_t>(i)] || moved[static_cast<size_t>(j)]) ||
          state_.valid_count[ij] == 0) {
        continue;
      }
      state_.lag_location[ij] = state_.recent_lag[ij];
      state_.lag_age[ij] = std::min<int64_t>(state_.lag_age[ij], tuning.restart_age);
      state_.change_evidence[ij] = 0;
      ++state_.restart_count[ij];
    }
  }
}

Dissimilarities TdoaEstimator::RobustDissimilarities() const {
  const int n = state_.num_sensors;
  const RobustTuning tuning;
  Dissimilarities d = NoneKnown(n);
  const double updates = static_cast<double>(state_.updates);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j, ji = static_cast<size_t>(j) * n + i;
      const double count = static_cast<double>(state_.valid_count[ij] + state_.valid_count[ji]);
      if (count == 0.0 || count < tuning.min_measured * 2.0 * updates) continue;
      double value = 0.0, correlation = 0.0;
      for (size_t e : {ij, ji}) {
        const double share = static_cast<double>(state_.valid_count[e]) / count;
        value += share * state_.lag_location[e];
        correlation += share * state_.correlation_mean[e];
      }
      // ego-motion: the angle between two facing directions, as the chord of a unit circle
      if (state_.options.ego_turn) {
        value = 2.0 * std::sin(0.5 * std::min(value, std::numbers::pi));
      }
      // how often the pair is measured and how well it correlates; and D^2,
      // as classical MDS weighs pairs (through squared dissimilarities): a
      // short pair's |dT| is the least sure, folded noise lifting it
      const double measured = count / (2.0 * updates);
      double weight = measured * std::max(correlation, 0.0) * value * value;
      // a pair that restarted after a change has averaged only its lags since
      const double age = static_cast<double>(state_.lag_age[ij] + state_.lag_age[ji]);
      if (age < count) weight *= age / count;
      d.values(i, j) = d.values(j, i) = value;
      d.weights[ij] = d.weights[ji] = weight;
      d.known[ij] = d.known[ji] = weight > 0.0;
    }
  }
  return d;
}

Dissimilarities TdoaEstimator::CurrentDissimilarities() const {
  if (state_.options.method == EstimatorMethod::kRobust) return RobustDissimilarities();
  const int n = state_.num_sensors;
  const double lambda = state_.options.rate;
  Dissimilarities d = NoneKnown(n);
  // c of the last count seen: most pairs share one count (measured in every
  // update), and at thousands of sensors the n^2 expm1/log1p calls would cost
  // more than the mapping
  int64_t cached_count = -1;
  double cached_weight = 0.0;
  auto weight_of = [&](int64_t count) {
    if (count != cached_count) cached_count = count, cached_weight = AccumulatedWeight(lambda, count);
    return cached_weight;
  };
  // symmetrised, bias-corrected |TDOA|: the two ordered pairs' averages
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j, ji = static_cast<size_t>(j) * n + i;
      double sum = 0.0;
      int terms = 0;
      for (size_t e : {ij, ji}) {
        const double weight = weight_of(state_.valid_count[e]);
        if (weight > 0.0) {
          sum += state_.tdoa_average[e] / weight;
          ++terms;
        }
      }
      if (terms == 0) continue;
      d.values(i, j) = d.values(j, i) = sum / terms;
      d.weights[ij] = d.weights[ji] =
          static_cast<double>(state_.valid_count[ij] + state_.valid_count[ji]);
      d.known[ij] = d.known[ji] = 1;
    }
  }
  return d;
}

Snapshot TdoaEstimator::TakeSnapshot() const {
  const int n = state_.num_sensors;
  Snapshot snapshot;
  snapshot.num_sensors = n;
  snapshot.samples_seen = state_.samples_seen;
  snapshot.updates = state_.updates;
  snapshot.valid_count = state_.valid_count;
  const bool robust = state_.options.method == EstimatorMethod::kRobust;
  // copied once each (not zeroed first): at thousands of sensors these n x n
  // copies are a good part of a snapshot
  snapshot.tdoa_average.rows = snapshot.tdoa_average.cols = n;
  snapshot.tdoa_average.data = robust ? state_.lag_location : state_.tdoa_average;
  snapshot.correlation_average.rows = snapshot.correlation_average.cols = n;
  snapshot.correlation_average.data = robust ? state_.correlation_mean : state_.correlation_average;
  snapshot.dissimilarities = CurrentDissimilarities();
  snapshot.window_used = window_used_;
  snapshot.max_lag_used = max_lag_used_;
  snapshot.period = period_;
  MappingResult mapping = mapper_->Map(snapshot.dissimilarities, state_.options.dim);
  snapshot.status = mapping.status;
  snapshot.message = std::move(mapping.message);
  snapshot.positions = std::move(mapping.positions);
  snapshot.unmeasured_sensors = std::move(mapping.isolated_sensors);
  if (robust && state_.options.follow_changes) snapshot.restart_count = state_.restart_count;
  return snapshot;
}

Matrix TdoaEstimator::Positions() const { return TakeSnapshot().positions; }

Matrix TdoaEstimator::LagSpread() const {
  // the measured orders' mean; a pair never measured (NaN until the end) is
  // no evidence of a rigid link, so it gets the largest spread measured
  const int n = state_.num_sensors;
  Matrix spread(n, n);
  double largest = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j, ji = static_cast<size_t>(j) * n + i;
      double sum = 0.0;
      int orders = 0;
      for (size_t e : {ij, ji}) {
        if (state_.part_count[e] > 0) sum += state_.part_lag_spread[e], ++orders;
      }
      const double value = orders > 0 ? sum / orders : NAN;
      spread(i, j) = spread(j, i) = value;
      if (orders > 0) largest = std::max(largest, value);
    }
  }
  for (double& v : spread.data) {
    if (std::isnan(v)) v = largest;
  }
  return spread;
}

}  // namespace bodyschema
