// Body parts: average linkage by the nearest-neighbour chain, the silhouette,
// the adjusted Rand index.
#include "bodyschema/body_parts.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/labels.hpp"

namespace bodyschema {
namespace {

void CheckDissimilarity(const Matrix& d) {
  if (d.rows != d.cols || d.rows < 1) {
    throw std::invalid_argument("body parts: the dissimilarity must be square and non-empty");
  }
  for (int i = 0; i < d.rows; ++i) {
    if (d(i, i) != 0.0) throw std::invalid_argument("body parts: the diagonal must be zero");
    for (int j = 0; j < d.cols; ++j) {
      if (!(std::isfinite(d(i, j)) && d(i, j) >= 0.0) || d(i, j) != d(j, i)) {
        throw std::invalid_argument(
            "body parts: the dissimilarity must be finite, >= 0 and symmetric");
      }
    }
  }
}

struct Merge {
  double height;
  int a, b;  // representatives (sensor indices) of the two clusters
};

}  // namespace

std::vector<int> AverageLinkageClusters(const Matrix& dissimilarity, int k) {
  CheckDissimilarity(dissimilarity);
  const int n = dissimilarity.rows;
  if (k < 1 || k > n) {
    throw std::invalid_argument("body parts: " + std::to_string(k) + " clusters of " +
                                std::to_string(n) + " points");
  }
  // the nearest-neighbour chain (Murtagh 1983): average linkage is reducible,
  // so merging mutual nearest neighbours as the chain finds them gives the
  // greedy algorithm's hierarchy; Lance-Williams updates keep the distances
  std::vector<double> d(dissimilarity.data);
  auto at = [&](int i, int j) -> double& { return d[static_cast<size_t>(i) * n + j]; };
  std::vector<int> size(static_cast<size_t>(n), 1);
  std::vector<char> active(static_cast<size_t>(n), 1);
  std::vector<int> chain;
  std::vector<Merge> merges;
  for (int left = n; left > 1; --left) {
    if (chain.empty()) {
      const auto first = std::find(active.begin(), active.end(), 1);
      chain.push_back(static_cast<int>(first - active.begin()));
    }
    while (true) {
      const int x = chain.back();
      const int previous = chain.size() >= 2 ? chain[chain.size() - 2] : -1;
      // the nearest active cluster; a tie keeps the previous link (so the
      // chain ends), else the lowest index
      int nearest = previous;
      double best = previous >= 0 ? at(x, previous) : INFINITY;
      for (int y = 0; y < n; ++y) {
        if (!active[static_cast<size_t>(y)] || y == x) continue;
        if (at(x, y) < best) {
          best = at(x, y);
          nearest = y;
        }
      }
      if (nearest == previous) break;  // mutual nearest neighbours
      chain.push_back(nearest);
    }
    const int b = chain.back();
    chain.pop_back();
    const int a = chain.back();
    chain.pop_back();
    merges.push_back({at(a, b), std::min(a, b), std::max(a, b)});
    // the merged cluster lives on in the lower index
    const int keep = std::min(a, b), gone = std::max(a, b);
    const double sa = size[static_cast<size_t>(keep)], sb = size[static_cast<size_t>(gone)];
    for (int y = 0; y < n; ++y) {
      if (!active[static_cast<size_t>(y)] || y == keep || y == gone) continue;
      const double merged = (sa * at(keep, y) + sb * at(gone, y)) / (sa + sb);
      at(keep, y) = at(y, keep) = merged;
    }
    size[static_cast<size_t>(keep)] += size[static_cast<size_t>(gone)];
    active[static_cast<size_t>(gone)] = 0;
  }
  // cut: apply the n - k lowest merges (stable: equal heights in the order found)
  std::stable_sort(merges.begin(), merges.end(),
                   [](const Merge& x, const Merge& y) { return x.height < y.height; });
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int i) {
    while (parent[static_cast<size_t>(i)] != i) i = parent[static_cast<size_t>(i)];
    return i;
  };
  for (int m = 0; m < n - k; ++m) {
    const Merge& merge = merges[static_cast<size_t>(m)];
    const int ra = root(merge.a), rb = root(merge.b);
    parent[static_cast<size_t>(std::max(ra, rb))] = std::min(ra, rb);
  }
  std::vector<int> labels(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) labels[static_cast<size_t>(i)] = root(i);
  return internal::InOrderOfFirst(labels);
}

