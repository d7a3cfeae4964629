// The state's layout: each stage's group of arrays, named once.
#include "bodyschema/estimator_state.hpp"

#include <algorithm>

#include "bodyschema/body_parts.hpp"
#include "core/activation_statistics.hpp"
#include "core/pair_statistics.hpp"

namespace bodyschema {
namespace {

using S = EstimatorState;

size_t Pairs(const S& s) { return static_cast<size_t>(s.num_sensors) * s.num_sensors; }
bool Robust(const S& s) { return s.options.robust_lags(); }
bool Similarity(const S& s) { return s.options.similarity_sums(); }
// the methods that write them (the others would hold n^2 zeros)
bool PaperAverages(const S& s) { return s.options.method == EstimatorMethod::kPaper; }
bool SearchesLags(const S& s) { return s.options.searches_lags(); }

constexpr StateArray kRing[] = {{"ring", &S::ring}};
// eq. (7)'s averages (the paper's method), the measured counts and the
// parts' lag statistics (every method that searches lags)
constexpr StateArray kPairs[] = {
    {"tdoa_average", &S::tdoa_average, nullptr, PaperAverages},
    {"correlation_average", &S::correlation_average, nullptr, PaperAverages},
    {"valid_count", nullptr, &S::valid_count, SearchesLags},
    {"part_count", nullptr, &S::part_count, SearchesLags},
    {"part_lag_mean", &S::part_lag_mean, nullptr, SearchesLags},
    {"part_lag_spread", &S::part_lag_spread, nullptr, SearchesLags}};
constexpr StateArray kRobustPairs[] = {
    {"lag_location", &S::lag_location},     {"lag_spread", &S::lag_spread},
    {"correlation_mean", &S::correlation_mean}, {"edge_count", nullptr, &S::edge_count},
    {"weak_count", nullptr, &S::weak_count}, {"recent_lag", &S::recent_lag},
    {"lag_age", nullptr, &S::lag_age},       {"restart_count", nullptr, &S::restart_count},
    {"change_evidence", nullptr, &S::change_evidence}};
constexpr StateArray kAutocorrelation[] = {{"autocorrelation", &S::autocorrelation}};
constexpr StateScalar kAutocorrelationCount[] = {
    {"autocorrelation_count", nullptr, &S::autocorrelation_count}};
constexpr StateArray kHeadings[] = {{"heading_ring", &S::heading_ring}};
constexpr StateScalar kHeading[] = {{"heading", &S::heading}};
constexpr StateArray kSimilaritySums[] = {{"similarity_shift", &S::similarity_shift},
                                          {"similarity_sum", &S::similarity_sum}};
constexpr StateArray kSimilarityProducts[] = {{"similarity_products", &S::similarity_products}};
constexpr StateScalar kSimilarityCount[] = {{"similarity_count", nullptr, &S::similarity_count}};
constexpr StateArray kActivitySums[] = {{"activity_sum", &S::activity_sum}};
constexpr StateScalar kRestBlocks[] = {{"rest_blocks", nullptr, &S::rest_blocks}};
constexpr StateArray kBlocks[] = {{"block_level", &S::block_level},
                                  {"block_step", &S::block_step},
                                  {"block_rest_count", nullptr, &S::block_rest_count},
                                  {"block_rest_sum", &S::block_rest_sum},
                                  {"block_rest_square", &S::block_rest_square},
                                  {"block_active_deviation", &S::block_active_deviation}};
constexpr StateArray kActivityProducts[] = {{"activity_products", &S::activity_products}};
constexpr StateScalar kActivityCount[] = {{"activity_count", nullptr, &S::activity_count}};
constexpr StateArray kPartSimilarities[] = {
    {"part_similarity_count", nullptr, &S::part_similarity_count},
    {"part_similarity_mean", &S::part_similarity_mean},
    {"part_similarity_spread", &S::part_similarity_spread}};
constexpr StateArray kPartSignalSums[] = {{"part_signal_shift", &S::part_signal_shift},
                                          {"part_signal_sum", &S::part_signal_sum}};
constexpr StateArray kPartSignalProducts[] = {{"part_signal_products", &S::part_signal_products}};
constexpr StateScalar kPartSignalCount[] = {{"part_signal_count", nullptr, &S::part_signal_count}};
bool PartSignals(const S& s) { return s.num_sensors <= kPartSignalSensors; }
constexpr StateArray kCandidates[] = {{"candidate_first", nullptr, &S::candidate_first},
                                      {"candidate_second", nullptr, &S::candidate_second}};
constexpr StateScalar kCandidateCount[] = {{"candidate_count", nullptr, &S::candidate_count}};

const StateGroup kGroups[] = {
    {"the ring", kRing, {},
     [](const S& s) { return static_cast<size_t>(s.options.buffer_length()) * s.num_sensors; }, 1},
    {"the averages", kPairs, {}, Pairs, 1},
    {"the robust method's statistics", kRobustPairs, {},
     [](const S& s) { return Robust(s) ? Pairs(s) : 0; }, 2},
    {"the autocorrelation", kAutocorrelation, kAutocorrelationCount,
     [](const S& s) {
       return Robust(s) ? static_cast<size_t>(AutocorrelationLags(s.options)) * s.num_sensors : 0;
     },
     2},
    {"the headings", kHeadings, kHeading,
     [](const S& s) { return s.options.ego_turn ? static_cast<size_t>(s.options.buffer_length()) : 0; },
     1},
    {"the similarity sums", kSimilaritySums, {},
     [](const S& s) { return Similarity(s) ? static_cast<size_t>(s.num_sensors) : 0; }, 5},
    {"the similarity products", kSimilarityProducts, kSimilarityCount,
     [](const S& s) { return Similarity(s) ? Pairs(s) : 0; }, 5},
    {"the activity sums", kActivitySums, kRestBlocks,
     [](const S& s) { return Similarity(s) ? static_cast<size_t>(s.num_sensors) : 0; }, 6},
    {"the rest blocks", kBlocks, {},
     [](const S& s) {
       return Similarity(s) ? static_cast<size_t>(s.num_sensors) * internal::kRestHistory : 0;
     },
     6},
    {"the activity products", kActivityProducts, kActivityCount,
     [](const S& s) { return Similarity(s) ? Pairs(s) : 0; }, 6},
    {"the candidate pairs", kCandidates, kCandidateCount,
     [](const S& s) {
       return s.options.nearest_pairs >= 1
                  ? static_cast<size_t>(s.num_sensors) *
                        (s.options.nearest_pairs + kCandidateFarPartners)
                  : 0;
     },
     7},
    {"the part similarities", kPartSimilarities, {},
     Pairs, 9},
    {"the part signals' sums", kPartSignalSums, {},
     [](const S& s) { return PartSignals(s) ? static_cast<size_t>(s.num_sensors) : 0; }, 10},
    {"the part signals' products", kPartSignalProducts, kPartSignalCount,
     [](const S& s) { return PartSignals(s) ? Pairs(s) : 0; }, 10},
};

}  // namespace

std::span<const StateGroup> StateGroups() { return kGroups; }

size_t ArrayLength(const StateGroup& group, const StateArray& array, const EstimatorState& state) {
  return array.kept && !array.kept(state) ? 0 : group.length(state);
}

void AllocateGroup(const StateGroup& group, EstimatorState* state) {
  for (const StateArray& array : group.arrays) {
    const size_t length = ArrayLength(group, array, *state);
    if (array.reals) (state->*array.reals).assign(length, 0.0);
    if (array.counts) (state->*array.counts).assign(length, 0);
  }
  for (const StateScalar& scalar : group.scalars) {
    if (scalar.real) state->*scalar.real = 0.0;
    if (scalar.count) state->*scalar.count = 0;
  }
}

void AllocateState(EstimatorState* state) {
  for (const StateGroup& group : kGroups) AllocateGroup(group, state);
}

namespace internal {

void CheckStateLayout(const EstimatorState& state) {
  for (const StateGroup& group : kGroups) {
    for (const StateArray& array : group.arrays) {
      const size_t length = ArrayLength(group, array, state);
      const size_t size =
          array.reals ? (state.*array.reals).size() : (state.*array.counts).size();
      if (size != length && array.kept && !array.kept(state)) {
        Inconsistent(std::string(array.name) + " holds " + std::to_string(size) +
                     " values where this state's method keeps none");
      }
      if (size != length) {
        Inconsistent(std::string(array.name) + " holds " + std::to_string(size) +
                     " values where " + group.name + " of this state hold " +
                     std::to_string(length));
      }
    }
  }
}

Dissimilarities NoneKnown(int n) {
  const size_t nn = static_cast<size_t>(n) * n;
  Dissimilarities d;
  d.num_sensors = n;
  d.values = Matrix(n, n);
  d.weights.assign(nn, 0.0);
  d.known.assign(nn, 0);
  return d;
}

}  // namespace internal
}  // namespace bodyschema
