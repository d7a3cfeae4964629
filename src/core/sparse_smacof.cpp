// Weighted SMACOF over a list of pairs: a landmark start along shortest paths,
// Guttman transforms solved by conjugate gradients on the sparse V.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "bodyschema/mds.hpp"
#include "bodyschema/smacof.hpp"
#include "core/guttman_loop.hpp"
#include "core/landmarks.hpp"
#include "core/principal_axes.hpp"
#include "core/scaling.hpp"

namespace bodyschema {
namespace sparse_smacof {

bool Usable(const SparsePair& p) { return std::isfinite(p.weight) && p.weight > 0.0; }

// Each pair 0 <= i < j < n, once; else std::invalid_argument.
void CheckPairList(const SparseDissimilarities& d) {
  std::vector<std::pair<int, int>> listed;
  for (const SparsePair& p : d.pairs) {
    if (p.i < 0 || p.j >= d.num_sensors || p.i >= p.j) {
      throw std::invalid_argument("SparseWeightedSmacof: pair (" + std::to_string(p.i) + ", " +
                                  std::to_string(p.j) + ") must have 0 <= i < j < n");
    }
    listed.push_back({p.i, p.j});
  }
  std::sort(listed.begin(), listed.end());
  if (std::adjacent_find(listed.begin(), listed.end()) != listed.end()) {
    throw std::invalid_argument("SparseWeightedSmacof: a pair is listed twice");
  }
}

// One unordered pair of active sensors (a < b, their rows in the fit).
struct Edge {
  int a = 0, b = 0;
  double weight = 0.0, delta = 0.0;
};

// The fit's pairs, each also as a neighbour list of both ends (CSR).
struct Graph {
  int size = 0;
  std::vector<Edge> edges;
  std::vector<int> offsets, neighbours;  // neighbours[offsets[a] .. offsets[a + 1])
  std::vector<double> weights, deltas;   // of those
  std::vector<double> diagonal;          // V's diagonal + 1 / size: the preconditioner
  double mean_known = 0.0;
  std::vector<int> group;  // each row's group of the known pairs, 0 .. groups - 1
  int groups = 0;
};

int FindRoot(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

// The known pairs' groups tied, consecutive ones by one pair of tiny weight.
void TieGroups(Graph* graph) {
  std::vector<int> parent(graph->size);
  std::iota(parent.begin(), parent.end(), 0);
  double weight_sum = 0.0;
  for (const Edge& e : graph->edges) {
    parent[FindRoot(parent, e.a)] = FindRoot(parent, e.b);
    weight_sum += e.weight;
  }
  const double tiny = 1e-6 * weight_sum / static_cast<double>(graph->edges.size());
  std::vector<int> representatives;  // the lowest row of each group, in order
  std::vector<int> group_of_root(graph->size, -1);
  graph->group.resize(graph->size);
  for (int a = 0; a < graph->size; ++a) {
    int& group = group_of_root[FindRoot(parent, a)];
    if (group < 0) group = static_cast<int>(representatives.size()), representatives.push_back(a);
    graph->group[a] = group;
  }
  graph->groups = static_cast<int>(representatives.size());
  for (size_t g = 1; g < representatives.size(); ++g) {
    graph->edges.push_back({representatives[g - 1], representatives[g], tiny, graph->mean_known});
  }
}

Graph BuildGraph(const std::vector<const SparsePair*>& pairs, const std::vector<int>& row_of,
                 int size) {
  Graph graph;
  graph.size = size;
  double known_sum = 0.0;
  for (const SparsePair* p : pairs) {
    graph.edges.push_back({row_of[p->i], row_of[p->j], p->weight, p->dissimilarity});
    known_sum += p->dissimilarity;
  }
  graph.mean_known = known_sum / static_cast<double>(pairs.size());
  TieGroups(&graph);
  std::vector<int> degree(size, 0);
  for (const Edge& e : graph.edges) ++degree[e.a], ++degree[e.b];
  graph.offsets.assign(size + 1, 0);
  for (int a = 0; a < size; ++a) graph.offsets[a + 1] = graph.offsets[a] + degree[a];
  graph.neighbours.resize(graph.offsets.back());
  graph.weights.resize(graph.offsets.back());
  graph.deltas.resize(graph.offsets.back());
  graph.diagonal.assign(size, 1.0 / size);
  std::vector<int> fill(graph.offsets.begin(), graph.offsets.end() - 1);
  for (const Edge& e : graph.edges) {
    for (const auto& [from, to] : {std::pair(e.a, e.b), std::pair(e.b, e.a)}) {
      const int k = fill[from]++;
      graph.neighbours[k] = to;
      graph.weights[k] = e.weight;
      graph.deltas[k] = e.delta;
      graph.diagonal[from] += e.weight;
    }
  }
  return graph;
}

// Shortest paths from `source` along the pairs (Dijkstra; the ties make the
// graph connected).
std::vector<double> PathsFrom(const Graph& graph, int source) {
  std::vector<double> distance(graph.size, std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  distance[source] = 0.0;
  queue.push({0.0, source});
  while (!queue.empty()) {
    const auto [d, a] = queue.top();
    queue.pop();
    if (d > distance[a]) continue;
    for (int k = graph.offsets[a]; k < graph.offsets[a + 1]; ++k) {
      const double through = d + graph.deltas[k];
      if (through < distance[graph.neighbours[k]]) {
        distance[graph.neighbours[k]] = through;
        queue.push({through, graph.neighbours[k]});
      }
    }
  }
  return distance;
}

// Landmark MDS of the shortest paths: landmarks farthest-first from the row
// farthest from row 0 (ties to the lower row).
MappingResult LandmarkStart(const Graph& graph, int dim, int landmarks) {
  const int m = std::min(graph.size, std::max(landmarks, dim + 1));
  auto farthest = [&](const std::vector<double>& from) {
    return static_cast<int>(std::max_element(from.begin(), from.end()) - from.begin());
  };
  std::vector<int> chosen = {farthest(PathsFrom(graph, 0))};
  std::vector<std::vector<double>> rows;
  std::vector<double> nearest(graph.size, std::numeric_limits<double>::infinity());
  while (true) {
    rows.push_back(PathsFrom(graph, chosen.back()));
    for (int a = 0; a < graph.size; ++a) nearest[a] = std::min(nearest[a], rows.back()[a]);
    if (static_cast<int>(chosen.size()) == m) break;
    chosen.push_back(farthest(nearest));  // a landmark is at 0: never chosen twice
  }
  double largest = 0.0;
  for (const std::vector<double>& row : rows) {
    for (double v : row) largest = std::max(largest, v);
  }
  const int shift = internal::NormalisingShift(largest);
  Matrix landmark_d(m, m), to_landmarks(graph.size, m);
  for (int l = 0; l < m; ++l) {
    for (int b = 0; b < m; ++b) {
      // symmetric by construction: the two directions' paths averaged
      landmark_d(l, b) = std::ldexp(0.5 * (rows[l][chosen[b]] + rows[b][chosen[l]]), shift);
    }
    for (int a = 0; a < graph.size; ++a) to_landmarks(a, l) = std::ldexp(rows[l][a], shift);
  }
  return internal::TriangulateFromLandmarks(landmark_d, to_landmarks, dim, shift);
}

// The start of a fit whose pairs fall apart into groups: each group's own
// landmark start, the groups side by side along the first axis, a mean
// dissimilarity apart (one start of all would fold them onto each other).
MappingResult GroupedStart(const std::vector<const SparsePair*>& pairs,
                           const std::vector<int>& row_of, const Graph& graph, int dim,
                           int landmarks) {
  MappingResult start;
  start.positions = Matrix(graph.size, dim);
  std::vector<int> local_row(row_of.size(), -1);
  double offset = 0.0;
  for (int g = 0; g < graph.groups; ++g) {
    std::vector<int> rows;  // the group's rows of the fit
    for (size_t i = 0; i < row_of.size(); ++i) {
      if (row_of[i] >= 0 && graph.group[row_of[i]] == g) {
        local_row[i] = static_cast<int>(rows.size());
        rows.push_back(row_of[i]);
      }
    }
    std::vector<const SparsePair*> own;
    for (const SparsePair* p : pairs) {
      if (graph.group[row_of[p->i]] == g) own.push_back(p);
    }
    const MappingResult part =
        LandmarkStart(BuildGraph(own, local_row, static_cast<int>(rows.size())), dim, landmarks);
    if (part.status != MappingStatus::kOk) return part;
    double low = 0.0, high = 0.0;
    for (size_t a = 0; a < rows.size(); ++a) {
      low = std::min(low, part.positions(static_cast<int>(a), 0));
      high = std::max(high, part.positions(static_cast<int>(a), 0));
    }
    if (g > 0) offset += graph.mean_known - low;
    for (size_t a = 0; a < rows.size(); ++a) {
      for (int c = 0; c < dim; ++c)
        start.positions(rows[a], c) = part.positions(static_cast<int>(a), c);
      start.positions(rows[a], 0) += offset;
    }
    offset += high;
    for (size_t i = 0; i < row_of.size(); ++i) {
      if (local_row[i] >= 0) local_row[i] = -1;
    }
  }
  return start;
}

double Stress(const Graph& graph, const Eigen::MatrixXd& x) {
  double residual = 0.0, norm = 0.0;
  for (const Edge& e : graph.edges) {
    const double r = (x.row(e.a) - x.row(e.b)).norm() - e.delta;
    residual += e.weight * r * r;
    norm += e.weight * e.delta * e.delta;
  }
  return norm > 0.0 ? residual / norm : 0.0;
}

// B(X) X: row a is sum_b w_ab delta_ab / d_ab (x_a - x_b) over pairs at d > 0.
Eigen::MatrixXd GuttmanRightHandSide(const Graph& graph, const Eigen::MatrixXd& x) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(x.rows(), x.cols());
  for (int a = 0; a < graph.size; ++a) {
    for (int k = graph.offsets[a]; k < graph.offsets[a + 1]; ++k) {
      const int b = graph.neighbours[k];
      const double d = (x.row(a) - x.row(b)).norm();
      if (d > 0.0) out.row(a) += graph.weights[k] * graph.deltas[k] / d * (x.row(a) - x.row(b));
    }
  }
  return out;
}

// (V + 11^T / size) y, as WeightedSmacof factors it.
void ApplyV(const Graph& graph, const Eigen::VectorXd& y, Eigen::VectorXd* out) {
  const double mean = y.sum() / graph.size;
  for (int a = 0; a < graph.size; ++a) {
    double sum = mean;
    for (int k = graph.offsets[a]; k < graph.offsets[a + 1]; ++k) {
      sum += graph.weights[k] * (y[a] - y[graph.neighbours[k]]);
    }
    (*out)[a] = sum;
  }
}

// Jacobi-preconditioned conjugate gradients from `x` (V is positive definite
// with the 11^T / size term). False if it did not reach the tolerance.
bool SolveV(const Graph& graph, const Eigen::VectorXd& rhs, double tolerance, Eigen::VectorXd* x) {
  const double target = tolerance * rhs.norm();
  Eigen::VectorXd r(graph.size), z(graph.size), p(graph.size), vp(graph.size);
  ApplyV(graph, *x, &vp);
  r = rhs - vp;
  const Eigen::Map<const Eigen::VectorXd> diagonal(graph.diagonal.data(), graph.size);
  z = r.cwiseQuotient(diagonal);
  p = z;
  double rz = r.dot(z);
  const int limit = 10 * graph.size + 100;
  for (int step = 0; step < limit; ++step) {
    if (r.norm() <= target) return true;
    ApplyV(graph, p, &vp);
    const double curvature = p.dot(vp);
    if (!(curvature > 0.0)) return r.norm() <= target;
    const double alpha = rz / curvature;
    *x += alpha * p;
    r -= alpha * vp;
    z = r.cwiseQuotient(diagonal);
    const double next_rz = r.dot(z);
    p = z + (next_rz / rz) * p;
    rz = next_rz;
  }
  return r.norm() <= target;
}

// WeightedSmacof's loop with the sparse solve. False (and `result` says
// why) on failure.
bool Iterate(const Graph& graph, const SparseSmacofOptions& options, Eigen::MatrixXd* x,
             SmacofReport* report, MappingResult* result) {
  auto transform = [&](const Eigen::MatrixXd& current) {
    const Eigen::MatrixXd rhs = GuttmanRightHandSide(graph, current);
    Eigen::MatrixXd next = current;
    for (int c = 0; c < current.cols(); ++c) {
      Eigen::VectorXd column = next.col(c);
      SolveV(graph, rhs.col(c), options.solve_tolerance, &column);
      next.col(c) = column;
    }
    return next;
  };
  return internal::GuttmanLoop(
      options, transform,
      [&](const Eigen::MatrixXd& positions) { return Stress(graph, positions); }, x, report,
      result);
}

}  // namespace sparse_smacof

double SparseWeightedStress(const SparseDissimilarities& dissimilarities, const Matrix& positions) {
  if (positions.rows != dissimilarities.num_sensors) {
    throw std::invalid_argument("SparseWeightedStress: one row per sensor");
  }
  double residual = 0.0, norm = 0.0;
  for (const SparsePair& p : dissimilarities.pairs) {
    if (!sparse_smacof::Usable(p)) continue;
    double squared = 0.0;
    for (int c = 0; c < positions.cols; ++c) {
      const double diff = positions(p.i, c) - positions(p.j, c);
      squared += diff * diff;
    }
    const double r = std::sqrt(squared) - p.dissimilarity;
    residual += p.weight * r * r;
    norm += p.weight * p.dissimilarity * p.dissimilarity;
  }
  return norm > 0.0 ? residual / norm : 0.0;
}

MappingResult SparseWeightedSmacof(const SparseDissimilarities& dissimilarities, int dim,
                                   const SparseSmacofOptions& options, SmacofReport* report) {
  const int n = dissimilarities.num_sensors;
  if (dim < 1 || n < 0) throw std::invalid_argument("SparseWeightedSmacof: n >= 0, dim >= 1");
  sparse_smacof::CheckPairList(dissimilarities);
  if (report) *report = SmacofReport{};
  MappingResult result;
  result.positions = Matrix(n, dim);
  std::vector<const SparsePair*> usable;
  std::vector<int> row_of(n, -1), active;
  for (const SparsePair& p : dissimilarities.pairs) {
    if (!sparse_smacof::Usable(p)) continue;
    if (!(std::isfinite(p.dissimilarity) && p.dissimilarity >= 0.0)) {
      result.status = MappingStatus::kFailed;
      result.message = "SMACOF: dissimilarity (" + std::to_string(p.i) + ", " +
                       std::to_string(p.j) + ") is not a finite non-negative number";
      return result;
    }
    usable.push_back(&p);
    row_of[p.i] = row_of[p.j] = 0;
  }
  for (int i = 0; i < n; ++i) {
    if (row_of[i] < 0) {
      result.unmeasured_sensors.push_back(i);
    } else {
      row_of[i] = static_cast<int>(active.size());
      active.push_back(i);
    }
  }
  if (active.size() < 2) {
    result.status = MappingStatus::kNotEnoughData;
    result.message = "fewer than two sensors have a measured pair: no positions yet";
    return result;
  }
  const sparse_smacof::Graph graph =
      sparse_smacof::BuildGraph(usable, row_of, static_cast<int>(active.size()));
  const int m = graph.size;
  Eigen::MatrixXd x(m, dim);
  if (options.start) {
    if (options.start->rows != n || options.start->cols != dim) {
      throw std::invalid_argument("SparseWeightedSmacof: the start must be n x dim");
    }
    for (int a = 0; a < m; ++a) {
      for (int c = 0; c < dim; ++c) x(a, c) = (*options.start)(active[a], c);
    }
  } else {
    const MappingResult start =
        graph.groups > 1
            ? sparse_smacof::GroupedStart(usable, row_of, graph, dim, options.landmarks)
            : sparse_smacof::LandmarkStart(graph, dim, options.landmarks);
    if (start.status != MappingStatus::kOk) {
      result.status = start.status;
      result.message = start.message;
      return result;
    }
    for (int a = 0; a < m; ++a) {
      for (int c = 0; c < dim; ++c) x(a, c) = start.positions(a, c);
    }
  }
  if (x.norm() == 0.0) {  // one point: spread apart, as WeightedSmacof does
    for (int a = 0; a < m; ++a) {
      for (int c = 0; c < dim; ++c)
        x(a, c) = std::cos(0.7548776662 * (a + 1) * (c + 1)) * graph.mean_known;
    }
  }
  if (!sparse_smacof::Iterate(graph, options, &x, report, &result)) return result;
  if (!options.principal_axes) {
    for (int a = 0; a < m; ++a) {
      for (int c = 0; c < dim; ++c) result.positions(active[a], c) = x(a, c);
    }
    return result;
  }
  internal::PlaceOnPrincipalAxes(std::move(x), active, dim, &result.positions);
  return result;
}

}  // namespace bodyschema
