// Isomap: a neighbour graph of the known pairs, its shortest paths, then
// classical MDS.
#include "bodyschema/isomap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <utility>
#include <vector>

#include "bodyschema/mds.hpp"

namespace bodyschema {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kDefaultNeighbours = 8;
// a mutual candidate's k is at most this share of the sensors
constexpr int kLocalShare = 4;
// ChooseNeighbourGraph's candidates, in order: the fixed default first, so
// that where every candidate gives its graph (a few sensors) nothing changes
constexpr NeighbourGraph kCandidateGraphs[] = {{8, false}, {4, true},  {5, true}, {6, true},
                                               {8, true},  {10, true}, {12, true}};

struct Link {
  int to;
  double length;
};

bool Known(const Dissimilarities& d, int i, int j) {
  return i != j && d.is_known(i, j) && std::isfinite(d.values(i, j));
}

int Root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Each sensor's k nearest known pairs (ties to the lower index), linked if
// either end chose them (or, mutual, both), then the shortest known pairs
// that join the groups those links leave apart: the links as (i, j), i < j,
// in order.
std::vector<std::pair<int, int>> NeighbourLinks(const Dissimilarities& d, NeighbourGraph graph) {
  const int n = d.num_sensors;
  std::vector<std::vector<char>> chose(n, std::vector<char>(n, 0));
  std::vector<std::pair<double, int>> candidates;
  for (int i = 0; i < n; ++i) {
    candidates.clear();
    for (int j = 0; j < n; ++j) {
      if (Known(d, i, j)) candidates.emplace_back(d.values(i, j), j);
    }
    const size_t take = std::min(candidates.size(), static_cast<size_t>(graph.neighbours));
    std::partial_sort(candidates.begin(), candidates.begin() + take, candidates.end());
    for (size_t c = 0; c < take; ++c) chose[i][candidates[c].second] = 1;
  }
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::pair<int, int>> links;
  std::vector<std::pair<double, std::pair<int, int>>> across;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (graph.mutual ? chose[i][j] && chose[j][i] : chose[i][j] || chose[j][i]) {
        links.push_back({i, j});
        parent[Root(parent, i)] = Root(parent, j);
      }
    }
  }
  // Kruskal over the pairs between groups, shortest first
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (Known(d, i, j) && Root(parent, i) != Root(parent, j)) {
        across.push_back({d.values(i, j), {i, j}});
      }
    }
  }
  std::sort(across.begin(), across.end());
  for (const auto& [length, pair] : across) {
    const int a = Root(parent, pair.first), b = Root(parent, pair.second);
    if (a == b) continue;
    parent[a] = b;
    links.push_back(pair);
  }
  std::sort(links.begin(), links.end());
  return links;
}

// Dijkstra from each sensor over `links`.
Matrix ShortestPaths(const Dissimilarities& d, const std::vector<std::pair<int, int>>& links) {
  const int n = d.num_sensors;
  std::vector<std::vector<Link>> graph(n);
  for (const auto& [i, j] : links) {
    graph[i].push_back({j, d.values(i, j)});
    graph[j].push_back({i, d.values(j, i)});
  }
  for (auto& out : graph) {
    std::sort(out.begin(), out.end(), [](const Link& a, const Link& b) { return a.to < b.to; });
  }
  Matrix geodesic(n, n);
  std::fill(geodesic.data.begin(), geodesic.data.end(), kInfinity);
  using Item = std::pair<double, int>;
  for (int source = 0; source < n; ++source) {
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    geodesic(source, source) = 0.0;
    queue.push({0.0, source});
    while (!queue.empty()) {
      const auto [distance, at] = queue.top();
      queue.pop();
      if (distance > geodesic(source, at)) continue;
      for (const Link& link : graph[at]) {
        const double through = distance + link.length;
        if (through < geodesic(source, link.to)) {
          geodesic(source, link.to) = through;
          queue.push({through, link.to});
        }
      }
    }
  }
  // rounding may differ between the two directions: the smaller for both
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      geodesic(i, j) = geodesic(j, i) = std::min(geodesic(i, j), geodesic(j, i));
    }
  }
  return geodesic;
}

// The sensors with a known pair, in order.
std::vector<int> MeasuredSensors(const Dissimilarities& d) {
  std::vector<int> measured;
  for (int i = 0; i < d.num_sensors; ++i) {
    bool any = false;
    for (int j = 0; j < d.num_sensors && !any; ++j) any = Known(d, i, j);
    if (any) measured.push_back(i);
  }
  return measured;
}

void CheckSizes(const Dissimilarities& d, int neighbours) {
  const size_t nn = static_cast<size_t>(d.num_sensors) * d.num_sensors;
  if (neighbours < 0 || d.num_sensors < 0 || d.values.rows != d.num_sensors ||
      d.values.cols != d.num_sensors || d.known.size() != nn) {
    throw std::invalid_argument("Isomap: n x n dissimilarities and known; neighbours >= 0");
  }
}

