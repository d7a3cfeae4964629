// Body parts from the signals' partial correlations: normalized cuts of the
// graph they make (body_parts.hpp).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "bodyschema/body_parts.hpp"
#include "core/labels.hpp"

namespace bodyschema {
namespace {

void CheckCorrelation(const Matrix& r) {
  if (r.rows != r.cols || r.rows < 1) {
    throw std::invalid_argument("body parts: the correlations must be square and non-empty");
  }
  for (int i = 0; i < r.rows; ++i) {
    if (r(i, i) != 0.0 && r(i, i) != 1.0) {
      throw std::invalid_argument("body parts: a correlation's diagonal must be 1 (or 0)");
    }
    for (int j = 0; j < r.cols; ++j) {
      if (!(std::abs(r(i, j)) <= 1.0) || r(i, j) != r(j, i)) {
        throw std::invalid_argument(
            "body parts: the correlations must be symmetric and within [-1, 1]");
      }
    }
  }
}

void CheckAffinity(const Matrix& w) {
  if (w.rows != w.cols || w.rows < 1) {
    throw std::invalid_argument("body parts: the affinities must be square and non-empty");
  }
  for (int i = 0; i < w.rows; ++i) {
    double degree = 0.0;
    for (int j = 0; j < w.cols; ++j) {
      if (!(std::isfinite(w(i, j)) && w(i, j) >= 0.0) || w(i, j) != w(j, i) ||
          (i == j && w(i, j) != 0.0)) {
        throw std::invalid_argument(
            "body parts: the affinities must be finite, >= 0, symmetric, 0 on the diagonal");
      }
      degree += w(i, j);
    }
    if (!(degree > 0.0)) {
      throw std::invalid_argument("body parts: node " + std::to_string(i) + " has no link");
    }
  }
}

Matrix Submatrix(const Matrix& m, const std::vector<int>& members) {
  const int k = static_cast<int>(members.size());
  Matrix sub(k, k);
  for (int a = 0; a < k; ++a) {
    for (int b = 0; b < k; ++b) sub(a, b) = m(members[a], members[b]);
  }
  return sub;
}

// |partial correlation| as a graph's affinities.
Matrix Links(const Matrix& correlation) {
  Matrix w = PartialCorrelations(correlation);
  for (double& v : w.data) v = std::abs(v);
  return w;
}

// The mean share of the others each node links to: the participation ratio
// (sum |w|)^2 / sum w^2 of its row over n - 1.
double LinkShare(const Matrix& w) {
  const int n = w.rows;
  if (n < 2) return 0.0;
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    double sum = 0.0, square = 0.0;
    for (int j = 0; j < n; ++j) sum += w(i, j), square += w(i, j) * w(i, j);
    total += square > 0.0 ? sum * sum / square / (n - 1) : 0.0;
  }
  return total / n;
}

// A part (sensor indices, ascending) and its best cut, computed once.
struct CandidatePart {
  std::vector<int> members;
  NormalizedCut cut;
};

// `members` and their best cut on `links` (their |partial correlation|).
CandidatePart WithBestCut(std::vector<int> members, const Matrix& links) {
  CandidatePart part{std::move(members), {}};
  part.cut.value = std::numeric_limits<double>::infinity();
  // a part whose sensors' links all vanished given the others: no cut
  bool linked = true;
  for (int i = 0; i < links.rows && linked; ++i) {
    linked =
        std::accumulate(links.data.begin() + static_cast<size_t>(i) * links.cols,
                        links.data.begin() + static_cast<size_t>(i + 1) * links.cols, 0.0) > 0.0;
  }
  if (linked) part.cut = BestNormalizedCut(links, kPartCutSide);
  return part;
}

// ... on the partial correlations among `members` alone.
CandidatePart OnItsOwn(const Matrix& correlation, std::vector<int> members) {
  const Matrix links = Links(Submatrix(correlation, members));
  return WithBestCut(std::move(members), links);
}

}  // namespace

Matrix PartialCorrelations(const Matrix& correlation, double ridge) {
  CheckCorrelation(correlation);
  if (!(ridge > 0.0 && std::isfinite(ridge))) {
    throw std::invalid_argument("body parts: the ridge must be > 0");
  }
  const int n = correlation.rows;
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> r(
      correlation.data.data(), n, n);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> spectrum(r);
  const Eigen::VectorXd inverse =
      (spectrum.eigenvalues().array().max(0.0) + ridge).inverse().matrix();
  const Eigen::MatrixXd z =
      spectrum.eigenvectors() * inverse.asDiagonal() * spectrum.eigenvectors().transpose();
  Matrix p(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j) p(i, j) = std::clamp(-z(i, j) / std::sqrt(z(i, i) * z(j, j)), -1.0, 1.0);
    }
  }
  // the same value for both orders, whatever the rounding of z
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) p(j, i) = p(i, j);
  }
  return p;
}

