// Candidate pairs for large arrays: which pairs of sensors are worth a lag
// search. A pair's lag says something only when the two are near (beyond the
// lag range its peak sits on the edge), and near sensors see much the same
// signal, so the zero-lag correlation of two channels over the buffer ranks
// the partners worth measuring; a few random far pairs keep the map rigid.
#ifndef BODYSCHEMA_CANDIDATE_PAIRS_HPP_
#define BODYSCHEMA_CANDIDATE_PAIRS_HPP_

#include <cstdint>
#include <vector>

#include "bodyschema/lag_search.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

struct CandidatePairOptions {
  int nearest = 16;   // K: each sensor's partners of largest zero-lag correlation, 1 .. n - 1
  int far = 2;        // and this many drawn at random (>= 0)
  uint64_t seed = 1;  // of the random partners
};

// The unordered pairs i < j that some sensor chose (each once, sorted by i
// then j): for every sensor, its K partners of largest Pearson correlation
// over the whole buffer (samples 0 .. L - 1 of SensorWindows; ties to the
// lower index; a flat channel correlates 0 with all), then `far` partners
// drawn uniformly among the others (a draw of itself is drawn again). At
// most n (K + far) pairs. The correlations come in row blocks of a product of
// the normalised channels (O(n^2 L) work, O(n L) memory). Throws
// std::invalid_argument for K outside 1 .. n - 1 or far < 0.
std::vector<SensorPair> CandidatePairs(const SensorWindows& windows,
                                       const CandidatePairOptions& options);

// The same choice from given correlations (n x n, symmetric; a flat sensor's
// row all 0): the estimator's fused method chooses from its similarity sums,
// the whole recording's correlations rather than one buffer's. Throws
// std::invalid_argument as CandidatePairs does, or for a matrix not square.
std::vector<SensorPair> CandidatePairsFromCorrelations(const Matrix& correlations,
                                                       const CandidatePairOptions& options);

// Both orders of each pair, (i, j) then (j, i): what a lag search of the
// candidates measures (the estimator averages both orders, eq. 7).
std::vector<SensorPair> BothOrders(const std::vector<SensorPair>& pairs);

}  // namespace bodyschema

#endif  // BODYSCHEMA_CANDIDATE_PAIRS_HPP_