// The geodesics among `active`, those no path joins as if 1.5 times the
// largest apart.
Matrix Reduced(const Matrix& geodesic, const std::vector<int>& active) {
  const int m = static_cast<int>(active.size());
  double largest = 0.0;
  for (int a : active) {
    for (int b : active) {
      if (std::isfinite(geodesic(a, b))) largest = std::max(largest, geodesic(a, b));
    }
  }
  Matrix reduced(m, m);
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      const double g = geodesic(active[a], active[b]);
      reduced(a, b) = std::isfinite(g) ? g : 1.5 * largest;
    }
  }
  return reduced;
}

// 1 - r^2 between the geodesics of the pairs a path joins and the distances
// of their classical MDS layout; 1 where the layout fails or r is undefined.
double ResidualVariance(const Matrix& geodesic, const std::vector<int>& active, int dim) {
  const MappingResult layout = ClassicalMds(Reduced(geodesic, active), dim);
  if (layout.status != MappingStatus::kOk) return 1.0;
  const int m = static_cast<int>(active.size());
  double count = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (int a = 0; a < m; ++a) {
    for (int b = a + 1; b < m; ++b) {
      const double x = geodesic(active[a], active[b]);
      if (!std::isfinite(x)) continue;
      double y = 0.0;
      for (int c = 0; c < dim; ++c) {
        y += (layout.positions(a, c) - layout.positions(b, c)) *
             (layout.positions(a, c) - layout.positions(b, c));
      }
      y = std::sqrt(y);
      count += 1, sx += x, sy += y, sxx += x * x, syy += y * y, sxy += x * y;
    }
  }
  if (count < 2) return 1.0;
  const double vx = sxx - sx * sx / count, vy = syy - sy * sy / count;
  const double cxy = sxy - sx * sy / count;
  if (!(vx > 0.0 && vy > 0.0)) return 1.0;
  return 1.0 - cxy * cxy / (vx * vy);
}

}  // namespace

int IsomapNeighbours(int neighbours, int measured) {
  const int most = std::max(1, measured - 1);
  return std::min(neighbours == 0 ? kDefaultNeighbours : neighbours, most);
}

Matrix GeodesicDistances(const Dissimilarities& d, NeighbourGraph graph) {
  CheckSizes(d, graph.neighbours);
  return ShortestPaths(d, NeighbourLinks(d, graph));
}

NeighbourGraph ChooseNeighbourGraph(const Dissimilarities& d, int dim, int neighbours) {
  CheckSizes(d, neighbours);
  if (dim < 1) throw std::invalid_argument("Isomap: dim >= 1");
  const std::vector<int> active = MeasuredSensors(d);
  const int measured = static_cast<int>(active.size());
  if (neighbours > 0) return {IsomapNeighbours(neighbours, measured), false};
  NeighbourGraph best{IsomapNeighbours(0, measured), false};
  if (measured < 3) return best;
  double least = kInfinity;
  std::vector<std::vector<std::pair<int, int>>> tried;
  for (NeighbourGraph candidate : kCandidateGraphs) {
    // a sparser graph only where its links are local: at most a quarter of
    // the sensors (among a few, dropping links only loses constraints, and
    // the residual variance rewards that)
    if (candidate.mutual && kLocalShare * candidate.neighbours > measured) continue;
    candidate.neighbours = std::min(candidate.neighbours, measured - 1);
    auto links = NeighbourLinks(d, candidate);
    if (std::find(tried.begin(), tried.end(), links) != tried.end()) continue;
    const Matrix geodesic = ShortestPaths(d, links);
    tried.push_back(std::move(links));
    const double residual = ResidualVariance(geodesic, active, dim);
    if (residual < least) least = residual, best = candidate;
  }
  return best;
}

MappingResult Isomap(const Dissimilarities& d, int dim, int neighbours) {
  return Isomap(d, dim, ChooseNeighbourGraph(d, dim, neighbours));
}

MappingResult Isomap(const Dissimilarities& d, int dim, NeighbourGraph graph) {
  CheckSizes(d, graph.neighbours);
  if (dim < 1) throw std::invalid_argument("Isomap: dim >= 1");
  const int n = d.num_sensors;
  MappingResult result;
  result.positions = Matrix(n, dim);
  result.neighbour_graph = graph;
  const std::vector<int> active = MeasuredSensors(d);
  for (int i = 0, a = 0; i < n; ++i) {
    if (a < static_cast<int>(active.size()) && active[a] == i) {
      ++a;
    } else {
      result.unmeasured_sensors.push_back(i);
    }
  }
  const int m = static_cast<int>(active.size());
  if (m < 2) {
    result.status = MappingStatus::kNotEnoughData;
    result.message = "fewer than two sensors have a measured pair: no positions yet";
    return result;
  }
  const Matrix geodesic = GeodesicDistances(d, graph);
  MappingResult mapped = ClassicalMds(Reduced(geodesic, active), dim);
  result.status = mapped.status;
  result.message = std::move(mapped.message);
  if (mapped.status != MappingStatus::kOk) return result;
  for (int a = 0; a < m; ++a) {
    for (int c = 0; c < dim; ++c) result.positions(active[a], c) = mapped.positions(a, c);
  }
  return result;
}

}  // namespace bodyschema
