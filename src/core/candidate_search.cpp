// The candidates' lag search: choose, search, scatter into an n x n result.
#include "core/candidate_search.hpp"

#include <algorithm>

#include "bodyschema/candidate_pairs.hpp"
#include "core/pair_statistics.hpp"

namespace bodyschema::internal {
namespace {

void StoreCandidates(const std::vector<SensorPair>& pairs, EstimatorState* state) {
  std::fill(state->candidate_first.begin(), state->candidate_first.end(), -1);
  std::fill(state->candidate_second.begin(), state->candidate_second.end(), -1);
  for (size_t k = 0; k < pairs.size(); ++k) {
    state->candidate_first[k] = pairs[k].i;
    state->candidate_second[k] = pairs[k].j;
  }
  state->candidate_count = static_cast<int64_t>(pairs.size());
}

}  // namespace

int64_t CandidatePairSearch::Search(const SensorWindows& windows, LagSearch* search,
                                    EstimatorState* state) {
  Choose(windows, state);
  search->SearchPairs(windows, ordered_, &lags_);
  return static_cast<int64_t>(ordered_.size());
}

void CandidatePairSearch::Choose(const SensorWindows& windows, EstimatorState* state) {
  if (state->updates % kCandidateRefreshUpdates == 0) {
    const CandidatePairOptions options{state->options.nearest_pairs, kCandidateFarPartners,
                                       static_cast<uint64_t>(1 + state->updates)};
    // the similarity sums hold every sample so far: touches long past still
    // name a taxel's neighbours; the buffer holds the last few seconds
    StoreCandidates(state->options.similarity_sums()
                        ? CandidatePairsFromCorrelations(SimilarityCorrelations(*state), options)
                        : CandidatePairs(windows, options),
                    state);
    stale_ = true;
  }
  if (stale_) {
    std::vector<SensorPair> pairs(static_cast<size_t>(state->candidate_count));
    for (size_t k = 0; k < pairs.size(); ++k) {
      pairs[k] = {static_cast<int>(state->candidate_first[k]),
                  static_cast<int>(state->candidate_second[k])};
    }
    ordered_ = BothOrders(pairs);
    stale_ = false;
  }
}

void CandidatePairSearch::Scatter(int num_sensors, LagSearchResult* result) const {
  result->Resize(num_sensors);
  const size_t n = static_cast<size_t>(num_sensors);
  for (size_t k = 0; k < ordered_.size() && k < lags_.valid.size(); ++k) {
    const size_t ij = static_cast<size_t>(ordered_[k].i) * n + static_cast<size_t>(ordered_[k].j);
    result->tdoa[ij] = lags_.tdoa[k];
    result->peak_correlation[ij] = lags_.peak_correlation[k];
    result->valid[ij] = lags_.valid[k];
  }
}

void CheckCandidates(const EstimatorState& state) {
  const int64_t n = state.num_sensors, slots = static_cast<int64_t>(state.candidate_first.size());
  if (state.candidate_count < 0 || state.candidate_count > slots) {
    Inconsistent("candidate_count out of range");
  }
  for (int64_t k = 0; k < slots; ++k) {
    const int64_t i = state.candidate_first[k], j = state.candidate_second[k];
    if (k >= state.candidate_count) {
      if (i != -1 || j != -1) Inconsistent("candidate pairs past candidate_count");
      continue;
    }
    if (!(i >= 0 && i < j && j < n)) Inconsistent("a candidate pair out of range");
    if (k > 0) {
      const int64_t pi = state.candidate_first[k - 1], pj = state.candidate_second[k - 1];
      if (!(pi < i || (pi == i && pj < j))) Inconsistent("candidate pairs not sorted");
    }
  }
}

}  // namespace bodyschema::internal
