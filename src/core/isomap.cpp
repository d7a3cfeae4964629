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
#include "core/landmarks.hpp"
#include "core/scaling.hpp"

namespace bodyschema {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kDefaultNeighbours = 8;
// a mutual candidate's k is at most this share of the sensors
constexpr int kLocalShare = 4;
// above this many sensors the residual variance is the landmark form's
constexpr int kFullResidualUpTo = 512;
constexpr int kResidualLandmarks = 128;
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

// Dijkstra over `links` from each of `sources`: row s holds sources[s]'s
// distances to every sensor.
Matrix PathsFrom(const Dissimilarities& d, const std::vector<std::pair<int, int>>& links,
                 const std::vector<int>& sources) {
  const int n = d.num_sensors;
  std::vector<std::vector<Link>> graph(n);
  for (const auto& [i, j] : links) {
    graph[i].push_back({j, d.values(i, j)});
    graph[j].push_back({i, d.values(j, i)});
  }
  for (auto& out : graph) {
    std::sort(out.begin(), out.end(), [](const Link& a, const Link& b) { return a.to < b.to; });
  }
  Matrix paths(static_cast<int>(sources.size()), n);
  std::fill(paths.data.begin(), paths.data.end(), kInfinity);
  using Item = std::pair<double, int>;
  for (int s = 0; s < static_cast<int>(sources.size()); ++s) {
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    paths(s, sources[s]) = 0.0;
    queue.push({0.0, sources[s]});
    while (!queue.empty()) {
      const auto [distance, at] = queue.top();
      queue.pop();
      if (distance > paths(s, at)) continue;
      for (const Link& link : graph[at]) {
        const double through = distance + link.length;
        if (through < paths(s, link.to)) {
          paths(s, link.to) = through;
          queue.push({through, link.to});
        }
      }
    }
  }
  return paths;
}

// Every sensor's shortest paths over `links` (n x n).
Matrix ShortestPaths(const Dissimilarities& d, const std::vector<std::pair<int, int>>& links) {
  std::vector<int> everyone(d.num_sensors);
  std::iota(everyone.begin(), everyone.end(), 0);
  Matrix geodesic = PathsFrom(d, links, everyone);
  // rounding may differ between the two directions: the smaller for both
  for (int i = 0; i < d.num_sensors; ++i) {
    for (int j = i + 1; j < d.num_sensors; ++j) {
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

// 1 - r^2 of pairs (x, y) added one at a time; 1 where r is undefined.
class ResidualOfFit {
 public:
  void Add(double x, double y) {
    count_ += 1, sx_ += x, sy_ += y, sxx_ += x * x, syy_ += y * y, sxy_ += x * y;
  }
  double Value() const {
    if (count_ < 2) return 1.0;
    const double vx = sxx_ - sx_ * sx_ / count_, vy = syy_ - sy_ * sy_ / count_;
    const double cxy = sxy_ - sx_ * sy_ / count_;
    return vx > 0.0 && vy > 0.0 ? 1.0 - cxy * cxy / (vx * vy) : 1.0;
  }

 private:
  double count_ = 0, sx_ = 0, sy_ = 0, sxx_ = 0, syy_ = 0, sxy_ = 0;
};

double Distance(const Matrix& positions, int a, int b) {
  double sum = 0.0;
  for (int c = 0; c < positions.cols; ++c) {
    sum += (positions(a, c) - positions(b, c)) * (positions(a, c) - positions(b, c));
  }
  return std::sqrt(sum);
}

// The residual variance of `links`' Isomap layout: 1 - r^2 between the
// geodesics of the pairs a path joins and the layout's distances; 1 where
// the layout fails. Up to kFullResidualUpTo sensors every pair's; above, the
// landmark form's (de Silva and Tenenbaum 2003): paths from
// kResidualLandmarks sensors spread over the indices, the others
// triangulated from them, the pairs of a landmark and a sensor.
double ResidualVariance(const Dissimilarities& d, const std::vector<std::pair<int, int>>& links,
                        const std::vector<int>& active, int dim) {
  const int m = static_cast<int>(active.size());
  ResidualOfFit fit;
  if (m <= kFullResidualUpTo) {
    const Matrix geodesic = ShortestPaths(d, links);
    const MappingResult layout = ClassicalMds(Reduced(geodesic, active), dim);
    if (layout.status != MappingStatus::kOk) return 1.0;
    for (int a = 0; a < m; ++a) {
      for (int b = a + 1; b < m; ++b) {
        const double x = geodesic(active[a], active[b]);
        if (std::isfinite(x)) fit.Add(x, Distance(layout.positions, a, b));
      }
    }
    return fit.Value();
  }
  std::vector<int> landmark(kResidualLandmarks), sources(kResidualLandmarks);
  for (int l = 0; l < kResidualLandmarks; ++l) {
    landmark[l] = static_cast<int>(static_cast<int64_t>(l) * m / kResidualLandmarks);
    sources[l] = active[landmark[l]];
  }
  const Matrix paths = PathsFrom(d, links, sources);
  double largest = 0.0;
  for (double v : paths.data) {
    if (std::isfinite(v)) largest = std::max(largest, v);
  }
  const int shift = internal::NormalisingShift(1.5 * largest);
  auto scaled = [&](double v) { return std::ldexp(std::isfinite(v) ? v : 1.5 * largest, shift); };
  Matrix landmark_d(kResidualLandmarks, kResidualLandmarks), to_landmarks(m, kResidualLandmarks);
  for (int l = 0; l < kResidualLandmarks; ++l) {
    for (int k = 0; k < kResidualLandmarks; ++k) {
      landmark_d(l, k) = scaled(std::min(paths(l, sources[k]), paths(k, sources[l])));
    }
    for (int a = 0; a < m; ++a) to_landmarks(a, l) = scaled(paths(l, active[a]));
  }
  const MappingResult layout =
      internal::TriangulateFromLandmarks(landmark_d, to_landmarks, dim, shift);
  if (layout.status != MappingStatus::kOk) return 1.0;
  for (int l = 0; l < kResidualLandmarks; ++l) {
    for (int a = 0; a < m; ++a) {
      const double x = paths(l, active[a]);
      if (a != landmark[l] && std::isfinite(x)) {
        fit.Add(x, Distance(layout.positions, landmark[l], a));
      }
    }
  }
  return fit.Value();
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
    const double residual = ResidualVariance(d, links, active, dim);
    tried.push_back(std::move(links));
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
  return Isomap(d, dim, graph, GeodesicDistances(d, graph));
}

MappingResult Isomap(const Dissimilarities& d, int dim, NeighbourGraph graph,
                     const Matrix& geodesic) {
  CheckSizes(d, graph.neighbours);
  if (dim < 1) throw std::invalid_argument("Isomap: dim >= 1");
  const int n = d.num_sensors;
  if (geodesic.rows != n || geodesic.cols != n) {
    throw std::invalid_argument("Isomap: the geodesics are not n x n");
  }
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
