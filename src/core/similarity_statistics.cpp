// The signal-similarity sensor map's statistics (docs/method.md, "The
// similarity map"): running sums of the smoothed signals and their
// products, so memory stays flat however long the recording; a pair's
// dissimilarity sqrt(1 - r), r their Pearson correlation.
#include <algorithm>
#include <cmath>

#include "core/activation_statistics.hpp"
#include "core/pair_statistics.hpp"

namespace bodyschema::internal {
namespace {

// a signal whose variance is below this share of its mean square (about the
// shift) is flat: rounding, not a signal
constexpr double kFlatShare = 1e-12;

class SimilarityStatistics final : public PairStatistics {
 public:
  void AddSample(EstimatorState* state) override;
  void Settle(EstimatorState* state) override {
    similarity_products_.AddTo(state->similarity_products.data());
    scratch_.activity.AddTo(state->activity_products.data());
  }
  // never called: the similarity method searches no lags (RunUpdate)
  void Update(const MeasuredUpdate& /*update*/, EstimatorState* /*state*/) const override {}
  Dissimilarities CurrentDissimilarities(const EstimatorState& state) const override;
  Dissimilarities SnapshotDissimilarities(const EstimatorState& state,
                                          const Matrix& correlation) const override {
    return FromCorrelations(correlation, static_cast<double>(state.similarity_count));
  }
  void SnapshotStatistics(const EstimatorState& state, Matrix* lag,
                          Matrix* correlation) const override;
  void Check(const EstimatorState& state) const override;
  // Pearson's r of every pair (n x n, 1 on the diagonal): of their
  // activity for two event-like sensors, else of their readings; and which
  // sensors are flat or at rest (0 for a pair with one).
  Matrix Correlations(const EstimatorState& state, std::vector<char>* flat) const;
  // sqrt(1 - r) of Correlations' r over `count` samples, for every pair of
  // sensors neither flat nor at rest (those with r = 0 on the diagonal).
  static Dissimilarities FromCorrelations(const Matrix& r, double count);

