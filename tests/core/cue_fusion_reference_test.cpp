// Nonmetric SMACOF (cue_fusion.hpp) against a plain reference: every
// iteration sorts every pair of every cue by (value, distance, index) and
// builds its Guttman transform from the definition, on random cues with many
// ties and missing pairs. FuseCues orders the values once and only the ties
// each iteration; the layouts must be the same bits. And the interval fit
// (a line per cue) against a least-squares solve.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "bodyschema/cue_fusion.hpp"
#include "core/pair_statistics.hpp"
#include "core/principal_axes.hpp"
#include "core/thin_product.hpp"

namespace bodyschema {
namespace {

struct ReferencePair {
  int a, b;  // rows of the fit, a < b
  double value;
};

// The line by a least-squares solve of [1 v] [a b]^T = t (Householder QR),
// slope at least 0 (else the mean), each fit at least 0.
std::vector<double> ReferenceInterval(const std::vector<double>& v, const std::vector<double>& t) {
  const Eigen::Index m = static_cast<Eigen::Index>(v.size());
  Eigen::MatrixXd design(m, 2);
  Eigen::VectorXd target(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    design(k, 0) = 1.0;
    design(k, 1) = v[k];
    target(k) = t[k];
  }
  const bool spread = std::any_of(v.begin(), v.end(), [&](double x) { return x != v[0]; });
  double offset = target.mean(), slope = 0.0;
  if (spread) {
    const Eigen::VectorXd solved = design.colPivHouseholderQr().solve(target);
    if (solved(1) > 0.0) offset = solved(0), slope = solved(1);
  }
  std::vector<double> fit(v.size());
  for (Eigen::Index k = 0; k < m; ++k) fit[k] = std::max(0.0, offset + slope * v[k]);
  return fit;
}

// A transcription of Kruskal's step for several cues: per cue, the pairs
// in (value, distance, index) order, their isotonic fit (or with `interval`
// the least-squares line above) scaled to the distances' sum of squares;
// then X <- (V + 11^T / m)^-1 B(X) X.
Matrix ReferenceFuseCues(std::span<const Dissimilarities> cues, const Matrix& start, int dim,
                         int iterations, bool interval = false) {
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
      std::vector<double> sorted, sorted_values;
      for (size_t k : order) {
        sorted.push_back(d(k));
        sorted_values.push_back(pairs[c][k].value);
      }
      // the interval fit: the line of the distances on the values, in any order
      const std::vector<double> fit =
          interval ? ReferenceInterval(sorted_values, sorted)
                   : IsotonicRegression(sorted, std::vector<double>(sorted.size(), 1.0));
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

TEST(IntervalRegression, MatchesALeastSquaresSolveOnRandomInputs) {
  std::mt19937_64 rng(6);
  std::normal_distribution<double> gauss;
  int flat = 0, clipped = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const size_t m = 1 + trial % 30;
    // rising, falling (a flat fit), offset below zero (clipped), all equal
    const double slope = trial % 4 == 1 ? -1.0 : 2.0, offset = trial % 4 == 2 ? -3.0 : 1.0;
    std::vector<double> v(m), t(m);
    for (size_t k = 0; k < m; ++k) {
      v[k] = trial % 7 == 0 ? 0.5 : 3.0 * std::abs(gauss(rng));
      t[k] = offset + slope * v[k] + 0.3 * gauss(rng);
    }
    const std::vector<double> fit = IntervalRegression(v, t), expected = ReferenceInterval(v, t);
    ASSERT_EQ(fit.size(), m);
    for (size_t k = 0; k < m; ++k) {
      EXPECT_NEAR(fit[k], expected[k], 1e-9 * (1.0 + std::abs(expected[k]))) << trial << " " << k;
    }
    flat += m > 2 && fit.front() == fit.back() ? 1 : 0;
    clipped += std::count(fit.begin(), fit.end(), 0.0) > 0 ? 1 : 0;
  }
  EXPECT_GT(flat, 20);     // the falling and the equal values did occur
  EXPECT_GT(clipped, 20);  // and so did fits below zero
  EXPECT_THROW(IntervalRegression(std::vector<double>(3, 1.0), std::vector<double>(2, 1.0)),
               std::invalid_argument);
  EXPECT_TRUE(IntervalRegression({}, {}).empty());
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

// A random layout of n sensors in the plane and a start near it (each
// coordinate moved by a unit normal).
std::pair<Matrix, Matrix> LayoutAndStart(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Matrix layout(n, 2), start(n, 2);
  for (double& v : layout.data) v = normal(rng);
  for (size_t k = 0; k < start.data.size(); ++k) start.data[k] = layout.data[k] + normal(rng);
  return {layout, start};
}

// The fits' product of a square matrix and a thin one against Eigen's and
// against the sum by its definition, on random inputs from a few rows to
// past where Eigen blocks its product: the same to rounding.
TEST(ThinProduct, MatchesEigensProductAndTheColumnSum) {
  std::mt19937_64 rng(2029);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (const int m : {1, 2, 7, 40, 333, 700}) {
    for (const int k : {1, 2, 3}) {
      Eigen::MatrixXd a(m, m), y(m, k);
      for (Eigen::Index e = 0; e < a.size(); ++e) a.data()[e] = normal(rng);
      for (Eigen::Index e = 0; e < y.size(); ++e) y.data()[e] = normal(rng);
      const Eigen::MatrixXd fast = internal::ThinProduct(a, y), eigen = a * y;
      ASSERT_EQ(fast.rows(), m);
      ASSERT_EQ(fast.cols(), k);
      EXPECT_LT((fast - eigen).cwiseAbs().maxCoeff(),
                1e-12 * std::sqrt(m) * a.cwiseAbs().maxCoeff())
          << m << " x " << k;
      for (int i = 0; i < m; i += std::max(1, m / 5)) {
        for (int c = 0; c < k; ++c) {
          double sum = 0.0;
          for (int j = 0; j < m; ++j) sum += a(i, j) * y(j, c);
          EXPECT_NEAR(fast(i, c), sum, 1e-12 * std::sqrt(m) * a.cwiseAbs().maxCoeff())
              << m << " x " << k << " at " << i << ", " << c;
        }
      }
    }
  }
}

TEST(FuseCuesReference, TheSameBitsAsSortingEveryPairEveryIteration) {
  std::mt19937_64 rng(2026);
  int ties_seen = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 6 + trial * 3;
    const auto [layout, start] = LayoutAndStart(n, rng);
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
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 20 + trial * 15;
    const auto [layout, start] = LayoutAndStart(n, rng);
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

// The lines (CueTransform::kInterval, the fused method's) against the
// reference with its QR solve: the same layouts to rounding, on the cues
// above (ties do not matter to a line).
TEST(FuseCuesReference, LinesGiveTheReferencesLayout) {
  std::mt19937_64 rng(2028);
  const CueFusionOptions lines = {.max_iterations = 7,
                                  .tolerance = 0.0,
                                  .transforms = {CueTransform::kInterval, CueTransform::kInterval}};
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 6 + trial * 3;
    const auto [layout, start] = LayoutAndStart(n, rng);
    const Dissimilarities cues[] = {TiedCue(layout, 0.05, 0.0, rng),
                                    TiedCue(layout, 0.2, 0.35, rng)};
    const MappingResult fast = FuseCues(cues, start, 2, lines);
    ASSERT_EQ(fast.status, MappingStatus::kOk) << fast.message;
    const Matrix reference = ReferenceFuseCues(cues, start, 2, 7, /*interval=*/true);
    double size = 0.0, largest = 0.0;
    for (size_t k = 0; k < reference.data.size(); ++k) {
      size = std::max(size, std::abs(reference.data[k]));
      largest = std::max(largest, std::abs(fast.positions.data[k] - reference.data[k]));
    }
    EXPECT_LT(largest, 1e-9 * size) << "trial " << trial;
    // and the lines are not the ordinal fit
    EXPECT_NE(fast.positions.data, FuseCues(cues, start, 2, {.max_iterations = 7}).positions.data);
  }
}

}  // namespace
}  // namespace bodyschema
