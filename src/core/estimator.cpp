// The streaming estimator: the loop that runs its stages. Each sample goes
// into the ring; every `stride` samples an update chooses the time scale,
// searches the lags (the SEM, eqs. 1-6) and hands them to the method's pair
// statistics (eq. 7, or the robust method's) and to the part statistics; a
// snapshot maps the statistics' dissimilarities.
#include "bodyschema/estimator.hpp"

#include <cmath>
#include <stdexcept>

#include "core/activation_statistics.hpp"
#include "core/candidate_search.hpp"
#include "core/lag_diagnostics.hpp"
#include "core/pair_statistics.hpp"
#include "core/part_statistics.hpp"
#include "core/sample_ring.hpp"
#include "core/time_scale.hpp"

namespace bodyschema {
namespace {

void ThrowIfInvalid(const EstimatorOptions& options, int num_sensors) {
  if (auto error = options.Problem()) throw *error;
  if (auto error = options.ProblemFor(num_sensors)) throw *error;
}

std::unique_ptr<internal::PairStatistics> CreatePairStatistics(EstimatorMethod method) {
  switch (method) {
    case EstimatorMethod::kPaper: return internal::CreatePaperStatistics();
    case EstimatorMethod::kRobust: return internal::CreateRobustStatistics();
    case EstimatorMethod::kSimilarity: return internal::CreateSimilarityStatistics();
    case EstimatorMethod::kFused: return internal::CreateFusedStatistics();
  }
  throw std::invalid_argument("unknown estimator method");
}

}  // namespace

TdoaEstimator::TdoaEstimator(int num_sensors, const EstimatorOptions& options) {
  ThrowIfInvalid(options, num_sensors);
  state_.options = options;
  state_.options.activity_window = ResolvedActivityWindow(options);
  state_.options.smoothing = ResolvedSmoothing(options);
  state_.options.nearest_pairs = ResolvedNearestPairs(options, num_sensors);
  state_.options.mapper = ResolvedMapper(state_.options);
  state_.num_sensors = num_sensors;
  AllocateState(&state_);
  CreateStages();
}

TdoaEstimator::TdoaEstimator(EstimatorState state) : state_(std::move(state)) {
  ThrowIfInvalid(state_.options, state_.num_sensors);
  // a saved window of 0 is chosen at the first block, as a fresh one's
  state_.options.smoothing = ResolvedSmoothing(state_.options);
  state_.options.nearest_pairs = ResolvedNearestPairs(state_.options, state_.num_sensors);
  state_.options.mapper = ResolvedMapper(state_.options);
  // the layout first: every later check reads the arrays
  internal::CheckStateLayout(state_);
  internal::CheckRing(state_);
  internal::CheckPairCounts(state_);
  internal::CheckAutocorrelation(state_);
  internal::CheckCandidates(state_);
  CreateStages();
  pair_statistics_->Check(state_);
}

void TdoaEstimator::CreateStages() {
  const EstimatorOptions& options = state_.options;
  time_scale_ = std::make_unique<internal::TimeScaleTracker>(state_);
  lag_search_ = CreateLagSearch(options.backend, options.threads, state_.num_sensors);
  if (options.nearest_pairs >= 1)
    candidate_search_ = std::make_unique<internal::CandidatePairSearch>();
  pair_statistics_ = CreatePairStatistics(options.method);
  mapper_ = CreateMapper(options.mapper, MapperOptions{options.neighbours});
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
          std::to_string(state_.samples_seen) + " is " +
          (std::isnan(values[s]) ? "NaN" : "infinite") +
          " (sensors and samples count from 0); values must be finite");
    }
  }
  internal::PushSample(values, turn, &state_);
  internal::AddPartSignalSample(values, &state_, &part_signal_values_, &part_signal_nonzero_);
  pair_statistics_->AddSample(&state_);
  if (!internal::UpdateDue(state_)) return false;
  RunUpdate();
  return true;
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

const EstimatorState& TdoaEstimator::state() const {
  Settle();
  return state_;
}

void TdoaEstimator::Settle() const {
  if (!settle_mutex_) return;  // moved from
  std::lock_guard<std::mutex> lock(*settle_mutex_);
  // only an estimator that took samples has any waiting, and such a one is
  // not const itself
  auto* self = const_cast<TdoaEstimator*>(this);
  self->pair_statistics_->Settle(&self->state_);
}