 private:
  SampleScratch scratch_;                // AddSample's: no allocation per sample
  PendingProducts similarity_products_;  // the products that wait (Settle)
  RestLevels rest_;                      // derived from the state's blocks, kept between them
};

void SimilarityStatistics::AddSample(EstimatorState* state) {
  const int n = state->num_sensors, smoothing = state->options.smoothing;
  if (state->samples_seen < smoothing) return;
  const int L = state->options.buffer_length();
  // the newest `smoothing` samples end at the slot before ring_head
  std::vector<double>& y = scratch_.values;
  y.assign(static_cast<size_t>(n), 0.0);
  for (int k = 1; k <= smoothing; ++k) {
    const double* row =
        state->ring.data() + static_cast<size_t>((state->ring_head - k + L) % L) * n;
    for (int c = 0; c < n; ++c) y[c] += row[c];
  }
  for (int c = 0; c < n; ++c) y[c] /= smoothing;
  ShiftSample(y, state->similarity_count == 0, state->similarity_shift.data(),
              state->similarity_sum.data());
  similarity_products_.Add(y, state->similarity_products.data());
  ++state->similarity_count;
  AddActivationSample(state, &rest_, &scratch_);
}

}  // namespace

namespace {

// Each sensor's mean and standard deviation from the sums (0 for a flat
// one, marked in `flat`; every sensor flat with no sample).
struct SumMoments {
  std::vector<double> mean, deviation;
};

SumMoments MomentsFromSums(int n, double count, const std::vector<double>& sum,
                           const std::vector<double>& products, std::vector<char>* flat) {
  flat->assign(static_cast<size_t>(n), 1);
  SumMoments m{std::vector<double>(n), std::vector<double>(n)};
  if (count == 0.0) return m;
  for (int i = 0; i < n; ++i) {
    m.mean[i] = sum[i] / count;
    const double square = products[static_cast<size_t>(i) * n + i] / count;
    const double variance = square - m.mean[i] * m.mean[i];
    (*flat)[i] = !(variance > kFlatShare * square);
    m.deviation[i] = (*flat)[i] ? 0.0 : std::sqrt(variance);
  }
  return m;
}

// Pearson's r of sensors i < j, neither flat.
double PairCorrelation(const SumMoments& m, double count, const std::vector<double>& products,
                       int n, int i, int j) {
  const double covariance =
      products[static_cast<size_t>(i) * n + j] / count - m.mean[i] * m.mean[j];
  return std::clamp(covariance / (m.deviation[i] * m.deviation[j]), -1.0, 1.0);
}

}  // namespace

Matrix CorrelationsFromSums(int n, double count, const std::vector<double>& sum,
                            const std::vector<double>& products, std::vector<char>* flat) {
  Matrix r(n, n);
  const SumMoments m = MomentsFromSums(n, count, sum, products, flat);
  if (count == 0.0) return r;
  for (int i = 0; i < n; ++i) {
    r(i, i) = (*flat)[i] ? 0.0 : 1.0;
    for (int j = i + 1; j < n; ++j) {
      if ((*flat)[i] || (*flat)[j]) continue;
      r(i, j) = r(j, i) = PairCorrelation(m, count, products, n, i, j);
    }
  }
  return r;
}

namespace {

Matrix SimilarityStatistics::Correlations(const EstimatorState& state,
                                          std::vector<char>* flat) const {
  const int n = state.num_sensors;
  Matrix r = CorrelationsFromSums(n, static_cast<double>(state.similarity_count),
                                  state.similarity_sum, state.similarity_products, flat);
  // two event-like sensors: how alike their activity is, not their
  // readings; a sensor that only ever read noise at rest: unmeasured
  const std::vector<SensorActivity> kinds = ClassifySensors(state);
  if (std::all_of(kinds.begin(), kinds.end(),
                  [](SensorActivity k) { return k == SensorActivity::kContinuous; })) {
    return r;
  }
  // the activity's r of the event-like pairs only, as CorrelationsFromSums
  // would give it (no second n x n matrix)
  std::vector<char> inactive;
  const double count = static_cast<double>(state.activity_count);
  const SumMoments activity =
      MomentsFromSums(n, count, state.activity_sum, state.activity_products, &inactive);
  auto event_like = [&](int i) { return kinds[i] == SensorActivity::kEventLike && !inactive[i]; };
  for (int i = 0; i < n; ++i) {
    if (!event_like(i)) continue;
    for (int j = i + 1; j < n; ++j) {
      if (event_like(j)) {
        r(i, j) = r(j, i) = PairCorrelation(activity, count, state.activity_products, n, i, j);
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    if (kinds[i] != SensorActivity::kAtRest) continue;
    (*flat)[i] = 1;  // as a flat sensor's: no pair, 0 in r
    for (int j = 0; j < n; ++j) r(i, j) = r(j, i) = 0.0;
  }
  return r;
}

Dissimilarities SimilarityStatistics::CurrentDissimilarities(const EstimatorState& state) const {
  std::vector<char> flat;
  return FromCorrelations(Correlations(state, &flat), static_cast<double>(state.similarity_count));
}

Dissimilarities SimilarityStatistics::FromCorrelations(const Matrix& r, double count) {
  const int n = r.rows;
  Dissimilarities d = NoneKnown(n);
  for (int i = 0; i < n; ++i) {
    if (r(i, i) == 0.0) continue;  // flat, or at rest
    for (int j = i + 1; j < n; ++j) {
      if (r(j, j) == 0.0) continue;
      const size_t ij = static_cast<size_t>(i) * n + j, ji = static_cast<size_t>(j) * n + i;
      d.values(i, j) = d.values(j, i) = std::sqrt(1.0 - r(i, j));
      d.weights[ij] = d.weights[ji] = count;
      d.known[ij] = d.known[ji] = 1;
    }
  }
  return d;
}

void SimilarityStatistics::SnapshotStatistics(const EstimatorState& state, Matrix* lag,
                                              Matrix* correlation) const {
  // no lags (it searches none: empty), and the signals' correlations
  *lag = Matrix();
  std::vector<char> flat;
  *correlation = Correlations(state, &flat);
}

// (it keeps no eq. (7) averages nor counts: their arrays are empty, which
// the layout checked)
void SimilarityStatistics::Check(const EstimatorState& s) const { CheckSimilaritySums(s); }

}  // namespace

void CheckSimilaritySums(const EstimatorState& s) {
  const size_t n = s.num_sensors;
  const int64_t expected = std::max<int64_t>(0, s.samples_seen - s.options.smoothing + 1);
  if (s.similarity_count != expected) Inconsistent("similarity_count disagrees with samples_seen");
  auto finite = [](double v) { return std::isfinite(v); };
  if (!std::all_of(s.similarity_shift.begin(), s.similarity_shift.end(), finite) ||
      !std::all_of(s.similarity_sum.begin(), s.similarity_sum.end(), finite) ||
      !std::all_of(s.similarity_products.begin(), s.similarity_products.end(), finite)) {
    Inconsistent("a similarity sum is not finite");
  }
  for (size_t i = 0; i < n; ++i) {
    const double square_i = s.similarity_products[i * n + i];
    if (!(square_i >= 0.0) || (expected == 0 && (square_i != 0.0 || s.similarity_shift[i] != 0.0 ||
                                                 s.similarity_sum[i] != 0.0))) {
      Inconsistent("similarity sums out of range");
    }
    for (size_t j = 0; j < n; ++j) {
      const double p = s.similarity_products[i * n + j];
      // below the diagonal nothing; above it Cauchy-Schwarz
      const double bound = std::sqrt(square_i * s.similarity_products[j * n + j]) * (1.0 + 1e-9);
      if ((j < i && p != 0.0) || (j > i && !(std::abs(p) <= bound + 1e-300))) {
        Inconsistent("similarity_products out of range");
      }
    }
  }
  CheckActivationStatistics(s);
}

Matrix SimilarityCorrelations(const EstimatorState& state) {
  std::vector<char> flat;
  return SimilarityStatistics().Correlations(state, &flat);
}

std::unique_ptr<PairStatistics> CreateSimilarityStatistics() {
  return std::make_unique<SimilarityStatistics>();
}

}  // namespace bodyschema::internal
