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
// First, where the estimator has them (up to kPartSignalSensors sensors),
// the signals' own correlations: a light sensor reads max(0, n . l), n its
// normal, l the way to the light, so the readings of the sensors of one
// rigid part are linear in one 3-vector, the light seen from that part,
// while another part's see another. Given the rest, two sensors of
// different parts are then uncorrelated: their partial correlation is about
// 0. The parts are the normalized cuts (Shi and Malik 2000) of the graph of
// |partial correlation|, where a cut severs little (CutBodyParts).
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

// A cut of the partial correlations is a split into parts where its
// normalized cut is below this: the built-in two-part robots' best cuts are
// 0.03-0.43, the one-part ones' 0.70-1.0 (seeds 1-20); of random rigid bodies
// of 8 or 12 light sensors 5 of 200 fall below (bench/rigid_bodies.py;
// docs/results.md, "Body parts from the partial correlations").
inline constexpr double kPartCutNeeded = 0.45;
// The cuts decide only where the sensors' links are global: the mean over
// sensors of the number of partners they are linked to (the participation
// ratio of |partial correlation|, (sum |p|)^2 / sum p^2), as a share of the
// others, reaches this. A rigid part's light sensors link to all of its
// sensors (the robots: 0.32-0.87); a skin's taxels only to their neighbours
// (0.04-0.15), whose graph any line cuts cheaply.
inline constexpr double kPartLinkShare = 0.25;
// Added to the correlations' diagonal before they are inverted (ridge).
inline constexpr double kPartRidge = 0.01;
// The fewest sensors a side of a cut: a rigid part's light sensors read
// linear functions of one 3-vector, so three or more make it known; two
// sensors facing alike explain each other away (their partial correlation
// is large, the others' small) and would pass for a part of their own (the
// quadruped's four torso sensors, cut in two pairs at 0.24-0.39).
inline constexpr int kPartCutSide = 3;

// What parts are found on: a symmetric n x n spread per pair (finite, >= 0,
// zero diagonal) and the silhouette a split of it needs; and, where the
// estimator kept the signals' sums, their Pearson correlations (n x n,
// symmetric, in [-1, 1], 1 on the diagonal, 0 in the row of a sensor that
// never changed; empty where none were kept).
struct PartEvidence {
  Matrix spread;
  double silhouette_needed = kPartSilhouette;
  Matrix signal_correlation;
};
// The most parts tried when choosing (and at most half the sensors: a part
// is found only with two sensors or more).
inline constexpr int kMaxChosenParts = 8;
// The most sensors whose signals' sums the estimator keeps for the cuts
// (n^2 / 2 products a sample): beyond, the spreads alone.
inline constexpr int kPartSignalSensors = 128;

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
  // The partial correlations' cuts, where the evidence had correlations of
  // 2 kPartCutSide sensors or more that changed (cut_tried): their links'
  // share (kPartLinkShare), whether the cuts decided the
  // parts (the share reached, and a cut made or the count fixed), the
  // normalized cut of each split made, in order, and the best one refused
  // (none where no part could be split further).
  bool cut_tried = false;
  bool by_cuts = false;
  double link_share = 0.0;
  std::vector<double> cuts;
  std::optional<double> refused_cut;
};

// Parts from a symmetric n x n dissimilarity with a zero diagonal (finite,
// >= 0): num_parts 0 chooses among the splits into k = 2..min(kMaxChosenParts,
// n / 2) parts of two sensors or more whose mean silhouette reaches
// silhouette_needed (none: one part): the fewest parts, unless a split into
// more scores kPartSilhouetteGain above it (and so on up); 1..n fixes it.
// Throws std::invalid_argument on a bad matrix, count or threshold.
BodyParts FindBodyParts(const Matrix& dissimilarity, int num_parts = 0,
                        double silhouette_needed = kPartSilhouette);
// The same on an estimator's evidence (TdoaEstimator::PartSpread()): its
// signals' correlations cut first (CutBodyParts); where they are local, or
// cut nothing with num_parts 0, or cannot make num_parts, the spreads.
BodyParts FindBodyParts(const PartEvidence& evidence, int num_parts = 0);

// Parts from the signals' correlations alone (PartEvidence::signal_correlation):
// the partial correlations of the sensors that changed; unless their
// links' share reaches kPartLinkShare, one part (by_cuts false). Then, again
// and again, of the parts of 2 kPartCutSide sensors or more, the one whose best
// normalized cut (BestNormalizedCut on its own partial correlations, sides
// of kPartCutSide or more) is the
// lowest is split, while that cut is below kPartCutNeeded (num_parts 0, at
// most kMaxChosenParts parts) or until there are num_parts (by_cuts false
// where they cannot be made). Sensors that never changed join part 1.
// Throws std::invalid_argument on a bad matrix or count.
BodyParts CutBodyParts(const Matrix& correlation, int num_parts = 0);

// The partial correlations of a correlation matrix (n x n, symmetric,
// diagonal 1, or 0 for a sensor that never changed): with Z the inverse of
// R + ridge I, p_ij = -Z_ij / sqrt(Z_ii Z_jj), 0 on the diagonal (R's
// negative eigenvalues, rounding, are taken as 0 first).
Matrix PartialCorrelations(const Matrix& correlation, double ridge = kPartRidge);

// The normalized cut of a split of a graph (symmetric affinities >= 0, a
// zero diagonal, every node of positive degree): cut(A, B) / vol(A) +
// cut(A, B) / vol(B), vol the sum of the degrees. `side` holds 0 or 1 per
// node.
double NormalizedCutValue(const Matrix& affinity, const std::vector<int>& side);

struct NormalizedCut {
  double value = 0.0;     // infinite where no split has min_side nodes a side
  std::vector<int> side;  // 0 or 1 per node; 0 for the first node
};
// The split of the spectral sweep (Shi and Malik 2000): the nodes ordered by
// the second eigenvector of the normalized Laplacian I - D^-1/2 W D^-1/2
// (over D^1/2, sign fixed by its first node), the best of the n - 1 splits of
// that order with min_side nodes or more a side. Throws
// std::invalid_argument on a bad graph.
NormalizedCut BestNormalizedCut(const Matrix& affinity, int min_side = 2);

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
