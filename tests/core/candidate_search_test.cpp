// The estimator on candidate pairs (EstimatorOptions::nearest_pairs): the
// pairs it keeps get the all-pairs statistics bit for bit, the others none;
// a resumed state goes on as if never stopped; bad candidates are refused.
#include <gtest/gtest.h>

#include <set>
#include <utility>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/estimator.hpp"
#include "support/refused_states.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

EstimatorOptions SmallOptions(EstimatorMethod method, int nearest_pairs) {
  EstimatorOptions options;
  options.method = method;
  options.window = 20;
  options.max_lag = 10;
  options.stride = 5;
  options.rate = 0.01;
  options.nearest_pairs = nearest_pairs;
  return options;
}

using PairSet = std::set<std::pair<int, int>>;

PairSet CandidatesOf(const EstimatorState& state) {
  PairSet pairs;
  for (int64_t k = 0; k < state.candidate_count; ++k) {
    pairs.insert(
        {static_cast<int>(state.candidate_first[k]), static_cast<int>(state.candidate_second[k])});
  }
  return pairs;
}

// Sample by sample, the candidates of every update (their union and the
// pairs kept in all of them).
struct CandidateHistory {
  PairSet ever, always;
  int changes = 0;  // updates whose candidates differ from the previous update's
};

CandidateHistory FeedAndFollow(TdoaEstimator* estimator, const std::vector<double>& rows, int n) {
  CandidateHistory history;
  PairSet previous;
  bool first = true;
  for (size_t offset = 0; offset < rows.size(); offset += n) {
    if (!estimator->AddSample(std::span(rows).subspan(offset, n))) continue;
    const PairSet now = CandidatesOf(estimator->state());
    history.ever.insert(now.begin(), now.end());
    PairSet kept;
    for (const auto& p : now) {
      if (first || history.always.count(p)) kept.insert(p);
    }
    if (!first && now != previous) ++history.changes;
    previous = now;
    history.always = kept;
    first = false;
  }
  return history;
}

class CandidateSearch : public ::testing::TestWithParam<EstimatorMethod> {};

TEST_P(CandidateSearch, KeptPairsGetTheAllPairsBitsAndTheOthersNone) {
  constexpr int n = 24;
  const Matrix layout = testing::RandomLayout(n, 2, 5);
  const std::vector<double> rows = testing::SweepRecording(layout, 1500, 6);
  TdoaEstimator all(n, SmallOptions(GetParam(), 0));
  TdoaEstimator nearest(n, SmallOptions(GetParam(), 4));
  all.AddBlock(rows);
  const CandidateHistory history = FeedAndFollow(&nearest, rows, n);
  ASSERT_GT(history.changes, 1);  // chosen again as the data went on
  ASSERT_FALSE(history.always.empty());
  const EstimatorState &a = all.state(), &b = nearest.state();
  // the lags' statistics each method keeps per ordered pair (the similarity
  // method searches none: its body parts' correlations)
  const EstimatorMethod method = GetParam();
  const bool lags = method != EstimatorMethod::kSimilarity;
  auto counts_of = [&](const EstimatorState& s) -> const std::vector<int64_t>& {
    if (s.options.robust_lags()) return s.lag_age;
    return lags ? s.valid_count : s.part_similarity_count;
  };
  auto lags_of = [&](const EstimatorState& s) -> const std::vector<double>& {
    if (s.options.robust_lags()) return s.lag_location;
    return lags ? s.tdoa_average : s.part_similarity_mean;
  };
  const std::vector<int64_t>&counts_a = counts_of(a), &counts_b = counts_of(b);
  const std::vector<double>&lag_a = lags_of(a), &lag_b = lags_of(b);
  int measured_always = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const std::pair<int, int> p{std::min(i, j), std::max(i, j)};
      const size_t ij = static_cast<size_t>(i) * n + j;
      if (!history.ever.count(p)) {
        if (lags) {
          EXPECT_EQ(b.part_count[ij], 0) << i << "," << j;
        }
        EXPECT_EQ(b.part_similarity_count[ij], 0) << i << "," << j;
        EXPECT_EQ(counts_b[ij], 0) << i << "," << j;
      } else if (history.always.count(p)) {
        if (lags) {
          EXPECT_EQ(b.part_count[ij], a.part_count[ij]) << i << "," << j;
        }
        EXPECT_EQ(counts_b[ij], counts_a[ij]) << i << "," << j;
        EXPECT_EQ(lag_b[ij], lag_a[ij]) << i << "," << j;
        if (lags) {
          EXPECT_EQ(b.part_lag_mean[ij], a.part_lag_mean[ij]) << i << "," << j;
        }
        // and their correlations' spreads
        EXPECT_EQ(b.part_similarity_count[ij], a.part_similarity_count[ij]) << i << "," << j;
        EXPECT_EQ(b.part_similarity_spread[ij], a.part_similarity_spread[ij]) << i << "," << j;
        measured_always += counts_a[ij] > 0;
      } else {
        EXPECT_LE(lags ? b.part_count[ij] : b.part_similarity_count[ij],
                  lags ? a.part_count[ij] : a.part_similarity_count[ij])
            << i << "," << j;
      }
    }
  }
  // (the paper's and the robust method's buffers choose anew each time: 2 of
  // the 276 pairs stay in all 18 choices here; the sums, 20 and 26)
  EXPECT_GE(measured_always, 2);
  // the diagnostics count the pairs searched, not n (n - 1)
  const LagDiagnostics all_counts = all.TakeSnapshot().lag_diagnostics;
  const LagDiagnostics pair_counts = nearest.TakeSnapshot().lag_diagnostics;
  if (!lags) {  // none searched
    EXPECT_EQ(all_counts.pair_updates + pair_counts.pair_updates, 0);
    return;
  }
  EXPECT_EQ(pair_counts.updates, all_counts.updates);
  EXPECT_LT(pair_counts.pair_updates, all_counts.pair_updates / 2);
  EXPECT_LE(pair_counts.measured, pair_counts.pair_updates);
}