double NormalizedCutValue(const Matrix& affinity, const std::vector<int>& side) {
  CheckAffinity(affinity);
  const int n = affinity.rows;
  if (static_cast<int>(side.size()) != n) {
    throw std::invalid_argument("body parts: one side per node is needed");
  }
  double cut = 0.0, volume[2] = {0.0, 0.0};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      volume[side[i]] += affinity(i, j);
      if (side[i] != side[j]) cut += 0.5 * affinity(i, j);
    }
  }
  return cut / volume[0] + cut / volume[1];
}

NormalizedCut BestNormalizedCut(const Matrix& affinity, int min_side) {
  CheckAffinity(affinity);
  const int n = affinity.rows;
  if (min_side < 1) throw std::invalid_argument("body parts: min_side must be >= 1");
  NormalizedCut best;
  best.value = std::numeric_limits<double>::infinity();
  best.side.assign(static_cast<size_t>(n), 0);
  if (n < 2 * min_side) return best;
  Eigen::VectorXd degree(n);
  for (int i = 0; i < n; ++i) {
    degree(i) = 0.0;
    for (int j = 0; j < n; ++j) degree(i) += affinity(i, j);
  }
  Eigen::MatrixXd laplacian(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      laplacian(i, j) = (i == j ? 1.0 : 0.0) - affinity(i, j) / std::sqrt(degree(i) * degree(j));
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> spectrum(laplacian);
  Eigen::VectorXd order_key = spectrum.eigenvectors().col(1).cwiseQuotient(degree.cwiseSqrt());
  if (order_key(0) > 0.0) order_key = -order_key;  // one sign: the bits do not depend on it
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return order_key(a) < order_key(b); });
  // move the nodes one by one from side 1 to side 0, the cut and the
  // volumes updated as they go
  std::vector<int> side(static_cast<size_t>(n), 1);
  const double total = degree.sum();
  double cut = 0.0, volume = 0.0;
  for (int k = 0; k + 1 < n; ++k) {
    const int v = order[static_cast<size_t>(k)];
    for (int j = 0; j < n; ++j) {
      if (j != v) cut += side[j] == 1 ? affinity(v, j) : -affinity(v, j);
    }
    side[v] = 0;
    volume += degree(v);
    if (k + 1 < min_side || n - (k + 1) < min_side) continue;
    const double value = cut / volume + cut / (total - volume);
    if (value < best.value) {
      best.value = value;
      best.side = side;
    }
  }
  if (best.side[0] == 1) {
    for (int& s : best.side) s = 1 - s;
  }
  return best;
}

BodyParts CutBodyParts(const Matrix& correlation, int num_parts) {
  CheckCorrelation(correlation);
  const int n = correlation.rows;
  if (num_parts < 0 || num_parts > n) {
    throw std::invalid_argument("body parts: " + std::to_string(num_parts) + " parts of " +
                                std::to_string(n) + " sensors");
  }
  BodyParts parts;
  parts.part.assign(static_cast<size_t>(n), 1);
  std::vector<int> live;
  for (int i = 0; i < n; ++i) {
    if (correlation(i, i) == 1.0) live.push_back(i);
  }
  if (live.size() < 2 * kPartCutSide) return parts;  // nothing to cut: not tried
  parts.cut_tried = true;
  const Matrix links = Links(Submatrix(correlation, live));
  parts.link_share = LinkShare(links);
  if (parts.link_share < kPartLinkShare) return parts;
  parts.by_cuts = true;
  std::vector<CandidatePart> found = {WithBestCut(live, links)};
  const int most = num_parts >= 1 ? num_parts : kMaxChosenParts;
  while (static_cast<int>(found.size()) < most) {
    auto lowest = std::min_element(found.begin(), found.end(), [](const auto& a, const auto& b) {
      return a.cut.value < b.cut.value;
    });
    const double value = lowest->cut.value;
    if (!std::isfinite(value) || (num_parts == 0 && value >= kPartCutNeeded)) {
      if (std::isfinite(value)) parts.refused_cut = value;
      break;
    }
    std::vector<int> sides[2];
    for (size_t a = 0; a < lowest->members.size(); ++a) {
      sides[lowest->cut.side[a]].push_back(lowest->members[a]);
    }
    parts.cuts.push_back(value);
    *lowest = OnItsOwn(correlation, std::move(sides[0]));
    found.push_back(OnItsOwn(correlation, std::move(sides[1])));
  }
  if (num_parts >= 1 && static_cast<int>(found.size()) < num_parts) {
    parts.by_cuts = false;
    return parts;
  }
  // parts numbered in the order of their first sensor; a sensor that never
  // changed joins the first live sensor's part, so part 1
  std::vector<int> label(static_cast<size_t>(n), -1);
  for (size_t p = 0; p < found.size(); ++p) {
    for (int i : found[p].members) label[static_cast<size_t>(i)] = static_cast<int>(p);
  }
  for (int& l : label) {
    if (l < 0) l = label[static_cast<size_t>(live.front())];
  }
  const std::vector<int> numbered = internal::InOrderOfFirst(label);
  for (int i = 0; i < n; ++i) parts.part[static_cast<size_t>(i)] = numbered[i] + 1;
  parts.num_parts = static_cast<int>(found.size());
  return parts;
}

}  // namespace bodyschema
