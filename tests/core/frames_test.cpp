// Anchored and aligned frames: a body moved by a random rigid motion (mirror
// images included) comes back in the frame its anchors or reference define.
#include "bodyschema/frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bodyschema/error_measures.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

// A random orthogonal d x d matrix (mirror images included) as rows, by
// Gram-Schmidt of Gaussian vectors.
std::vector<std::vector<double>> RandomOrthogonal(int d, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  std::vector<std::vector<double>> q;
  while (static_cast<int>(q.size()) < d) {
    std::vector<double> v(d);
    for (double& x : v) x = gauss(rng);
    for (const auto& u : q) {
      double dot = 0.0;
      for (int c = 0; c < d; ++c) dot += v[c] * u[c];
      for (int c = 0; c < d; ++c) v[c] -= dot * u[c];
    }
    double norm = 0.0;
    for (double x : v) norm += x * x;
    norm = std::sqrt(norm);
    if (norm < 1e-6) continue;
    for (double& x : v) x /= norm;
    q.push_back(v);
  }
  return q;
}

// p -> scale * p Q + shift, row by row.
Matrix Moved(const Matrix& p, const std::vector<std::vector<double>>& q, double scale,
             const std::vector<double>& shift) {
  Matrix out(p.rows, p.cols);
  for (int r = 0; r < p.rows; ++r) {
    for (int c = 0; c < p.cols; ++c) {
      double v = 0.0;
      for (int k = 0; k < p.cols; ++k) v += p(r, k) * q[k][c];
      out(r, c) = scale * v + shift[c];
    }
  }
  return out;
}

double MaxDifference(const Matrix& a, const Matrix& b) {
  double worst = 0.0;
  for (size_t k = 0; k < a.data.size(); ++k)
    worst = std::max(worst, std::abs(a.data[k] - b.data[k]));
  return worst;
}

// A body in the frame its first sensors fix: 0 at the origin, 1 on +x, 2 in
// the xy plane at y > 0, 3 at z > 0; the others anywhere.
Matrix BodyInItsFrame(int n, int dim, unsigned seed) {
  Matrix body = testing::RandomLayout(n, dim, seed);
  for (int c = 0; c < dim; ++c) body(0, c) = 0.0;
  for (int c = 1; c < dim; ++c) body(1, c) = 0.0;
  body(1, 0) = std::abs(body(1, 0)) + 0.2;
  if (dim >= 2) body(2, 1) = std::abs(body(2, 1)) + 0.2;
  if (dim == 3) body(2, 2) = 0.0, body(3, 2) = std::abs(body(3, 2)) + 0.2;
  return body;
}

TEST(AnchorPositions, ARandomlyMovedBodyComesBackInTheFrameOfItsAnchors) {
  std::mt19937_64 rng(5);
  for (int dim = 1; dim <= 3; ++dim) {
    for (int trial = 0; trial < 50; ++trial) {
      const Matrix body = BodyInItsFrame(9, dim, 100 + trial);
      std::vector<double> shift(dim);
      for (double& s : shift) s = std::uniform_real_distribution<double>(-5.0, 5.0)(rng);
      const Matrix estimate = Moved(body, RandomOrthogonal(dim, rng), 1.0, shift);
      FrameAnchors anchors{0, 1, dim >= 2 ? 2 : -1, dim == 3 ? 3 : -1};
      EXPECT_LT(MaxDifference(AnchorPositions(estimate, anchors), body), 1e-12)
          << dim << "D, trial " << trial;
    }
  }
}

TEST(AnchorPositions, WithoutTheMirrorsAnchorTheEstimatesHandednessIsKept) {
  std::mt19937_64 rng(6);
  for (int dim = 2; dim <= 3; ++dim) {
    for (int trial = 0; trial < 20; ++trial) {
      const Matrix body = BodyInItsFrame(8, dim, 200 + trial);
      const auto q = RandomOrthogonal(dim, rng);
      const Matrix estimate = Moved(body, q, 1.0, std::vector<double>(dim, 1.0));
      const FrameAnchors anchors{0, 1, dim == 3 ? 2 : -1, -1};
      const Matrix anchored = AnchorPositions(estimate, anchors);
      Matrix mirrored = body;
      for (int r = 0; r < body.rows; ++r) mirrored(r, dim - 1) *= -1.0;
      // a rotation keeps the body's handedness, a mirror image flips it
      double det = dim == 2 ? q[0][0] * q[1][1] - q[0][1] * q[1][0]
                            : q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) -
                                  q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
                                  q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
      EXPECT_LT(MaxDifference(anchored, det > 0 ? body : mirrored), 1e-12) << dim << "D " << trial;
    }
  }
}

