// The fused method (docs/method.md, "The fused method"): the robust method's
// lag statistics and the similarity map's running sums side by side, two
// cues of each pair's distance, mapped together by SMACOF with a line per cue
// (cue_fusion.hpp).
#include <algorithm>
#include <cmath>
#include <utility>

#include "bodyschema/cue_fusion.hpp"
#include "bodyschema/isomap.hpp"
#include "bodyschema/smacof.hpp"
#include "core/activation_statistics.hpp"
#include "core/pair_statistics.hpp"

namespace bodyschema::internal {
namespace {

// The lags' layout starts the fit when they know at least this share of the
// pairs of the sensors measured (by either cue) and most sensors are not
// event-like; else (a touch skin, whose far pairs are never active together)
// the similarity's Isomap layout does.
constexpr double kLagStartShare = 0.5;

class FusedStatistics final : public PairStatistics {
 public:
  FusedStatistics() : lags_(CreateRobustStatistics()), similarity_(CreateSimilarityStatistics()) {}
  void AddSample(EstimatorState* state) override { similarity_->AddSample(state); }
  void Settle(EstimatorState* state) override { similarity_->Settle(state); }
  void Update(const MeasuredUpdate& update, EstimatorState* state) const override {
    lags_->Update(update, state);
  }
  // the lag cue: what a TDOA matrix, a report and the body parts show
  Dissimilarities CurrentDissimilarities(const EstimatorState& state) const override {
    return lags_->CurrentDissimilarities(state);
  }
  void SnapshotStatistics(const EstimatorState& state, Matrix* lag,
                          Matrix* correlation) const override {
    lags_->SnapshotStatistics(state, lag, correlation);
  }
  void Check(const EstimatorState& state) const override {
    lags_->Check(state);
    CheckSimilaritySums(state);
  }
  MappingResult Map(const EstimatorState& state, const Dissimilarities& lags,
                    const Mapper& mapper) const override;

 private:
  std::unique_ptr<PairStatistics> lags_, similarity_;
};

// The share of the pairs of the sensors either cue measured that `lags`
// knows (a few lag pairs among hundreds of taxels must not start the fit).
double LagShare(const Dissimilarities& lags, const Dissimilarities& similarity) {
  const int n = lags.num_sensors;
  int64_t known = 0, measured = 0;
  for (int i = 0; i < n; ++i) {
    int64_t lag_pairs = 0;
    bool any = false;
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      lag_pairs += lags.is_known(i, j) ? 1 : 0;
      any = any || lags.is_known(i, j) || similarity.is_known(i, j);
    }
    known += lag_pairs;
    measured += any ? 1 : 0;
  }
  // known counts each pair twice
  return measured >= 2 ? static_cast<double>(known) / static_cast<double>(measured * (measured - 1))
                       : 0.0;
}

// A skin of pressure taxels: their windows hold noise, never flat, so the
// lags know every pair, and most of them are noise.
bool MostlyEventLike(const EstimatorState& state) {
  const std::vector<SensorActivity> kinds = ClassifySensors(state);
  const auto event_like = std::count(kinds.begin(), kinds.end(), SensorActivity::kEventLike);
  return 2 * event_like > static_cast<ptrdiff_t>(kinds.size());
}

// The similarity as a cue that grows with distance beyond its neighbours:
// the geodesics of Isomap's graph (a raw similarity saturates for far pairs).
Dissimilarities GeodesicCue(Matrix geodesic) {
  const int n = geodesic.rows;
  Dissimilarities cue = NoneKnown(n);
  cue.values = std::move(geodesic);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const size_t ij = static_cast<size_t>(i) * n + j;
      if (i == j || !std::isfinite(cue.values(i, j))) {
        cue.values(i, j) = 0.0;
        continue;
      }
      cue.known[ij] = 1;
      cue.weights[ij] = 1.0;
    }
  }
  return cue;
}

// The similarity cue in a scale that grows with distance: a smooth signal's
// correlation falls like a Gaussian of the distance, so sqrt(-log rho) grows
// linearly with it; rho = (1 + r) / 2 keeps opposite signals (r < 0: the
// Khepera's sensors that face away from each other) in range. From
// D = sqrt(1 - r): rho = 1 - D^2 / 2; near pairs keep D / sqrt(2).
constexpr double kLeastCorrelationShare = 1e-12;  // r = -1 would be infinitely far
Dissimilarities CorrelationDistance(Dissimilarities similarity) {
  for (double& v : similarity.values.data) {
    v = std::sqrt(-std::log(std::max(1.0 - 0.5 * v * v, kLeastCorrelationShare)));
  }
  return similarity;
}

MappingResult FusedStatistics::Map(const EstimatorState& state, const Dissimilarities& lags,
                                   const Mapper& /*mapper: nonmetric SMACOF, below*/) const {
  const int dim = state.options.dim;
  Dissimilarities similarity = CorrelationDistance(similarity_->CurrentDissimilarities(state));
  const NeighbourGraph graph = ChooseNeighbourGraph(similarity, dim, state.options.neighbours);
  // once, for the Isomap start and the geodesic cue
  Matrix geodesic = GeodesicDistances(similarity, graph);
  const bool lags_start = LagShare(lags, similarity) >= kLagStartShare && !MostlyEventLike(state);
  auto isomap = [&] { return Isomap(similarity, dim, graph, geodesic); };
  MappingResult start = lags_start ? WeightedSmacof(lags, dim) : isomap();
  if (start.status != MappingStatus::kOk) start = lags_start ? isomap() : WeightedSmacof(lags, dim);
  if (start.status != MappingStatus::kOk) return start;
  // the similarity's n x n arrays are done with, and the geodesics become a
  // cue: neither is kept beside the fit (at 4,096 sensors about 420 MB)
  similarity = Dissimilarities();
  // FuseCues weighs every known pair alike: the lags' own weights grow with
  // the lag, and would hand the far pairs to one cue
  const Dissimilarities cues[] = {lags, GeodesicCue(std::move(geodesic))};
  // lines, not any monotone curve: 8 sensors fit every order of their 28
  // pairs in many layouts
  MappingResult fused =
      FuseCues(cues, start.positions, dim,
               {.transforms = {CueTransform::kInterval, CueTransform::kInterval}});
  fused.neighbour_graph = graph;
  if (fused.status == MappingStatus::kOk) ScaleToFit(lags, &fused.positions);
  return fused;
}

}  // namespace

std::unique_ptr<PairStatistics> CreateFusedStatistics() {
  return std::make_unique<FusedStatistics>();
}

}  // namespace bodyschema::internal
