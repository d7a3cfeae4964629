// Nonmetric SMACOF (cue_fusion.hpp) against a plain reference: every
// iteration sorts every pair of every cue by (value, distance, index) and
// builds its Guttman transform from the definition, on random cues with many
// ties and missing pairs. FuseCues orders the values once and only the ties
// each iteration; the layouts must be the same bits.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "bodyschema/cue_fusion.hpp"
#include "core/pair_statistics.hpp"
#include "core/principal_axes.hpp"

namespace bodyschema {
namespace {

struct ReferencePair {
  int a, b;  // rows of the fit, a < b
  double value;
};

// A transcription of Kruskal's step for several cues: per cue, the pairs
// in (value, distance, index) order, their isotonic fit scaled to the
// distances' sum of squares; then X <- (V + 11^T / m)^-1 B(X) X.
Matrix ReferenceFuseCues(std::span<const Dissimilarities> cues, const Matrix& start, int dim,
                         int iterations) {
  const int n = cues[0].num_sensors;
  std::vector<int> active;
  for (int i = 0; i < n; ++i) {
    bool any = false;
    for (const Dissimilarities& cue : cues) {
      for (int j = 0; j < n; ++j) any = any || (i != j && cue.is_known(i, j));
    }
    if (any) active.push_back(i);
  }
  const int m = static_cast<int>(active.size());
  std::vector<std::vector<ReferencePair>> pairs(cues.size());
  for (size_t c = 0; c < cues.size(); ++c) {
    for (int a = 0; a < m; ++a) {
      for (int b = a + 1; b < m; ++b) {
        if (cues[c].is_known(active[a], active[b]))
          pairs[c].push_back({a, b, cues[c].values(active[a], active[b])});
      }
    }
  }
  Eigen::MatrixXd x(m, dim);
  for (int a = 0; a < m; ++a) {
    for (int k = 0; k < dim; ++k) x(a, k) = start(active[a], k);
  }
  std::vector<double> alpha(cues.size(), 1.0);
  for (int iteration = 0; iteration < iterations; ++iteration) {
    Eigen::MatrixXd distance(m, m);
    for (int a = 0; a < m; ++a) {
      for (int b = 0; b < m; ++b) distance(a, b) = (x.row(a) - x.row(b)).norm();
    }
    Eigen::MatrixXd target = Eigen::MatrixXd::Zero(m, m), weight = Eigen::MatrixXd::Zero(m, m);
    std::vector<double> stress(cues.size(), 0.0);
    for (size_t c = 0; c < cues.size(); ++c) {
      std::vector<size_t> order(pairs[c].size());
      for (size_t k = 0; k < order.size(); ++k) order[k] = k;
      auto d = [&](size_t k) { return distance(pairs[c][k].a, pairs[c][k].b); };
      std::sort(order.begin(), order.end(), [&](size_t p, size_t q) {
        const double vp = pairs[c][p].value, vq = pairs[c][q].value;
        if (vp != vq) return vp < vq;
        if (d(p) != d(q)) return d(p) < d(q);
        return p < q;
      });
      std::vector<double> sorted;
      for (size_t k : order) sorted.push_back(d(k));
      const std::vector<double> fit =
          IsotonicRegression(sorted, std::vector<double>(sorted.size(), 1.0));
      double distance_squares = 0.0, fit_squares = 0.0, misfit = 0.0;
      for (size_t k = 0; k < sorted.size(); ++k) {
        distance_squares += sorted[k] * sorted[k];
        fit_squares += fit[k] * fit[k];
      }
      const double scale = std::sqrt(distance_squares / fit_squares);
      for (size_t k = 0; k < sorted.size(); ++k) {
        const double h = fit[k] * scale;
        misfit += (h - sorted[k]) * (h - sorted[k]);
        target(pairs[c][order[k]].a, pairs[c][order[k]].b) += alpha[c] * h;
        weight(pairs[c][order[k]].a, pairs[c][order[k]].b) += alpha[c];
      }
      stress[c] = misfit / distance_squares;
    }
    Eigen::MatrixXd v = Eigen::MatrixXd::Zero(m, m), b = Eigen::MatrixXd::Zero(m, m);
    for (int a = 0; a < m; ++a) {
      for (int c = a + 1; c < m; ++c) {
        const double w = weight(a, c);
        if (w <= 0.0) continue;
        v(a, c) = v(c, a) = -w;
        v(a, a) += w;
        v(c, c) += w;
        if (distance(a, c) <= 0.0) continue;
        const double entry = -target(a, c) / distance(a, c);
        b(a, c) = b(c, a) = entry;
        b(a, a) -= entry;
        b(c, c) -= entry;
      }
    }
    v.array() += 1.0 / static_cast<double>(m);
    x = Eigen::LDLT<Eigen::MatrixXd>(v).solve(b * x).eval();
    for (size_t c = 0; c < cues.size(); ++c) alpha[c] = 1.0 / std::sqrt(std::max(stress[c], 1e-6));
  }
  Matrix positions(n, dim);
  internal::PlaceOnPrincipalAxes(std::move(x), active, dim, &positions);
  return positions;
}

// A cue of noisy distances rounded to `step` (so many pairs tie), each pair
// missing with probability `missing`.
Dissimilarities TiedCue(const Matrix& layout, double step, double missing, std::mt19937_64& rng) {
  const int n = layout.rows;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Dissimilarities cue = internal::NoneKnown(n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (u(rng) < missing) continue;
      const double d = std::hypot(layout(i, 0) - layout(j, 0), layout(i, 1) - layout(j, 1));
      const double value = step * std::round((d + 0.2 * u(rng)) / step);
      cue.values(i, j) = cue.values(j, i) = value;
      for (size_t ij : {static_cast<size_t>(i) * n + j, static_cast<size_t>(j) * n + i}) {
        cue.known[ij] = 1;
        cue.weights[ij] = 1.0;
      }
    }
  }
  return cue;
}

TEST(FuseCuesReference, TheSameBitsAsSortingEveryPairEveryIteration) {
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> normal(0.0, 1.0);
  int ties_seen = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 6 + trial * 3;
    Matrix layout(n, 2), start(n, 2);
    for (double& v : layout.data) v = normal(rng);
    for (size_t k = 0; k < start.data.size(); ++k) start.data[k] = layout.data[k] + normal(rng);
    // coarse steps: most values tie; the second cue misses a third of the pairs
    const Dissimilarities cues[] = {TiedCue(layout, 0.25 + 0.1 * (trial % 3), 0.0, rng),
                                    TiedCue(layout, 0.5, 0.35, rng)};
    for (int j = 1; j < n; ++j) ties_seen += cues[0].values(0, j) == cues[0].values(0, 1) ? 1 : 0;
    for (int iterations : {1, 7}) {
      const MappingResult fast =
          FuseCues(cues, start, 2, {.max_iterations = iterations, .tolerance = 0.0}, nullptr);
      ASSERT_EQ(fast.status, MappingStatus::kOk) << fast.message;
      const Matrix reference = ReferenceFuseCues(cues, start, 2, iterations);
      EXPECT_EQ(fast.positions.data, reference.data) << "trial " << trial << ", " << iterations;
    }
  }
  EXPECT_GT(ties_seen, 12);  // the inputs did tie
}