TEST(AnchorPositions, AnchorsThatFixNoFrameAreRefused) {
  Matrix line(4, 3);
  for (int r = 0; r < 4; ++r) line(r, 0) = r;  // every sensor on the x axis
  EXPECT_THROW(AnchorPositions(line, {0, 1, 2, -1}), std::invalid_argument);
  Matrix flat = testing::RandomLayout(5, 3, 3);
  for (int r = 0; r < 5; ++r) flat(r, 2) = 0.0;
  EXPECT_THROW(AnchorPositions(flat, {0, 1, 2, 3}), std::invalid_argument);  // up in the plane
  EXPECT_NO_THROW(AnchorPositions(flat, {0, 1, 2, -1}));
  const Matrix p = testing::RandomLayout(5, 2, 4);
  Matrix same = p;
  same(1, 0) = p(0, 0), same(1, 1) = p(0, 1);
  EXPECT_THROW(AnchorPositions(same, {0, 1, -1, -1}), std::invalid_argument);  // coincide
  EXPECT_THROW(AnchorPositions(p, {0, 0, -1, -1}), std::invalid_argument);     // repeated
  EXPECT_THROW(AnchorPositions(p, {0, 5, -1, -1}), std::invalid_argument);     // out of range
  EXPECT_THROW(AnchorPositions(p, {0, -1, -1, -1}), std::invalid_argument);    // no axis
  EXPECT_THROW(AnchorPositions(p, {0, 1, 2, 3}), std::invalid_argument);       // up in 2D
  EXPECT_THROW(AnchorPositions(testing::RandomLayout(5, 3, 4), {0, 1, -1, -1}),
               std::invalid_argument);  // 3D needs the plane
  EXPECT_THROW(AnchorPositions(testing::RandomLayout(5, 1, 4), {0, 1, 2, -1}),
               std::invalid_argument);  // no plane in 1D
}

TEST(AlignToReference, RecoversARandomSimilarityAndSaysWhetherItMirrored) {
  std::mt19937_64 rng(7);
  for (int dim = 1; dim <= 3; ++dim) {
    for (int trial = 0; trial < 50; ++trial) {
      const Matrix reference = testing::RandomLayout(10, dim, 300 + trial);
      const auto q = RandomOrthogonal(dim, rng);
      const double scale = std::uniform_real_distribution<double>(0.1, 30.0)(rng);
      std::vector<double> shift(dim, -2.0);
      // the estimate is the reference seen through q, a scale and a shift
      const Matrix estimate = Moved(reference, q, scale, shift);
      const std::vector<int> rows{0, 2, 3, 5, 7, 9};  // the others follow
      const FrameAlignment fit = AlignToReference(estimate, reference, rows, true);
      EXPECT_LT(MaxDifference(fit.positions, reference), 1e-9) << dim << "D " << trial;
      EXPECT_NEAR(fit.scale, 1.0 / scale, 1e-9 / scale);
      EXPECT_LT(fit.rms_residual, 1e-9);
      const double det = dim == 1   ? q[0][0]
                         : dim == 2 ? q[0][0] * q[1][1] - q[0][1] * q[1][0]
                                    : q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) -
                                          q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
                                          q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
      EXPECT_EQ(fit.mirrored, det < 0) << dim << "D " << trial;
    }
  }
}

TEST(AlignToReference, TheScaledFitIsTheProcrustesErrorsAlignment) {
  // AlignProcrustes (error_measures) fits the same similarity on its own
  for (int dim = 2; dim <= 3; ++dim) {
    for (unsigned seed = 0; seed < 30; ++seed) {
      const Matrix reference = testing::RandomLayout(12, dim, 400 + seed);
      const Matrix estimate = testing::RandomLayout(12, dim, 500 + seed);  // unrelated: a poor fit
      std::vector<int> all(12);
      for (int r = 0; r < 12; ++r) all[r] = r;
      const FrameAlignment fit = AlignToReference(estimate, reference, all, true);
      EXPECT_LT(MaxDifference(fit.positions, AlignProcrustes(reference, estimate).aligned), 1e-9);
    }
  }
}

