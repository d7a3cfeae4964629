// Body parts: which sensors share a rigid part of the body.
//
// Sensors on one rigid part keep a steady lag between them whatever the body
// does; across two parts that move relative to each other the lag changes
// with their relative pose. So the running spread of each pair's |TDOA|
// (TdoaEstimator::LagSpread(), samples) is small within a part and large across
// parts. FindBodyParts clusters the sensors on it by average linkage and
// chooses the number of parts by the mean silhouette (docs/method.md,
// "Body parts").
//
// Example:
//   bodyschema::BodyParts parts = bodyschema::FindBodyParts(estimator.LagSpread());
//   for (int i = 0; i < n; ++i) use(parts.part[i]);  // 1..parts.num_parts
#ifndef BODYSCHEMA_BODY_PARTS_HPP_
#define BODYSCHEMA_BODY_PARTS_HPP_

#include <optional>
#include <string>
#include <vector>

#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

// Splits whose mean silhouette is below this are no parts (one part): with
// the paper's method the built-in one-part scenarios give at most 0.17, a
// Khepera with a turning turret 0.50-0.58 (docs/results.md).
inline constexpr double kPartSilhouette = 0.35;
// The most parts tried when choosing (and at most half the sensors: a part
// is found only with two sensors or more).
inline constexpr int kMaxChosenParts = 8;

struct BodyParts {
  int num_parts = 1;
  // per sensor, 1..num_parts, parts numbered in the order of their first sensor
  std::vector<int> part;
  // the chosen split's mean silhouette (0 for one part), and each split
  // tried: silhouettes[k - 2] for k parts, none where a part of that split
  // has a single sensor (empty with a fixed count)
  double silhouette = 0.0;
  std::vector<std::optional<double>> silhouettes;
};

// Parts from a symmetric n x n dissimilarity with a zero diagonal (finite,
// >= 0): num_parts 0 chooses (the k in 2..min(kMaxChosenParts, n / 2) of the
// best mean silhouette among splits whose parts all have two sensors or more,
// if it reaches kPartSilhouette, else one part); 1..n fixes it. Throws
// std::invalid_argument on a bad matrix or count.
BodyParts FindBodyParts(const Matrix& dissimilarity, int num_parts = 0);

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