// Conjugate gradients (the default from 512 sensors) against the
// factorisation on the same inputs: the same layout to the solver's
// tolerance, with the cues' ties and missing pairs as above.
TEST(FuseCuesReference, ConjugateGradientsGiveTheFactorisationsLayout) {
  std::mt19937_64 rng(2027);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 20 + trial * 15;
    Matrix layout(n, 2), start(n, 2);
    for (double& v : layout.data) v = normal(rng);
    for (size_t k = 0; k < start.data.size(); ++k) start.data[k] = layout.data[k] + normal(rng);
    const Dissimilarities cues[] = {TiedCue(layout, 0.05, 0.0, rng),
                                    TiedCue(layout, 0.2, 0.6, rng)};
    CueFusionReport iterative_report, direct_report;
    const MappingResult iterative =
        FuseCues(cues, start, 2, {.max_iterations = 30, .iterative_from = 2}, &iterative_report);
    const MappingResult direct =
        FuseCues(cues, start, 2, {.max_iterations = 30, .iterative_from = 1 << 30}, &direct_report);
    ASSERT_EQ(iterative.status, MappingStatus::kOk) << iterative.message;
    ASSERT_EQ(direct.status, MappingStatus::kOk) << direct.message;
    EXPECT_EQ(iterative_report.iterations, direct_report.iterations) << "trial " << trial;
    double size = 0.0, largest = 0.0;
    for (size_t k = 0; k < direct.positions.data.size(); ++k) {
      size = std::max(size, std::abs(direct.positions.data[k]));
      largest = std::max(largest, std::abs(iterative.positions.data[k] - direct.positions.data[k]));
    }
    EXPECT_LT(largest, 1e-6 * size) << "trial " << trial;
    EXPECT_NE(iterative.positions.data, direct.positions.data);  // the other solver did run
  }
}

}  // namespace
}  // namespace bodyschema
