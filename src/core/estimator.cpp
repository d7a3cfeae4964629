// Streaming estimator: ring buffer, SEM every stride samples, EMA (eq. 7),
// classical MDS on request.
#include "bodyschema/estimator.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bodyschema/mds.hpp"

namespace bodyschema {

EstimatorOptions EstimatorOptions::Khepera() {
  EstimatorOptions options;
  options.window = 60;
  options.max_lag = 90;
  options.stride = 10;
  options.rate = 0.001;
  options.dim = 2;
  return options;
}

EstimatorOptions EstimatorOptions::Quadruped() {
  EstimatorOptions options;
  options.window = 80;
  options.max_lag = 200;
  options.stride = 10;
  options.rate = 0.001;
  options.dim = 3;
  return options;
}

std::optional<OptionError> ValidateOptions(const EstimatorOptions& options,
                                           int num_sensors) {
  auto fail = [](const char* field, const std::string& message) {
    return std::optional<OptionError>(OptionError{field, message});
  };
  if (options.window < 2) {
    return fail("window", "window " + std::to_string(options.window) + " must be >= 2");
  }
  if (options.max_lag < 0) {
    return fail("max_lag", "max_lag " + std::to_string(options.max_lag) + " must be >= 0");
  }
  if (options.stride < 1) {
    return fail("stride", "stride " + std::to_string(options.stride) + " must be >= 1");
  }
  // written so that NaN fails too
  if (!(options.rate > 0.0 && options.rate <= 1.0)) {
    std::ostringstream value;
    value << options.rate;
    return fail("rate", "rate " + value.str() + " must satisfy 0 < rate <= 1");
  }
  if (options.dim < 1 || options.dim > 3) {
    return fail("dim", "dim " + std::to_string(options.dim) + " must be 1, 2 or 3");
  }
  if (num_sensors < options.dim + 1) {
    return fail("num_sensors", std::to_string(num_sensors) + " sensors are too few for dim " +
                                   std::to_string(options.dim) + " (need at least " +
                                   std::to_string(options.dim + 1) + ")");
  }
  // a buffer of more than 2^26 samples is surely a mistake (and near int's range)
  constexpr int64_t kMaxBuffer = int64_t{1} << 26;
  if (static_cast<int64_t>(options.window) + 2 * static_cast<int64_t>(options.max_lag) >
      kMaxBuffer) {
    return fail(options.window > kMaxBuffer / 2 ? "window" : "max_lag",
                "window + 2 * max_lag must be at most 67108864 samples");
  }
  return std::nullopt;
}

namespace {

void ThrowIfInvalid(const EstimatorOptions& options, int num_sensors) {
  if (auto error = ValidateOptions(options, num_sensors)) {
    throw std::invalid_argument(error->message);
  }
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
  lag_search_ = CreateLagSearch(options.backend);
}

TdoaEstimator::TdoaEstimator(EstimatorState state) : state_(std::move(state)) {
  ThrowIfInvalid(state_.options, state_.num_sensors);
  const size_t n = state_.num_sensors, nn = n * n;
  const int L = state_.options.buffer_length();
  if (state_.ring.size() != static_cast<size_t>(L) * n || state_.ring_head < 0 ||
      state_.ring_head >= L || state_.samples_seen < 0 || state_.updates < 0 ||
      state_.tdoa_average.size() != nn || state_.correlation_average.size() != nn ||
      state_.valid_count.size() != nn) {
    throw std::invalid_argument("estimator state has inconsistent sizes");
  }
  lag_search_ = CreateLagSearch(state_.options.backend);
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

int TdoaEstimator::AddBlock(std::span<const double> rows) {
  const size_t n = state_.num_sensors;
  if (rows.size() % n != 0) {
    throw std::invalid_argument("AddBlock: size is not a multiple of the sensor count");
  }
  int updates = 0;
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

namespace {

// 1 - (1 - lambda)^count: the weight an EMA started at zero has accumulated.
double AccumulatedWeight(double lambda, int64_t count) {
  if (count <= 0) return 0.0;
  if (lambda >= 1.0) return 1.0;
  return -std::expm1(static_cast<double>(count) * std::log1p(-lambda));
}

}  // namespace

Snapshot TdoaEstimator::TakeSnapshot(bool with_positions) const {
  const int n = state_.num_sensors;
  const double lambda = state_.options.rate;
  Snapshot snapshot;
  snapshot.num_sensors = n;
  snapshot.samples_seen = state_.samples_seen;
  snapshot.updates = state_.updates;
  snapshot.tdoa_average = Matrix(n, n);
  snapshot.correlation_average = Matrix(n, n);
  snapshot.dissimilarity = Matrix(n, n);
  snapshot.valid_count = state_.valid_count;
  snapshot.tdoa_average.data = state_.tdoa_average;
  snapshot.correlation_average.data = state_.correlation_average;

  // symmetrised, bias-corrected |TDOA|: the two ordered pairs' averages
  std::vector<unsigned char> known(static_cast<size_t>(n) * n, 0);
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
      snapshot.dissimilarity(i, j) = snapshot.dissimilarity(j, i) = sum / terms;
      known[ij] = known[ji] = 1;
    }
  }
  if (with_positions) {
    snapshot.positions = ClassicalMdsWithGaps(snapshot.dissimilarity, known,
                                              state_.options.dim, &snapshot.unmeasured_sensors);
  } else {
    for (int i = 0; i < n; ++i) {
      bool any = false;
      for (int j = 0; j < n; ++j) any = any || known[static_cast<size_t>(i) * n + j];
      if (!any) snapshot.unmeasured_sensors.push_back(i);
    }
  }
  return snapshot;
}

Matrix TdoaEstimator::Positions() const { return TakeSnapshot(true).positions; }

}  // namespace bodyschema
