// Streaming estimator: ring buffer, SEM every stride samples, EMA (eq. 7),
// the mapping stage on request.
#include "bodyschema/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/scaling.hpp"

namespace bodyschema {
namespace {

void ThrowIfInvalid(const EstimatorOptions& options, int num_sensors) {
  if (auto error = options.Validate()) throw *error;
  if (auto error = options.ValidateFor(num_sensors)) throw *error;
}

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
  if (s.samples_seen < 0) Inconsistent("samples_seen is negative");
  if (s.ring_head != s.samples_seen % L) Inconsistent("ring_head disagrees with samples_seen");
  const int64_t expected_updates =
      s.samples_seen >= L ? (s.samples_seen - L) / s.options.stride + 1 : 0;
  if (s.updates != expected_updates) Inconsistent("updates disagrees with samples_seen");
  if (!std::all_of(s.ring.begin(), s.ring.end(), [](double v) { return std::isfinite(v); })) {
    Inconsistent("ring holds a value that is not finite");
  }
  // |dT| <= T and |R| <= 1, so their zero-start averages are too (up to rounding)
  const double tdoa_limit = s.options.max_lag * (1.0 + 1e-9), correlation_limit = 1.0 + 1e-9;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      const size_t ij = i * n + j;
      const double f = s.tdoa_average[ij], r = s.correlation_average[ij];
      const int64_t count = s.valid_count[ij];
      if (count < 0 || count > s.updates || (i == j && count != 0)) {
        Inconsistent("valid_count out of range");
      }
      if (!(f >= 0.0 && f <= tdoa_limit) || (i == j && f != 0.0)) {
        Inconsistent("tdoa_average out of range");
      }
      if (!(std::abs(r) <= correlation_limit) || (i == j && r != 0.0)) {
        Inconsistent("correlation_average out of range");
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
  state_.num_sensors = num_sensors;
  const size_t nn = static_cast<size_t>(num_sensors) * num_sensors;
  state_.ring.assign(static_cast<size_t>(options.buffer_length()) * num_sensors, 0.0);
  state_.tdoa_average.assign(nn, 0.0);
  state_.correlation_average.assign(nn, 0.0);
  state_.valid_count.assign(nn, 0);
  lag_search_ = CreateLagSearch(options.backend, options.threads);
  mapper_ = CreateMapper(options.mapper);
}

TdoaEstimator::TdoaEstimator(EstimatorState state) : state_(std::move(state)) {
  ThrowIfInvalid(state_.options, state_.num_sensors);
  CheckState(state_);
  lag_search_ = CreateLagSearch(state_.options.backend, state_.options.threads);
  mapper_ = CreateMapper(state_.options.mapper);
}

TdoaEstimator::~TdoaEstimator() = default;
TdoaEstimator::TdoaEstimator(TdoaEstimator&&) noexcept = default;
TdoaEstimator& TdoaEstimator::operator=(TdoaEstimator&&) noexcept = default;

bool TdoaEstimator::AddSample(std::span<const double> values) {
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
  int64_t updates = 0;
  for (size_t offset = 0; offset < rows.size(); offset += n) {
    updates += AddSample(rows.subspan(offset, n)) ? 1 : 0;
  }
  return updates;
}

void TdoaEstimator::RunUpdate() {
  const int n = state_.num_sensors;
  const int L = state_.options.buffer_length();
  // unroll the ring, oldest sample first (the slot about to be overwritten)
  windows_.num_sensors = n;
  windows_.window = state_.options.window;
  windows_.max_lag = state_.options.max_lag;
  windows_.samples.resize(static_cast<size_t>(n) * L);
  for (int k = 0; k < L; ++k) {
    const double* row = state_.ring.data() + static_cast<size_t>((state_.ring_head + k) % L) * n;
    for (int c = 0; c < n; ++c) windows_.samples[static_cast<size_t>(c) * L + k] = row[c];
  }
  for (int c = 0; c < n; ++c) ConditionChannel(windows_.samples.data() + static_cast<size_t>(c) * L, L);
  lag_search_->Search(windows_, &last_);

  // eq. (7) on |dT| and on R, per ordered pair, where the pair was measured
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
  ++state_.updates;
}

Dissimilarities TdoaEstimator::CurrentDissimilarities() const {
  const int n = state_.num_sensors;
  const double lambda = state_.options.rate;
  const size_t nn = static_cast<size_t>(n) * n;
  Dissimilarities d;
  d.num_sensors = n;
  d.values = Matrix(n, n);
  d.weights.assign(nn, 0.0);
  d.known.assign(nn, 0);
  // symmetrised, bias-corrected |TDOA|: the two ordered pairs' averages
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j, ji = static_cast<size_t>(j) * n + i;
      double sum = 0.0;
      int terms = 0;
      for (size_t e : {ij, ji}) {
        const double weight = AccumulatedWeight(lambda, state_.valid_count[e]);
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
  snapshot.tdoa_average = Matrix(n, n);
  snapshot.correlation_average = Matrix(n, n);
  snapshot.valid_count = state_.valid_count;
  snapshot.tdoa_average.data = state_.tdoa_average;
  snapshot.correlation_average.data = state_.correlation_average;
  snapshot.dissimilarities = CurrentDissimilarities();
  MappingResult mapping = mapper_->Map(snapshot.dissimilarities, state_.options.dim);
  snapshot.status = mapping.status;
  snapshot.message = std::move(mapping.message);
  snapshot.positions = std::move(mapping.positions);
  snapshot.unmeasured_sensors = std::move(mapping.isolated_sensors);
  return snapshot;
}

Matrix TdoaEstimator::Positions() const { return TakeSnapshot().positions; }

}  // namespace bodyschema
