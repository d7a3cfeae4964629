// Candidate pairs from the zero-lag correlation, in row blocks.
#include "bodyschema/candidate_pairs.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "core/flat_variance.hpp"

namespace bodyschema {
namespace candidate_pairs {

// The channels centred and scaled to unit norm, one column each (a flat
// channel all zeros): column i . column j is Pearson's r.
Eigen::MatrixXd NormalisedChannels(const SensorWindows& windows) {
  const int n = windows.num_sensors, L = windows.length();
  Eigen::MatrixXd z(L, n);
  for (int c = 0; c < n; ++c) {
    const double* x = windows.channel(c);
    double mean = 0.0;
    for (int k = 0; k < L; ++k) mean += x[k];
    mean /= L;
    double sum2 = 0.0, mean_square = 0.0;
    for (int k = 0; k < L; ++k) {
      sum2 += (x[k] - mean) * (x[k] - mean);
      mean_square += x[k] * x[k];
    }
    // flat: a variance no more than the rounding of a constant's
    // (flat_variance.hpp), none at all included
    const bool flat = !(sum2 / L > internal::kFlatVarianceRounding * (mean_square / L));
    const double scale = flat ? 0.0 : 1.0 / std::sqrt(sum2);
    for (int k = 0; k < L; ++k) z(k, c) = (x[k] - mean) * scale;
  }
  return z;
}

}  // namespace candidate_pairs

namespace {

void CheckCandidateOptions(int n, const CandidatePairOptions& options) {
  if (options.nearest < 1 || options.nearest >= n) {
    throw std::invalid_argument("CandidatePairs: nearest " + std::to_string(options.nearest) +
                                " must be 1 .. " + std::to_string(n - 1) + " (below the " +
                                std::to_string(n) + " sensors)");
  }
  if (options.far < 0) throw std::invalid_argument("CandidatePairs: far must be >= 0");
}

// For each sensor i in turn, its K partners of largest r(i, j) from
// `correlations(first, rows)` (rows x n, sensors first .. first + rows - 1),
// then the random far ones; sorted, each pair once.
template <typename RowBlock>
std::vector<SensorPair> ChoosePartners(int n, const CandidatePairOptions& options,
                                       RowBlock correlations) {
  std::vector<SensorPair> chosen;
  chosen.reserve(static_cast<size_t>(n) * (options.nearest + options.far));
  constexpr int kRowsPerBlock = 256;
  std::vector<int> order(n);
  std::vector<double> row(n);
  for (int first = 0; first < n; first += kRowsPerBlock) {
    const int rows = std::min(kRowsPerBlock, n - first);
    const Eigen::MatrixXd r = correlations(first, rows);
    for (int b = 0; b < rows; ++b) {
      const int i = first + b;
      order.clear();
      for (int j = 0; j < n; ++j) {
        row[j] = r(b, j);  // contiguous: the block is column-major
        if (j != i) order.push_back(j);
      }
      auto better = [&](int a, int c) { return row[a] > row[c] || (row[a] == row[c] && a < c); };
      std::nth_element(order.begin(), order.begin() + (options.nearest - 1), order.end(), better);
      for (int k = 0; k < options.nearest; ++k)
        chosen.push_back({std::min(i, order[k]), std::max(i, order[k])});
    }
  }
  std::mt19937_64 random(options.seed);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < options.far; ++k) {
      int j = i;
      while (j == i) j = static_cast<int>(random() % static_cast<uint64_t>(n));
      chosen.push_back({std::min(i, j), std::max(i, j)});
    }
  }
  std::sort(chosen.begin(), chosen.end(), [](const SensorPair& a, const SensorPair& b) {
    return a.i < b.i || (a.i == b.i && a.j < b.j);
  });
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  return chosen;
}

}  // namespace

std::vector<SensorPair> CandidatePairs(const SensorWindows& windows,
                                       const CandidatePairOptions& options) {
  const int n = windows.num_sensors;
  CheckCandidateOptions(n, options);
  const Eigen::MatrixXd z = candidate_pairs::NormalisedChannels(windows);
  return ChoosePartners(n, options, [&](int first, int rows) -> Eigen::MatrixXd {
    return z.middleCols(first, rows).transpose() * z;
  });
}

std::vector<SensorPair> CandidatePairsFromCorrelations(const Matrix& correlations,
                                                       const CandidatePairOptions& options) {
  const int n = correlations.rows;
  if (correlations.cols != n) {
    throw std::invalid_argument("CandidatePairsFromCorrelations: the matrix is not square");
  }
  CheckCandidateOptions(n, options);
  return ChoosePartners(n, options, [&](int first, int rows) -> Eigen::MatrixXd {
    Eigen::MatrixXd block(rows, n);
    for (int b = 0; b < rows; ++b) {
      for (int j = 0; j < n; ++j) block(b, j) = correlations(first + b, j);
    }
    return block;
  });
}

std::vector<SensorPair> BothOrders(const std::vector<SensorPair>& pairs) {
  std::vector<SensorPair> both;
  both.reserve(2 * pairs.size());
  for (const SensorPair& p : pairs) {
    both.push_back(p);
    both.push_back({p.j, p.i});
  }
  return both;
}

}  // namespace bodyschema
