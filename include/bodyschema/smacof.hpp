// Weighted SMACOF (de Leeuw 1977; Borg and Groenen, "Modern Multidimensional
// Scaling", ch. 8): metric MDS that fits distances to dissimilarities pair by
// pair, each pair with its own weight, unknown pairs left out. The robust
// method's mapping (docs/method.md, "The robust method").
#ifndef BODYSCHEMA_SMACOF_HPP_
#define BODYSCHEMA_SMACOF_HPP_

#include <vector>

#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

// The normalised weighted raw stress of positions X (n x dim) against the
// known pairs of `dissimilarities`, with w_ij = dissimilarities.weights:
//   sigma(X) = sum_{i<j known} w_ij (|x_i - x_j| - delta_ij)^2
//              / sum_{i<j known} w_ij delta_ij^2,
// 0 for a perfect fit; 0 when no known pair has weight. Dimensionless.
double WeightedStress(const Dissimilarities& dissimilarities, const Matrix& positions);

struct SmacofOptions {
  int max_iterations = 1000;
  // stop once an iteration lowers the weighted stress by less than this
  // fraction of it (the test is on sigma above, weights included)
  double relative_tolerance = 1e-9;
  // where the iterations start (n x dim; rows of sensors with no known pair
  // ignored) instead of the classical MDS start; null: that start
  const Matrix* start = nullptr;
  // centre the result and turn it onto its principal axes (below); false
  // gives the last Guttman transform's positions as they are
  bool principal_axes = true;
};

struct SmacofReport {
  int iterations = 0;
  bool converged = false;      // the tolerance was met before max_iterations
  std::vector<double> stress;  // sigma of the start, then after each iteration
};

// Weighted SMACOF of the known pairs (weights > 0), in `dim` dimensions:
// - the start: classical MDS (mds.hpp) of the dissimilarities with every
//   unknown pair filled by its shortest path through known pairs (a far pair
//   is the one most often unknown; the mean would pull it in);
// - then Guttman transforms X <- V^+ B(X) X, which never increase sigma;
// - the result centred and turned onto its principal axes (each axis' sign
//   so that its largest-magnitude coordinate is positive), so equal inputs
//   give equal outputs.
// Sensors with no known pair sit at the origin (unmeasured_sensors). When the
// known pairs fall apart into groups with no pair between them, the gaps keep
// a tiny weight (1e-6 of the mean) on their shortest-path fill, which ties the
// groups together without moving a fit within a group. Fewer than two
// connected sensors: kNotEnoughData. O(n^3) once, then O(n^2 dim) an
// iteration. `report` (optional) gets the stress history.
MappingResult WeightedSmacof(const Dissimilarities& dissimilarities, int dim,
                             const SmacofOptions& options = {}, SmacofReport* report = nullptr);

// --- The same fit over a list of pairs, for thousands of sensors ---------------

// The known pairs alone: each unordered pair once, i < j, with its
// dissimilarity (TDOA samples, finite, >= 0) and weight (a pair whose weight
// is not finite and > 0 is left out, as an unknown pair of Dissimilarities).
struct SparsePair {
  int i = 0;
  int j = 0;
  double dissimilarity = 0.0;
  double weight = 0.0;
};
struct SparseDissimilarities {
  int num_sensors = 0;
  std::vector<SparsePair> pairs;
};

// WeightedStress over the pairs of the list.
double SparseWeightedStress(const SparseDissimilarities& dissimilarities, const Matrix& positions);

struct SparseSmacofOptions : SmacofOptions {
  // at thousands of sensors SMACOF crawls: stop at 1e-6 (an iteration that
  // lowers sigma by less than 1e-6 of it), which at 1,024 and 4,096 sensors
  // ends at the stress 1e-9 reaches, to three digits, in 1/3 to 2/3 of the
  // iterations (docs/results.md, "Candidate pairs")
  SparseSmacofOptions() { relative_tolerance = 1e-6; }
  // the start without options.start: landmark MDS (mds.hpp) of this many
  // landmarks, farthest-first, each one's distances the shortest paths
  // along the pairs (Dijkstra)
  int landmarks = 64;
  // each Guttman transform solves V X' = B(X) X by conjugate gradients
  // (Jacobi-preconditioned, from X) to this residual, relative to B(X) X:
  // 1e-6 ends at the stress 1e-10 does, to three digits, in half the time at
  // 1,024 and 4,096 sensors; 1e-10 gives the dense fit's iterates
  double solve_tolerance = 1e-6;
};

// Weighted SMACOF of the pairs, in `dim` dimensions: WeightedSmacof's
// iterations, each Guttman transform solved by conjugate gradients on the
// sparse V instead of a dense factorisation, so that an iteration costs
// O(pairs x dim x CG steps) and memory O(n + pairs) (no n x n matrix); the
// start is landmark MDS of shortest paths (O(landmarks x pairs log n)) or
// options.start, the previous map, for an online update. From the same start
// (and solve_tolerance 1e-10) its iterates are WeightedSmacof's on the same
// known pairs. Known pairs that fall apart into groups: consecutive groups
// are tied by one pair of a tiny weight (1e-6 of the mean) at the mean
// dissimilarity, which holds them in one frame without moving a fit within
// a group. Sensors in no pair sit at the origin (unmeasured_sensors); fewer
// than two in a pair: kNotEnoughData; a dissimilarity that is not finite and
// >= 0: kFailed. Throws std::invalid_argument for a pair out of range, with
// i >= j, or listed twice.
MappingResult SparseWeightedSmacof(const SparseDissimilarities& dissimilarities, int dim,
                                   const SparseSmacofOptions& options = {},
                                   SmacofReport* report = nullptr);

}  // namespace bodyschema

#endif  // BODYSCHEMA_SMACOF_HPP_
