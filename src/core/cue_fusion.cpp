// SMACOF of several cues: isotonic or interval disparities per cue, cue
// weights from their stress, Guttman transforms (cue_fusion.hpp).
#include "bodyschema/cue_fusion.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/principal_axes.hpp"
#include "core/thin_product.hpp"

namespace bodyschema {

std::vector<double> IsotonicRegression(std::span<const double> values,
                                       std::span<const double> weights) {
  if (values.size() != weights.size()) {
    throw std::invalid_argument("IsotonicRegression: values and weights differ in size");
  }
  for (double w : weights) {
    if (!(std::isfinite(w) && w >= 0.0)) {
      throw std::invalid_argument("IsotonicRegression: a weight is negative or not finite");
    }
  }
  // pools of adjacent values: their weighted mean, weight and length
  struct Pool {
    double mean, weight;
    size_t length;
  };
  std::vector<Pool> pools;
  pools.reserve(values.size());
  for (size_t k = 0; k < values.size(); ++k) {
    pools.push_back({values[k], weights[k], 1});
    while (pools.size() > 1 && pools[pools.size() - 2].mean > pools.back().mean) {
      const Pool last = pools.back();
      pools.pop_back();
      Pool& merged = pools.back();
      const double weight = merged.weight + last.weight;
      merged.mean = weight > 0.0 ? (merged.mean * merged.weight + last.mean * last.weight) / weight
                                 : 0.5 * (merged.mean + last.mean);
      merged.weight = weight;
      merged.length += last.length;
    }
  }
  std::vector<double> fit;
  fit.reserve(values.size());
  for (const Pool& pool : pools) fit.insert(fit.end(), pool.length, pool.mean);
  return fit;
}

std::vector<double> IntervalRegression(std::span<const double> values,
                                       std::span<const double> targets) {
  if (values.size() != targets.size()) {
    throw std::invalid_argument("IntervalRegression: values and targets differ in size");
  }
  const size_t count = values.size();
  if (count == 0) return {};
  // two passes: the means, then the centred sums (no cancellation)
  double value_mean = 0.0, target_mean = 0.0;
  for (size_t k = 0; k < count; ++k) {
    value_mean += values[k];
    target_mean += targets[k];
  }
  value_mean /= static_cast<double>(count);
  target_mean /= static_cast<double>(count);
  double cross = 0.0, squares = 0.0;
  for (size_t k = 0; k < count; ++k) {
    cross += (values[k] - value_mean) * (targets[k] - target_mean);
    squares += (values[k] - value_mean) * (values[k] - value_mean);
  }
  const double slope = squares > 0.0 && cross > 0.0 ? cross / squares : 0.0;
  std::vector<double> fit(count);
  for (size_t k = 0; k < count; ++k) {
    fit[k] = std::max(0.0, target_mean + slope * (values[k] - value_mean));
  }
  return fit;
}

namespace {

// One cue's known pairs among the active sensors (a < b, in row-major
// order), and their order by value found once: each iteration only orders
// the runs of equal values (ties) by the current distances.
struct CuePairs {
  std::vector<int> first, second;
  std::vector<double> value;
  std::vector<size_t> by_value;                 // pair indices, by value then index
  std::vector<std::pair<size_t, size_t>> ties;  // [begin, end) runs of by_value, >= 2 long
};

void CheckCues(std::span<const Dissimilarities> cues, const Matrix& start, int dim,
               const CueFusionOptions& options) {
  if (cues.empty()) throw std::invalid_argument("FuseCues: no cue");
  const int n = cues[0].num_sensors;
  for (const Dissimilarities& cue : cues) {
    if (cue.num_sensors != n || cue.values.rows != n || cue.values.cols != n ||
        cue.known.size() != static_cast<size_t>(n) * n) {
      throw std::invalid_argument("FuseCues: every cue must be n x n, of the same n");
    }
  }
  if (!options.transforms.empty() && options.transforms.size() != cues.size()) {
    throw std::invalid_argument("FuseCues: give one transform per cue, or none");
  }
  if (dim < 1 || start.rows != n || start.cols != dim) {
    throw std::invalid_argument("FuseCues: the start must be n x dim, dim >= 1");
  }
}

// The sensors some cue knows a pair of, and the others.
std::vector<int> ActiveSensors(std::span<const Dissimilarities> cues, MappingResult* result) {
  const int n = cues[0].num_sensors;
  std::vector<int> active;
  for (int i = 0; i < n; ++i) {
    bool any = false;
    for (const Dissimilarities& cue : cues) {
      for (int j = 0; j < n && !any; ++j) {
        any = i != j && cue.is_known(i, j) && std::isfinite(cue.values(i, j));
      }
    }
    (any ? active : result->unmeasured_sensors).push_back(i);
  }
  return active;
}

CuePairs KnownPairs(const Dissimilarities& cue, const std::vector<int>& active) {
  CuePairs pairs;
  const int m = static_cast<int>(active.size());
  for (int a = 0; a < m; ++a) {
    for (int b = a + 1; b < m; ++b) {
      const double v = cue.values(active[a], active[b]);
      if (!cue.is_known(active[a], active[b]) || !std::isfinite(v)) continue;
      pairs.first.push_back(a);
      pairs.second.push_back(b);
      pairs.value.push_back(v);
    }
  }
  pairs.by_value.resize(pairs.value.size());
  std::iota(pairs.by_value.begin(), pairs.by_value.end(), size_t{0});
  std::sort(pairs.by_value.begin(), pairs.by_value.end(), [&](size_t x, size_t y) {
    if (pairs.value[x] != pairs.value[y]) return pairs.value[x] < pairs.value[y];
    return x < y;
  });
  for (size_t begin = 0, end = 0; begin < pairs.by_value.size(); begin = end) {
    end = begin + 1;
    while (end < pairs.by_value.size() &&
           pairs.value[pairs.by_value[end]] == pairs.value[pairs.by_value[begin]]) {
      ++end;
    }
    if (end - begin >= 2) pairs.ties.emplace_back(begin, end);
  }
  return pairs;
}

// A cue's fit (by pair index) scaled to the distances' sum of squares: the
// disparities, added into `target` and `weight` (lower triangles: (b, a) for
// the pair a < b, in the pairs' order: contiguous) with weight `alpha`;
// returns the cue's normalised stress. The sums run in `order` (the
// ordinal fit's: the bits of summing its sorted pairs).
double AddFit(const std::vector<double>& fit, const std::vector<double>& pair_distance,
              std::span<const size_t> order, const CuePairs& pairs, double alpha,
              Eigen::MatrixXd* target, Eigen::MatrixXd* weight) {
  double distance_squares = 0.0, fit_squares = 0.0;
  for (size_t k : order) {
    distance_squares += pair_distance[k] * pair_distance[k];
    fit_squares += fit[k] * fit[k];
  }
  const double scale = fit_squares > 0.0 ? std::sqrt(distance_squares / fit_squares) : 0.0;
  double misfit = 0.0;
  for (size_t k : order) {
    const double h = fit[k] * scale;
    misfit += (h - pair_distance[k]) * (h - pair_distance[k]);
  }
  for (size_t k = 0; k < fit.size(); ++k) {
    const int a = pairs.first[k], b = pairs.second[k];
    (*target)(b, a) += alpha * (fit[k] * scale);
    (*weight)(b, a) += alpha;
  }
  return distance_squares > 0.0 ? misfit / distance_squares : 0.0;
}

// The cue's disparities into `target` and `weight` (AddFit); returns its
// normalised stress. kInterval: the line through the pairs' (value,
// distance). kOrdinal: the pairs are ordered by value, ties by distance,
// then by index (one strict order, so the fit is the same whatever sort
// finds it), and the distances in that order get their isotonic fit.
double AddDisparities(const CuePairs& pairs, CueTransform transform,
                      const Eigen::MatrixXd& distance, double alpha, Eigen::MatrixXd* target,
                      Eigen::MatrixXd* weight) {
  const size_t count = pairs.value.size();
  if (count == 0) return 0.0;
  std::vector<double> pair_distance(count);
  for (size_t k = 0; k < count; ++k) pair_distance[k] = distance(pairs.second[k], pairs.first[k]);
  if (transform == CueTransform::kInterval) {
    std::vector<size_t> by_index(count);
    std::iota(by_index.begin(), by_index.end(), size_t{0});
    return AddFit(IntervalRegression(pairs.value, pair_distance), pair_distance, by_index, pairs,
                  alpha, target, weight);
  }
  std::vector<size_t> order = pairs.by_value;
  for (const auto& [begin, end] : pairs.ties) {
    std::sort(order.begin() + static_cast<ptrdiff_t>(begin),
              order.begin() + static_cast<ptrdiff_t>(end), [&](size_t x, size_t y) {
                if (pair_distance[x] != pair_distance[y])
                  return pair_distance[x] < pair_distance[y];
                return x < y;
              });
  }
  std::vector<double> sorted(count);
  for (size_t k = 0; k < count; ++k) sorted[k] = pair_distance[order[k]];
  const std::vector<double> ones(count, 1.0);
  const std::vector<double> sorted_fit = IsotonicRegression(sorted, ones);
  // back to the pairs' order: each pair once, so the same sums
  std::vector<double> fit(count);
  for (size_t k = 0; k < count; ++k) fit[order[k]] = sorted_fit[k];
  return AddFit(fit, pair_distance, order, pairs, alpha, target, weight);
}

// Every pair's distance into `d` (m x m, allocated by the caller once).
void Distances(const Eigen::MatrixXd& x, Eigen::MatrixXd* distance) {
  const Eigen::Index m = x.rows();
  Eigen::MatrixXd& d = *distance;
  for (Eigen::Index a = 0; a < m; ++a) {
    d(a, a) = 0.0;
    for (Eigen::Index b = a + 1; b < m; ++b) d(a, b) = d(b, a) = (x.row(a) - x.row(b)).norm();
  }
}

// A Y = R for every column by conjugate gradients from Y = start, with
// A's diagonal as the preconditioner, to a residual of kIterativeTolerance
// times |R|. False if a column has not converged in m steps or A is not
// positive definite along the way (the caller factors A then).
constexpr double kIterativeTolerance = 1e-10;
bool SolveByConjugateGradients(const Eigen::MatrixXd& a, const Eigen::MatrixXd& rhs,
                               const Eigen::MatrixXd& start, Eigen::MatrixXd* solution) {
  const Eigen::Index m = a.rows(), columns = rhs.cols();
  const Eigen::VectorXd inverse_diagonal = a.diagonal().cwiseInverse();
  Eigen::MatrixXd y = start, r = rhs - internal::ThinProduct(a, y);
  Eigen::MatrixXd p = inverse_diagonal.asDiagonal() * r;
  Eigen::VectorXd rz(columns), limit(columns);
  for (Eigen::Index c = 0; c < columns; ++c) {
    rz(c) = r.col(c).dot(p.col(c));
    limit(c) = kIterativeTolerance * rhs.col(c).norm();
  }
  std::vector<char> done(static_cast<size_t>(columns), 0);
  for (Eigen::Index step = 0; step <= m; ++step) {
    bool all = true;
    for (Eigen::Index c = 0; c < columns; ++c) {
      done[c] = done[c] || r.col(c).norm() <= limit(c);
      all = all && done[c];
    }
    if (all) {
      *solution = std::move(y);
      return true;
    }
    const Eigen::MatrixXd ap = internal::ThinProduct(a, p);
    for (Eigen::Index c = 0; c < columns; ++c) {
      if (done[c]) continue;
      const double curvature = p.col(c).dot(ap.col(c));
      if (!(curvature > 0.0)) return false;
      const double step_length = rz(c) / curvature;
      y.col(c) += step_length * p.col(c);
      r.col(c) -= step_length * ap.col(c);
      const Eigen::VectorXd z = inverse_diagonal.cwiseProduct(r.col(c));
      const double next_rz = r.col(c).dot(z);
      p.col(c) = z + (next_rz / rz(c)) * p.col(c);
      rz(c) = next_rz;
    }
  }
  return false;
}

// One Guttman transform X <- V^+ B(X) X with the pairs' weights and targets
// (lower triangles): from `iterative_from` active sensors on by conjugate
// gradients from X (O(m^2) a step; V of near-complete cues is well
// conditioned), else (or if they fail) by factoring V (O(m^3)). False if V
// cannot be factored or X stops being finite. `v` and `b` are m x m scratch
// the caller allocates once (at 4,096 sensors each is 134 MB; afresh every
// iteration they cost 3% of the fit's time).
bool GuttmanStep(const Eigen::MatrixXd& weight, const Eigen::MatrixXd& target,
                 const Eigen::MatrixXd& distance, int iterative_from, Eigen::MatrixXd* x,
                 Eigen::MatrixXd* v_scratch, Eigen::MatrixXd* b_scratch) {
  const Eigen::Index m = x->rows();
  Eigen::MatrixXd &v = *v_scratch, &b = *b_scratch;
  v.setZero();
  b.setZero();
  for (Eigen::Index a = 0; a < m; ++a) {
    for (Eigen::Index c = a + 1; c < m; ++c) {
      const double w = weight(c, a);
      if (w <= 0.0) continue;
      v(a, c) = v(c, a) = -w;
      v(a, a) += w;
      v(c, c) += w;
      if (distance(c, a) <= 0.0) continue;
      // the pair's mean disparity target(c, a) / w, times w, over the distance
      const double entry = -target(c, a) / distance(c, a);
      b(a, c) = b(c, a) = entry;
      b(a, a) -= entry;
      b(c, c) -= entry;
    }
  }
  // V + 11^T / m, whose inverse acts as V^+ on B(X) X (its columns sum to zero)
  v.array() += 1.0 / static_cast<double>(m);
  const Eigen::MatrixXd rhs = internal::ThinProduct(b, *x);
  Eigen::MatrixXd next;
  if (m < iterative_from || !SolveByConjugateGradients(v, rhs, *x, &next)) {
    const Eigen::LDLT<Eigen::MatrixXd> solver(v);
    if (solver.info() != Eigen::Success) return false;
    next = solver.solve(rhs);
  }
  if (!next.allFinite()) return false;
  *x = std::move(next);
  return true;
}

}  // namespace

MappingResult FuseCues(std::span<const Dissimilarities> cues, const Matrix& start, int dim,
                       const CueFusionOptions& options, CueFusionReport* report) {
  CheckCues(cues, start, dim, options);
  const int n = cues[0].num_sensors;
  MappingResult result;
  result.positions = Matrix(n, dim);
  const std::vector<int> active = ActiveSensors(cues, &result);
  const int m = static_cast<int>(active.size());
  if (m < 2) {
    result.status = MappingStatus::kNotEnoughData;
    result.message = "fewer than two sensors have a measured pair: no positions yet";
    return result;
  }
  std::vector<CuePairs> pairs;
  for (const Dissimilarities& cue : cues) pairs.push_back(KnownPairs(cue, active));
  Eigen::MatrixXd x(m, dim);
  for (int a = 0; a < m; ++a) {
    for (int c = 0; c < dim; ++c) x(a, c) = start(active[a], c);
  }
  if (!x.allFinite()) throw std::invalid_argument("FuseCues: the start is not finite");
  if (x.norm() == 0.0) {  // one point: spread it, as WeightedSmacof does
    for (int a = 0; a < m; ++a) {
      for (int c = 0; c < dim; ++c) x(a, c) = std::cos(0.7548776662 * (a + 1) * (c + 1));
    }
  }
  std::vector<double> alpha(cues.size(), 1.0), used = alpha, stress(cues.size(), 0.0);
  // each iteration's m x m arrays, allocated once (GuttmanStep)
  Eigen::MatrixXd distance(m, m), target(m, m), weight(m, m), v(m, m), b(m, m);
  int iteration = 0;
  while (iteration < options.max_iterations) {
    Distances(x, &distance);
    target.setZero();
    weight.setZero();
    for (size_t c = 0; c < cues.size(); ++c) {
      const CueTransform transform =
          options.transforms.empty() ? CueTransform::kOrdinal : options.transforms[c];
      stress[c] = AddDisparities(pairs[c], transform, distance, alpha[c], &target, &weight);
    }
    const Eigen::MatrixXd before = x;
    if (!GuttmanStep(weight, target, distance, options.iterative_from, &x, &v, &b)) {
      result.status = MappingStatus::kFailed;
      result.message = "nonmetric SMACOF: an iteration gave a value that is not finite";
      return result;
    }
    ++iteration;
    used = alpha;
    if (options.adapt_weights) {
      for (size_t c = 0; c < cues.size(); ++c)
        alpha[c] = 1.0 / std::sqrt(std::max(stress[c], 1e-6));
    }
    const double size = x.norm() / std::sqrt(static_cast<double>(m));
    if ((x - before).cwiseAbs().maxCoeff() <= options.tolerance * size) break;
  }
  if (report) *report = CueFusionReport{iteration, stress, used};
  internal::PlaceOnPrincipalAxes(std::move(x), active, dim, &result.positions);
  return result;
}

void ScaleToFit(const Dissimilarities& cue, Matrix* positions) {
  const int n = cue.num_sensors;
  if (positions->rows != n) throw std::invalid_argument("ScaleToFit: n x dim positions");
  double cross = 0.0, squares = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!cue.is_known(i, j) || !std::isfinite(cue.values(i, j))) continue;
      double d2 = 0.0;
      for (int c = 0; c < positions->cols; ++c) {
        const double e = (*positions)(i, c) - (*positions)(j, c);
        d2 += e * e;
      }
      cross += std::sqrt(d2) * cue.values(i, j);
      squares += d2;
    }
  }
  if (!(squares > 0.0) || !(cross > 0.0)) return;
  for (double& v : positions->data) v *= cross / squares;
}

}  // namespace bodyschema
