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

// The symmetric k-nearest-neighbour graph, then the shortest known pairs
// that join its groups.
std::vector<std::vector<Link>> NeighbourGraph(const Dissimilarities& d, int k) {
  const int n = d.num_sensors;
  std::vector<std::vector<char>> linked(n, std::vector<char>(n, 0));
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::pair<double, int>> candidates;
  for (int i = 0; i < n; ++i) {
    candidates.clear();
    for (int j = 0; j < n; ++j) {
      if (Known(d, i, j)) candidates.emplace_back(d.values(i, j), j);
    }
    const size_t take = std::min(candidates.size(), static_cast<size_t>(k));
    std::partial_sort(candidates.begin(), candidates.begin() + take, candidates.end());
    for (size_t c = 0; c < take; ++c) {
      const int j = candidates[c].second;
      linked[i][j] = linked[j][i] = 1;
      parent[Root(parent, i)] = Root(parent, j);
    }
  }
  // Kruskal over the pairs between groups, shortest first
  std::vector<std::pair<double, std::pair<int, int>>> across;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (Known(d, i, j) && !linked[i][j] && Root(parent, i) != Root(parent, j)) {
        across.push_back({d.values(i, j), {i, j}});
      }
    }
  }
  std::sort(across.begin(), across.end());
  for (const auto& [length, pair] : across) {
    const int a = Root(parent, pair.first), b = Root(parent, pair.second);
    if (a == b) continue;
    parent[a] = b;
    linked[pair.first][pair.second] = linked[pair.second][pair.first] = 1;
  }
  std::vector<std::vector<Link>> graph(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (linked[i][j]) graph[i].push_back({j, d.values(i, j)});
    }
  }
  return graph;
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

}  // namespace

int IsomapNeighbours(int neighbours, int measured) {
  const int most = std::max(1, measured - 1);
  return std::min(neighbours == 0 ? kDefaultNeighbours : neighbours, most);
}

Matrix GeodesicDistances(const Dissimilarities& d, int neighbours) {
  CheckSizes(d, neighbours);
  const int n = d.num_sensors;
  const int measured = static_cast<int>(MeasuredSensors(d).size());
  const auto graph = NeighbourGraph(d, IsomapNeighbours(neighbours, measured));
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
    for (int j = i + 1; j < n; ++j) geodesic(i, j) = geodesic(j, i) = std::min(geodesic(i, j), geodesic(j, i));
  }
  return geodesic;
}

MappingResult Isomap(const Dissimilarities& d, int dim, int neighbours) {
  CheckSizes(d, neighbours);
  if (dim < 1) throw std::invalid_argument("Isomap: dim >= 1");
  const int n = d.num_sensors;
  MappingResult result;
  result.positions = Matrix(n, dim);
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
  const Matrix geodesic = GeodesicDistances(d, neighbours);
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
  MappingResult mapped = ClassicalMds(reduced, dim);
  result.status = mapped.status;
  result.message = std::move(mapped.message);
  if (mapped.status != MappingStatus::kOk) return result;
  for (int a = 0; a < m; ++a) {
    for (int c = 0; c < dim; ++c) result.positions(active[a], c) = mapped.positions(a, c);
  }
  return result;
}

}  // namespace bodyschema
