// SMACOF of several cues at once: one layout whose distances fit, for each
// cue, a monotone curve of that cue's dissimilarities (Kruskal 1964,
// "Nonmetric multidimensional scaling: a numerical method") or a line with
// an offset (interval MDS; Borg and Groenen, "Modern Multidimensional
// Scaling", ch. 9). A cue need only grow with distance: a TDOA that is
// offset for near pairs, a signal similarity that saturates for far ones.
// The fused method's mapping, with a line per cue (docs/method.md, "The
// fused method").
#ifndef BODYSCHEMA_CUE_FUSION_HPP_
#define BODYSCHEMA_CUE_FUSION_HPP_

#include <span>
#include <vector>

#include "bodyschema/mapping.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema {

// The weighted least-squares non-decreasing fit of `values` in their order
// (the pool-adjacent-violators algorithm, O(m)): h minimises
// sum_k weights_k (h_k - values_k)^2 subject to h_0 <= h_1 <= ...; a run of
// zero weights takes its pool's value (or its neighbour's). Throws
// std::invalid_argument if the sizes differ or a weight is negative or not
// finite.
std::vector<double> IsotonicRegression(std::span<const double> values,
                                       std::span<const double> weights);

// The least-squares line h = a + b v through the points (values_k,
// targets_k), each weighted alike, its slope b at least 0 (a flat line at
// the targets' mean where the points fall, or every value is the same), and
// each h_k at least 0 (a pair can be no nearer than coincident). O(m).
// Throws std::invalid_argument if the sizes differ.
std::vector<double> IntervalRegression(std::span<const double> values,
                                       std::span<const double> targets);

// How a cue's values become its disparities each iteration.
enum class CueTransform {
  // any non-decreasing curve of the values: their isotonic regression
  // (Kruskal's nonmetric step; ties ordered by the current distances)
  kOrdinal,
  // a line with an offset, h = a + b v, b >= 0 (IntervalRegression; Borg and
  // Groenen's interval MDS, ch. 9.1): few sensors fit any order of their
  // pairs exactly in many layouts, a line in far fewer
  kInterval,
};

struct CueFusionOptions {
  int max_iterations = 100;
  // stop once no position moves by more than this share of the layout's
  // root-mean-square size in an iteration
  double tolerance = 1e-7;
  // weight each cue by 1 / sqrt(its stress) from the second iteration on
  // (a cue that fits the layout badly counts less); false: equal weights
  bool adapt_weights = true;
  // from this many sensors with a known pair on, each Guttman transform is
  // solved by conjugate gradients from the current layout (relative
  // residual 1e-10; O(m^2) a step) instead of by factoring V (O(m^3):
  // seconds an iteration at a few thousand sensors)
  int iterative_from = 512;
  // one per cue; empty: every cue ordinal
  std::vector<CueTransform> transforms = {};
};

struct CueFusionReport {
  int iterations = 0;
  // per cue, after the last iteration: its normalised stress (below) and
  // the weight it had
  std::vector<double> cue_stress;
  std::vector<double> cue_weight;
};

// Positions (n x dim) whose distances fit every cue's known pairs through a
// monotone curve of its own, from `start` (n x dim: the cues are nonmetric,
// so the start sets the scale and, the objective not being convex, the
// basin):
// - each iteration, for each cue c, the disparities h_c: the isotonic
//   regression of the current distances on the order of the cue's values
//   (ties ordered by the current distances: Kruskal's primary approach),
//   or with kInterval their line on the values, each known pair weighted 1
//   (the cues' `weights` are not read), scaled so that sum h_c^2 = sum d^2;
// - the cue's normalised stress s_c = sum (h_c - d)^2 / sum d^2 and its
//   weight a_c (1, then 1 / sqrt(s_c) of the iteration before with
//   adapt_weights);
// - a Guttman transform (smacof.hpp) towards the pairs' weighted mean
//   disparity sum_c a_c h_c / sum_c a_c, weight sum_c a_c over the cues that
//   know the pair.
// The result is centred and on its principal axes (as WeightedSmacof's).
// Sensors no cue knows a pair of sit at the origin (unmeasured_sensors);
// fewer than two others: kNotEnoughData. O(m log m + n^3) an iteration (m
// the known pairs). Throws std::invalid_argument for no cue, cues of
// different sizes, transforms neither empty nor one per cue, or a start of
// the wrong shape.
MappingResult FuseCues(std::span<const Dissimilarities> cues, const Matrix& start, int dim,
                       const CueFusionOptions& options = {}, CueFusionReport* report = nullptr);

// Scales `positions` (n x dim) by the factor whose distances fit the known
// values of `cue` best in least squares (sum d delta / sum d^2), so that a
// nonmetric layout comes out in the cue's unit; unchanged when no known pair
// has a distance.
void ScaleToFit(const Dissimilarities& cue, Matrix* positions);

}  // namespace bodyschema

#endif  // BODYSCHEMA_CUE_FUSION_HPP_