// Update by update, the last search (TdoaEstimator::last_lag_search) holds
// the current candidates' lags, the all-pairs search's bits, and nothing of
// the pairs the candidates dropped (the stage clears only what it wrote).
TEST_P(CandidateSearch, TheLastSearchHoldsTheCurrentCandidatesOnly) {
  constexpr int n = 24;
  const Matrix layout = testing::RandomLayout(n, 2, 5);
  const std::vector<double> rows = testing::SweepRecording(layout, 1500, 6);
  TdoaEstimator all(n, SmallOptions(GetParam(), 0));
  TdoaEstimator nearest(n, SmallOptions(GetParam(), 4));
  if (GetParam() == EstimatorMethod::kSimilarity) {
    // the similarity map searches no lags: there is no last search to hold
    nearest.AddBlock(rows);
    EXPECT_GT(nearest.updates(), 0);
    EXPECT_GT(nearest.state().candidate_count, 0);
    EXPECT_EQ(nearest.last_lag_search().num_sensors, 0);
    EXPECT_EQ(nearest.TakeSnapshot().lag_diagnostics.pair_updates, 0);
    return;
  }
  PairSet measured_before;
  int dropped_and_cleared = 0, updates = 0;
  for (size_t offset = 0; offset < rows.size(); offset += n) {
    const std::span<const double> row = std::span(rows).subspan(offset, n);
    all.AddSample(row);
    if (!nearest.AddSample(row)) continue;
    ++updates;
    const PairSet candidates = CandidatesOf(nearest.state());
    const LagSearchResult &a = all.last_lag_search(), &b = nearest.last_lag_search();
    ASSERT_EQ(b.num_sensors, n);
    PairSet measured;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const size_t ij = static_cast<size_t>(i) * n + j;
        const std::pair<int, int> p{std::min(i, j), std::max(i, j)};
        if (!candidates.count(p)) {
          ASSERT_EQ(b.valid[ij], 0) << "update " << updates << ": " << i << "," << j;
          ASSERT_EQ(b.tdoa[ij], 0);
          ASSERT_EQ(b.peak_correlation[ij], 0.0);
          dropped_and_cleared += measured_before.count(p) ? 1 : 0;
          continue;
        }
        ASSERT_EQ(b.valid[ij], a.valid[ij]) << "update " << updates << ": " << i << "," << j;
        ASSERT_EQ(b.tdoa[ij], a.tdoa[ij]);
        ASSERT_EQ(b.peak_correlation[ij], a.peak_correlation[ij]);
        if (b.valid[ij]) measured.insert(p);
      }
    }
    measured_before = measured;
  }
  EXPECT_GT(dropped_and_cleared, 0);  // pairs did leave the candidates
}

TEST_P(CandidateSearch, EveryPartnerKeptIsTheAllPairsEstimator) {
  constexpr int n = 10;
  const Matrix layout = testing::RandomLayout(n, 2, 8);
  const std::vector<double> rows = testing::SweepRecording(layout, 1200, 9);
  TdoaEstimator all(n, SmallOptions(GetParam(), 0));
  TdoaEstimator nearest(n, SmallOptions(GetParam(), n - 1));
  all.AddBlock(rows);
  nearest.AddBlock(rows);
  EXPECT_EQ(nearest.state().candidate_count, n * (n - 1) / 2);
  const Snapshot a = all.TakeSnapshot(), b = nearest.TakeSnapshot();
  EXPECT_EQ(a.lag_statistic.data, b.lag_statistic.data);
  EXPECT_EQ(a.correlation_statistic.data, b.correlation_statistic.data);
  EXPECT_EQ(a.dissimilarities.values.data, b.dissimilarities.values.data);
  EXPECT_EQ(a.dissimilarities.known, b.dissimilarities.known);
  EXPECT_EQ(a.lag_diagnostics.measured, b.lag_diagnostics.measured);
}