double MeanSilhouette(const Matrix& dissimilarity, const std::vector<int>& labels) {
  CheckDissimilarity(dissimilarity);
  const int n = dissimilarity.rows;
  if (static_cast<int>(labels.size()) != n) {
    throw std::invalid_argument("body parts: one label per point is needed");
  }
  const std::vector<int> l = internal::InOrderOfFirst(labels);
  const int k = *std::max_element(l.begin(), l.end()) + 1;
  if (k < 2) throw std::invalid_argument("body parts: a silhouette needs two clusters or more");
  std::vector<int> members(static_cast<size_t>(k), 0);
  for (int v : l) ++members[static_cast<size_t>(v)];
  double total = 0.0;
  std::vector<double> sum(static_cast<size_t>(k));
  for (int i = 0; i < n; ++i) {
    std::fill(sum.begin(), sum.end(), 0.0);
    for (int j = 0; j < n; ++j) {
      sum[static_cast<size_t>(l[static_cast<size_t>(j)])] += dissimilarity(i, j);
    }
    const int own = l[static_cast<size_t>(i)];
    if (members[static_cast<size_t>(own)] == 1) continue;  // alone: 0
    const double a = sum[static_cast<size_t>(own)] / (members[static_cast<size_t>(own)] - 1);
    double b = INFINITY;
    for (int c = 0; c < k; ++c) {
      if (c != own) b = std::min(b, sum[static_cast<size_t>(c)] / members[static_cast<size_t>(c)]);
    }
    const double larger = std::max(a, b);
    total += larger > 0.0 ? (b - a) / larger : 0.0;
  }
  return total / n;
}

double AdjustedRandIndex(const std::vector<int>& a, const std::vector<int>& b) {
  if (a.size() != b.size() || a.empty()) {
    throw std::invalid_argument("adjusted Rand index: two labellings of the same points needed");
  }
  std::map<std::pair<int, int>, double> joint;
  std::map<int, double> rows, cols;
  for (size_t i = 0; i < a.size(); ++i) {
    ++joint[{a[i], b[i]}];
    ++rows[a[i]];
    ++cols[b[i]];
  }
  auto pairs = [](double m) { return m * (m - 1.0) / 2.0; };
  double index = 0.0, row_sum = 0.0, col_sum = 0.0;
  for (const auto& [key, m] : joint) index += pairs(m);
  for (const auto& [key, m] : rows) row_sum += pairs(m);
  for (const auto& [key, m] : cols) col_sum += pairs(m);
  const double expected = row_sum * col_sum / pairs(static_cast<double>(a.size()));
  const double largest = 0.5 * (row_sum + col_sum);
  if (largest == expected) return 1.0;  // both trivial (all together or all apart)
  return (index - expected) / (largest - expected);
}

std::vector<int> NumberedLabels(const std::vector<std::string>& labels) {
  std::vector<int> numbered = internal::InOrderOfFirst(labels);
  for (int& v : numbered) ++v;
  return numbered;
}

