// Body parts: which sensors share a rigid part of the body.
//
// Sensors on one rigid part keep a steady lag between them whatever the body
// does; across two parts that move relative to each other the lag changes
// with their relative pose. So the running spread of each pair's |TDOA|
// (TdoaEstimator::LagSpread(), samples) is small within a part and large across
// parts; and so is that of the pair's correlation, which unlike the lag does
// not swing with a part's speed (TdoaEstimator::PartSpread(), what the
// command line splits on). FindBodyParts clusters the sensors on it by
// average linkage and chooses the number of parts by the mean silhouette
// (docs/method.md, "Body parts").
//
// Example:
//   bodyschema::BodyParts parts = bodyschema::FindBodyParts(estimator.PartSpread());
//   for (int i = 0; i < n; ++i) use(parts.part[i]);  // 1..parts.num_parts
#ifndef BODYSCHEMA_BODY_PARTS_HPP_
#define BODYSCHEMA_BODY_PARTS_HPP_

#include <optional>
#include <string>
#include <vector>

#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

// Splits whose mean silhouette is below this are no parts (one part): of the
// lag spreads, with the paper's method the built-in one-part scenarios give
// at most 0.17, a Khepera with a turning turret 0.50-0.58; of the correlation
// spreads (the fused method, seeds 1-20), the one-part Kheperas at most 0.29,
// the turret 0.76-0.80, a scanning one 0.56-0.61 (docs/results.md, "Body parts").
inline constexpr double kPartSilhouette = 0.35;
inline constexpr double kPartSilhouetteCorrelation = 0.45;
// What a split into more parts must score above the one of fewer parts chosen
// to replace it: on a scanning turret, splitting the turret into its two
// pairs of opposite sensors (steadier together: their correlation sits near
// -1) scores at most 0.03 above the turret whole; three well separated groups
// score far more than two.
inline constexpr double kPartSilhouetteGain = 0.1;

// What parts are found on: a symmetric n x n spread per pair (finite, >= 0,
// zero diagonal) and the silhouette a split of it needs.
struct PartEvidence {
  Matrix spread;
  double silhouette_needed = kPartSilhouette;
};
// The most parts tried when choosing (and at most half the sensors: a part
// is found only with two sensors or more).
inline constexpr int kMaxChosenParts = 8;

struct BodyParts {
  int num_parts = 1;
  // per sensor, 1..num_parts, parts numbered in the order of their first sensor
  std::vector<int> part;
  // the chosen split's mean silhouette (0 for one part), and each split
  // tried: silhouettes[k - 2] for k parts, none where a part of that split
  // has a single sensor (empty with a fixed count); what a split needed
  double silhouette = 0.0;
  double silhouette_needed = kPartSilhouette;
  std::vector<std::optional<double>> silhouettes;
};

// Parts from a symmetric n x n dissimilarity with a zero diagonal (finite,
// >= 0): num_parts 0 chooses among the splits into k = 2..min(kMaxChosenParts,
// n / 2) parts of two sensors or more whose mean silhouette reaches
// silhouette_needed (none: one part): the fewest parts, unless a split into
// more scores kPartSilhouetteGain above it (and so on up); 1..n fixes it.
// Throws std::invalid_argument on a bad matrix, count or threshold.
BodyParts FindBodyParts(const Matrix& dissimilarity, int num_parts = 0,
                        double silhouette_needed = kPartSilhouette);
// The same on an estimator's evidence (TdoaEstimator::PartSpread()).
BodyParts FindBodyParts(const PartEvidence& evidence, int num_parts = 0);

// Each part mapped on its own, by a mapper of `kind` on the dissimilarities
// among its sensors only: positions n x dim, each part centred on the origin
// in a frame of its own (parts that move relative to each other have no
// common one). `part` holds 1..K per sensor. A part whose mapping has not
// enough data (one sensor, or no known pair) sits at the origin, its sensors
// listed in unmeasured_sensors; kFailed if any part's mapping failed.
MappingResult MapPartsSeparately(const Dissimilarities& dissimilarities,
                                 const std::vector<int>& part, MapperKind kind, int dim);

// The average-linkage (UPGMA) hierarchy cut into k clusters: labels 0..k-1,
// numbered in the order of their first member. O(n^2) time and memory (the
// nearest-neighbour chain); without ties between distances, the hierarchy
// of merging the closest two clusters again and again. Ties are broken by
// index, so equal inputs give equal labels.
std::vector<int> AverageLinkageClusters(const Matrix& dissimilarity, int k);

// The mean over points of (b - a) / max(a, b), a the mean dissimilarity to
// the own cluster's other members, b the least mean to another cluster (0 for
// a point alone in its cluster; Rousseeuw 1987). Needs two clusters or more.
double MeanSilhouette(const Matrix& dissimilarity, const std::vector<int>& labels);

// Labels (a truth's bodies, say) as 1..K, numbered in the order of their
// first appearance: what AdjustedRandIndex and MapPartsSeparately take.
std::vector<int> NumberedLabels(const std::vector<std::string>& labels);

// The adjusted Rand index of two labellings of the same points (Hubert and
// Arabie 1985): 1 for the same partition, about 0 for chance; 1 when both
// are the trivial partition.
double AdjustedRandIndex(const std::vector<int>& a, const std::vector<int>& b);

}  // namespace bodyschema

#endif  // BODYSCHEMA_BODY_PARTS_HPP_