TEST_P(CandidateSearch, AResumedStateGoesOnAsIfNeverStopped) {
  constexpr int n = 16;
  const Matrix layout = testing::RandomLayout(n, 2, 11);
  const std::vector<double> rows = testing::SweepRecording(layout, 1400, 12);
  TdoaEstimator whole(n, SmallOptions(GetParam(), 3));
  whole.AddBlock(rows);
  // stopped between two choices of the candidates (every 16 updates)
  TdoaEstimator first(n, SmallOptions(GetParam(), 3));
  const size_t cut = static_cast<size_t>(n) * 733;
  first.AddBlock(std::span(rows).first(cut));
  ASSERT_NE(first.state().updates % kCandidateRefreshUpdates, 0);
  TdoaEstimator resumed(first.state());
  resumed.AddBlock(std::span(rows).subspan(cut));
  EXPECT_EQ(resumed.state().candidate_first, whole.state().candidate_first);
  EXPECT_EQ(resumed.state().candidate_second, whole.state().candidate_second);
  EXPECT_EQ(resumed.state().part_lag_mean, whole.state().part_lag_mean);
  const Snapshot a = whole.TakeSnapshot(), b = resumed.TakeSnapshot();
  EXPECT_EQ(a.dissimilarities.values.data, b.dissimilarities.values.data);
  EXPECT_EQ(a.positions.data, b.positions.data);
}

INSTANTIATE_TEST_SUITE_P(Methods, CandidateSearch,
                         ::testing::Values(EstimatorMethod::kPaper, EstimatorMethod::kRobust,
                                           EstimatorMethod::kSimilarity, EstimatorMethod::kFused),
                         [](const auto& info) { return EstimatorMethodName(info.param); });

TEST(CandidateSearchOptions, NearestPairsMapBySparseSmacofAndAutoByTheSize) {
  EstimatorOptions options = SmallOptions(EstimatorMethod::kPaper, 4);
  EXPECT_EQ(ResolvedMapper(options), MapperKind::kSparseSmacof);
  options.method = EstimatorMethod::kRobust;
  EXPECT_EQ(ResolvedMapper(options), MapperKind::kSparseSmacof);
  options.method = EstimatorMethod::kSimilarity;
  EXPECT_EQ(ResolvedMapper(options), MapperKind::kIsomap);
  options.method = EstimatorMethod::kPaper;
  options.mapper = MapperKind::kIsomap;  // a given mapper stays
  EXPECT_EQ(ResolvedMapper(options), MapperKind::kIsomap);
  options.nearest_pairs = kAutoNearestPairs;
  EXPECT_EQ(ResolvedNearestPairs(options, kNearestPairsFromSensors - 1), 0);
  EXPECT_EQ(ResolvedNearestPairs(options, kNearestPairsFromSensors), kAutoNearestPartners);
  TdoaEstimator small(30, SmallOptions(EstimatorMethod::kPaper, kAutoNearestPairs));
  EXPECT_EQ(small.state().options.nearest_pairs, 0);
  EXPECT_EQ(small.state().options.mapper, MapperKind::kClassicalMds);
  EXPECT_TRUE(small.state().candidate_first.empty());
}

TEST(CandidateSearchOptions, AKAsLargeAsTheSensorsIsRefusedNamingThePairs) {
  const EstimatorOptions options = SmallOptions(EstimatorMethod::kPaper, 8);
  ASSERT_FALSE(options.Problem().has_value());
  ASSERT_TRUE(options.ProblemFor(8).has_value());
  EXPECT_EQ(options.ProblemFor(8)->field(), "pairs");
  EXPECT_STREQ(options.ProblemFor(8)->what(),
               "nearest pairs 8: K must be 1 to 7 (below the 8 sensors)");
  EXPECT_FALSE(options.ProblemFor(9).has_value());
  EstimatorOptions below = options;
  below.nearest_pairs = -2;
  ASSERT_TRUE(below.Problem().has_value());
  EXPECT_EQ(below.Problem()->field(), "pairs");
}

TEST(CandidateSearchOptions, BadCandidatesInAResumedStateAreRefused) {
  constexpr int n = 8;
  TdoaEstimator estimator(n, SmallOptions(EstimatorMethod::kPaper, 2));
  estimator.AddBlock(testing::SweepRecording(testing::RandomLayout(n, 2, 3), 200, 4));
  ASSERT_GT(estimator.state().candidate_count, 1);
  testing::ExpectEachRefused(
      estimator.state(),
      {{"candidate_count", [](EstimatorState& s) { s.candidate_count = -1; }},
       {"candidate_count",
        [](EstimatorState& s) {
          s.candidate_count = static_cast<int64_t>(s.candidate_first.size()) + 1;
        }},
       {"out of range", [](EstimatorState& s) { s.candidate_second[0] = n; }},
       {"out of range", [](EstimatorState& s) { s.candidate_second[0] = s.candidate_first[0]; }},
       {"not sorted",
        [](EstimatorState& s) {
          std::swap(s.candidate_first[0], s.candidate_first[1]);
          std::swap(s.candidate_second[0], s.candidate_second[1]);
        }},
       {"past candidate_count", [](EstimatorState& s) { --s.candidate_count; }},
       {"candidate_first", [](EstimatorState& s) { s.candidate_first.pop_back(); }}});
  EXPECT_NO_THROW(TdoaEstimator{estimator.state()});
}

}  // namespace
}  // namespace bodyschema