MappingResult MapPartsSeparately(const Dissimilarities& d, const std::vector<int>& part,
                                 MapperKind kind, int dim) {
  const int n = d.num_sensors;
  if (static_cast<int>(part.size()) != n) {
    throw std::invalid_argument("body parts: one part per sensor is needed");
  }
  MappingResult result;
  result.positions = Matrix(n, dim);
  const int num_parts = n > 0 ? *std::max_element(part.begin(), part.end()) : 0;
  std::unique_ptr<Mapper> mapper = CreateMapper(kind);
  for (int p = 1; p <= num_parts; ++p) {
    std::vector<int> members;
    for (int i = 0; i < n; ++i) {
      if (part[static_cast<size_t>(i)] == p) members.push_back(i);
    }
    const int m = static_cast<int>(members.size());
    Dissimilarities sub;
    sub.num_sensors = m;
    sub.values = Matrix(m, m);
    sub.weights.assign(static_cast<size_t>(m) * m, 0.0);
    sub.known.assign(static_cast<size_t>(m) * m, 0);
    for (int a = 0; a < m; ++a) {
      for (int b = 0; b < m; ++b) {
        const size_t from = static_cast<size_t>(members[a]) * n + members[b];
        const size_t to = static_cast<size_t>(a) * m + b;
        sub.values(a, b) = d.values(members[a], members[b]);
        sub.weights[to] = d.weights[from];
        sub.known[to] = d.known[from];
      }
    }
    MappingResult mapped = m >= 2 ? mapper->Map(sub, dim) : MappingResult{};
    if (m < 2) mapped.status = MappingStatus::kNotEnoughData;
    if (mapped.status == MappingStatus::kFailed) {
      result.status = MappingStatus::kFailed;
      result.message = "part " + std::to_string(p) + ": " + mapped.message;
      result.positions = Matrix(n, dim);
      return result;
    }
    if (mapped.status == MappingStatus::kNotEnoughData) {
      result.unmeasured_sensors.insert(result.unmeasured_sensors.end(), members.begin(), members.end());
      continue;
    }
    for (int a = 0; a < m; ++a) {
      for (int c = 0; c < dim; ++c) result.positions(members[a], c) = mapped.positions(a, c);
    }
    for (int a : mapped.unmeasured_sensors) result.unmeasured_sensors.push_back(members[a]);
  }
  std::sort(result.unmeasured_sensors.begin(), result.unmeasured_sensors.end());
  return result;
}

BodyParts FindBodyParts(const Matrix& dissimilarity, int num_parts, double silhouette_needed) {
  CheckDissimilarity(dissimilarity);
  if (!(silhouette_needed > -1.0 && silhouette_needed <= 1.0)) {
    throw std::invalid_argument("body parts: a silhouette needed of " +
                                std::to_string(silhouette_needed) + " is not in (-1, 1]");
  }
  const int n = dissimilarity.rows;
  if (num_parts < 0 || num_parts > n) {
    throw std::invalid_argument("body parts: " + std::to_string(num_parts) +
                                " parts of " + std::to_string(n) + " sensors");
  }
  BodyParts parts;
  parts.silhouette_needed = silhouette_needed;
  std::vector<int> labels(static_cast<size_t>(n), 0);
  if (num_parts >= 1) {
    labels = AverageLinkageClusters(dissimilarity, num_parts);
    parts.num_parts = num_parts;
    if (num_parts >= 2) parts.silhouette = MeanSilhouette(dissimilarity, labels);
  } else {
    for (int k = 2; k <= std::min(kMaxChosenParts, n / 2); ++k) {
      const std::vector<int> split = AverageLinkageClusters(dissimilarity, k);
      std::vector<int> members(static_cast<size_t>(k), 0);
      for (int v : split) ++members[static_cast<size_t>(v)];
      const bool all_pairs = *std::min_element(members.begin(), members.end()) >= 2;
      if (!all_pairs) {
        parts.silhouettes.push_back(std::nullopt);
        continue;
      }
      const double s = MeanSilhouette(dissimilarity, split);
      parts.silhouettes.push_back(s);
      // more parts must score kPartSilhouetteGain above the split chosen
      const bool first = parts.num_parts == 1;
      if (s >= silhouette_needed && (first || s >= parts.silhouette + kPartSilhouetteGain)) {
        parts.silhouette = s;
        parts.num_parts = k;
        labels = split;
      }
    }
  }
  parts.part.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    parts.part[static_cast<size_t>(i)] = labels[static_cast<size_t>(i)] + 1;
  }
  return parts;
}

BodyParts FindBodyParts(const PartEvidence& evidence, int num_parts) {
  BodyParts cut;
  if (!evidence.signal_correlation.data.empty()) {
    if (evidence.signal_correlation.rows != evidence.spread.rows) {
      throw std::invalid_argument("body parts: the correlations and the spreads differ in size");
    }
    cut = CutBodyParts(evidence.signal_correlation, num_parts);
    if (cut.by_cuts && (num_parts >= 1 || cut.num_parts > 1)) return cut;
  }
  BodyParts parts = FindBodyParts(evidence.spread, num_parts, evidence.silhouette_needed);
  // what the cuts found, for the summary
  parts.cut_tried = cut.cut_tried;
  parts.link_share = cut.link_share;
  parts.refused_cut = cut.refused_cut;
  return parts;
}

}  // namespace bodyschema