TEST(AlignToReference, TheRigidFitKeepsDistancesAndNoNearbyMotionFitsBetter) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (unsigned seed = 0; seed < 20; ++seed) {
    const Matrix reference = testing::RandomLayout(8, 2, 600 + seed);
    Matrix estimate = Moved(reference, RandomOrthogonal(2, rng), 1.0, {3.0, -1.0});
    for (double& v : estimate.data) v += noise(rng);
    const std::vector<int> rows{0, 1, 2, 3, 4, 5, 6, 7};
    const FrameAlignment fit = AlignToReference(estimate, reference, rows, false);
    EXPECT_EQ(fit.scale, 1.0);
    const Matrix before = testing::EuclideanDistances(estimate);
    EXPECT_LT(MaxDifference(testing::EuclideanDistances(fit.positions), before), 1e-12);
    // turning or shifting the fitted layout a little never lowers the residual
    auto residual = [&](const Matrix& p) {
      double sum = 0.0;
      for (size_t k = 0; k < p.data.size(); ++k) sum += std::pow(p.data[k] - reference.data[k], 2);
      return std::sqrt(sum / p.rows);
    };
    EXPECT_NEAR(residual(fit.positions), fit.rms_residual, 1e-12);
    for (double angle : {-1e-3, 1e-3}) {
      for (double dx : {-1e-3, 0.0, 1e-3}) {
        const std::vector<std::vector<double>> turn{{std::cos(angle), std::sin(angle)},
                                                    {-std::sin(angle), std::cos(angle)}};
        EXPECT_GE(residual(Moved(fit.positions, turn, 1.0, {dx, -dx})), fit.rms_residual);
      }
    }
  }
}

TEST(AlignToReference, AFlatEstimateGoesIntoTheThreeDimensionalFrameOfItsReference) {
  std::mt19937_64 rng(9);
  for (unsigned seed = 0; seed < 20; ++seed) {
    // a flat array: in-plane coordinates, then tilted and shifted into 3D
    const Matrix flat = testing::RandomLayout(7, 2, 700 + seed);
    Matrix padded(7, 3);
    for (int r = 0; r < 7; ++r) padded(r, 0) = flat(r, 0), padded(r, 1) = flat(r, 1);
    const Matrix reference = Moved(padded, RandomOrthogonal(3, rng), 1.0, {0.5, -0.2, 1.0});
    const Matrix estimate = Moved(flat, RandomOrthogonal(2, rng), 40.0, {3.0, 3.0});
    const FrameAlignment fit = AlignToReference(estimate, reference, {0, 1, 2, 3, 4, 5}, true);
    ASSERT_EQ(fit.positions.cols, 3);
    EXPECT_LT(MaxDifference(fit.positions, reference), 1e-9) << seed;  // sensor 6 too
    EXPECT_NEAR(fit.scale, 1.0 / 40.0, 1e-12);
    EXPECT_FALSE(fit.mirrored);  // a mirror through the plane changes nothing
  }
}

TEST(AlignToReference, ReferencesThatFixNoFrameAreRefused) {
  const Matrix estimate = testing::RandomLayout(6, 2, 9);
  Matrix line(6, 2);
  for (int r = 0; r < 6; ++r) line(r, 0) = r, line(r, 1) = 2.0 * r;
  EXPECT_THROW(AlignToReference(estimate, line, {0, 1, 2, 3}, false), std::invalid_argument);
  const Matrix reference = testing::RandomLayout(6, 2, 10);
  EXPECT_THROW(AlignToReference(estimate, reference, {0, 1}, false), std::invalid_argument);
  EXPECT_THROW(AlignToReference(estimate, reference, {0, 1, 1}, false), std::invalid_argument);
  EXPECT_THROW(AlignToReference(estimate, reference, {0, 1, 6}, false), std::invalid_argument);
  EXPECT_THROW(AlignToReference(testing::RandomLayout(6, 3, 1), reference, {0, 1, 2, 3}, false),
               std::invalid_argument);  // a 3D estimate in a 2D frame
  Matrix collapsed(6, 2);
  EXPECT_THROW(AlignToReference(collapsed, reference, {0, 1, 2}, true), std::invalid_argument);
  EXPECT_NO_THROW(AlignToReference(collapsed, reference, {0, 1, 2}, false));
}

}  // namespace
}  // namespace bodyschema