void TdoaEstimator::RunUpdate() {
  pair_statistics_->Settle(&state_);
  time_scale_->BeforeUpdate(&state_);
  const internal::TimeScale& scale = time_scale_->scale();
  internal::SearchedWindows(state_, scale.window, scale.max_lag, &windows_, &headings_);
  std::span<const SensorPair> pairs;  // empty: every pair
  if (!state_.options.searches_lags()) {
    // the similarity map: its candidates are for its body parts' correlations
    if (candidate_search_) {
      candidate_search_->Choose(windows_, &state_);
      pairs = candidate_search_->searched();
    }
  } else {
    const int64_t n = state_.num_sensors;
    int64_t searched = n * (n - 1);
    internal::MeasuredLags lags;
    if (candidate_search_) {
      searched = candidate_search_->Search(windows_, lag_search_.get(), &state_);
      pairs = candidate_search_->searched();
      lags = candidate_search_->lags(state_.num_sensors);
      scattered_ = false;
    } else {
      lag_search_->Search(windows_, &last_);
      lags = internal::MeasuredLags::Every(last_);  // its size is the search's
    }
    pair_statistics_->Update({lags, scale.window, scale.max_lag, headings_}, &state_);
    internal::UpdatePartStatistics(lags, &state_);
    internal::CountLagDiagnostics(lags, scale.max_lag, searched, &lag_diagnostics_);
  }
  internal::UpdatePartSimilarity(windows_, pairs, &state_);
  ++state_.updates;
}

const LagSearchResult& TdoaEstimator::last_lag_search() const {
  if (settle_mutex_) {  // not moved from
    std::lock_guard<std::mutex> lock(*settle_mutex_);
    if (!scattered_) {
      candidate_search_->Scatter(state_.num_sensors, &last_);
      scattered_ = true;
    }
  }
  return last_;
}

Dissimilarities TdoaEstimator::CurrentDissimilarities() const {
  Settle();
  return pair_statistics_->CurrentDissimilarities(state_);
}

Snapshot TdoaEstimator::TakeSnapshot() const {
  Settle();
  Snapshot snapshot;
  snapshot.num_sensors = state_.num_sensors;
  snapshot.samples_seen = state_.samples_seen;
  snapshot.updates = state_.updates;
  snapshot.valid_count = state_.valid_count;
  pair_statistics_->SnapshotStatistics(state_, &snapshot.lag_statistic,
                                       &snapshot.correlation_statistic);
  snapshot.dissimilarities =
      pair_statistics_->SnapshotDissimilarities(state_, snapshot.correlation_statistic);
  const internal::TimeScale& scale = time_scale_->scale();
  snapshot.window_used = scale.window;
  snapshot.max_lag_used = scale.max_lag;
  snapshot.period = scale.period;
  MappingResult mapping = pair_statistics_->Map(state_, snapshot.dissimilarities, *mapper_);
  snapshot.status = mapping.status;
  snapshot.message = std::move(mapping.message);
  snapshot.positions = std::move(mapping.positions);
  snapshot.unmeasured_sensors = std::move(mapping.unmeasured_sensors);
  snapshot.neighbour_graph = mapping.neighbour_graph;
  if (state_.options.similarity_sums()) {
    const std::vector<internal::SensorActivity> kinds = internal::ClassifySensors(state_);
    for (int c = 0; c < state_.num_sensors; ++c) {
      if (kinds[c] == internal::SensorActivity::kEventLike)
        snapshot.event_like_sensors.push_back(c);
    }
  }
  if (state_.options.robust_lags() && state_.options.follow_changes) {
    snapshot.restart_count = state_.restart_count;
  }
  snapshot.lag_diagnostics = lag_diagnostics_;
  return snapshot;
}

Matrix TdoaEstimator::Positions() const { return TakeSnapshot().positions; }

Matrix TdoaEstimator::LagSpread() const {
  Settle();
  return internal::PartLagSpread(state_);
}

PartEvidence TdoaEstimator::PartSpread() const {
  Settle();
  return {internal::PartSimilaritySpread(state_), kPartSilhouetteCorrelation,
          internal::PartSignalCorrelations(state_)};
}

}  // namespace bodyschema
