// e_r (eq. 8) and the Procrustes error, against slow references.
#include "bodyschema/error_measures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

// x -> s * Q x + t with Q a rotation (and a reflection if `mirror`).
Matrix Similarity(const Matrix& p, double angle, double scale, bool mirror, double tx,
                  double ty, double tz = 0.0) {
  Matrix out(p.rows, p.cols);
  const double c = std::cos(angle), s = std::sin(angle);
  for (int i = 0; i < p.rows; ++i) {
    double x = p(i, 0), y = p(i, 1), z = p.cols == 3 ? p(i, 2) : 0.0;
    if (mirror) y = -y;
    // rotate about z, then (3D) about x by the same angle
    double x1 = c * x - s * y, y1 = s * x + c * y, z1 = z;
    if (p.cols == 3) {
      const double y2 = c * y1 - s * z1, z2 = s * y1 + c * z1;
      y1 = y2;
      z1 = z2;
    }
    out(i, 0) = scale * x1 + tx;
    out(i, 1) = scale * y1 + ty;
    if (p.cols == 3) out(i, 2) = scale * z1 + tz;
  }
  return out;
}

// eq. (8) in 2D written literally with complex numbers, no mirror handling.
double RelativeErrorLiteral2d(const Matrix& truth, const Matrix& estimate) {
  const int n = truth.rows;
  auto canonical = [n](const Matrix& p) {
    std::complex<double> mean = 0.0;
    std::vector<std::complex<double>> z(n);
    for (int i = 0; i < n; ++i) mean += (z[i] = {p(i, 0), p(i, 1)}) / static_cast<double>(n);
    for (auto& v : z) v -= mean;
    const std::complex<double> first = z[0];
    // G(-arg x_1) x_i / |x_1|
    for (auto& v : z) v = v * std::polar(1.0, -std::arg(first)) / std::abs(first);
    return z;
  };
  const auto a = canonical(truth), b = canonical(estimate);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += std::abs(a[i] - b[i]);
  return sum / n;
}

Matrix MirrorY(const Matrix& p) {
  Matrix out = p;
  for (int i = 0; i < p.rows; ++i) out(i, 1) = -out(i, 1);
  return out;
}

TEST(RelativeError, MatchesLiteralEquationEightOnRandomInputs) {
  for (unsigned seed = 1; seed <= 50; ++seed) {
    const Matrix truth = testing::RandomLayout(8, 2, seed);
    const Matrix estimate = testing::RandomLayout(8, 2, seed + 1000);
    const double expected = std::min(RelativeErrorLiteral2d(truth, estimate),
                                     RelativeErrorLiteral2d(truth, MirrorY(estimate)));
    EXPECT_NEAR(RelativeError(truth, estimate), expected, 1e-12) << seed;
  }
}

TEST(ErrorMeasures, ZeroForSimilarCopies) {
  for (int dim : {2, 3}) {
    for (unsigned seed = 1; seed <= 10; ++seed) {
      const Matrix truth = testing::RandomLayout(9, dim, seed);
      for (bool mirror : {false, true}) {
        const Matrix copy = Similarity(truth, 0.3 * seed, 0.01 + seed, mirror, 5.0, -2.0, 1.0);
        EXPECT_NEAR(RelativeError(truth, copy), 0.0, 1e-9) << dim << " " << seed;
        EXPECT_NEAR(ProcrustesError(truth, copy), 0.0, 1e-9) << dim << " " << seed;
      }
    }
  }
}

TEST(ErrorMeasures, LargeForRandomConfigurations) {
  for (int dim : {2, 3}) {
    double relative = 0.0, procrustes = 0.0;
    const int trials = 40;
    for (unsigned seed = 1; seed <= trials; ++seed) {
      const Matrix truth = testing::RandomLayout(10, dim, seed);
      const Matrix guess = testing::RandomLayout(10, dim, seed + 500);
      relative += RelativeError(truth, guess) / trials;
      procrustes += ProcrustesError(truth, guess) / trials;
    }
    EXPECT_GT(relative, 0.5) << dim;
    EXPECT_GT(procrustes, 0.5) << dim;
    EXPECT_LE(procrustes, 1.0) << dim;  // never worse than collapsing to a point
  }
}

// Slow Procrustes: scan rotation angles (and the mirror), closed-form scale.
double ProcrustesBruteForce2d(const Matrix& truth, const Matrix& estimate) {
  const int n = truth.rows;
  auto centred = [n](const Matrix& p) {
    std::vector<std::complex<double>> z(n);
    std::complex<double> mean = 0.0;
    for (int i = 0; i < n; ++i) mean += (z[i] = {p(i, 0), p(i, 1)}) / static_cast<double>(n);
    for (auto& v : z) v -= mean;
    return z;
  };
  auto x = centred(truth);
  double radius = 0.0;
  for (auto& v : x) radius += std::norm(v) / n;
  radius = std::sqrt(radius);
  for (auto& v : x) v /= radius;
  double best = 1e300;
  for (bool mirror : {false, true}) {
    auto y = centred(estimate);
    if (mirror) for (auto& v : y) v = std::conj(v);
    // refine the angle on finer and finer grids
    double lo = 0.0, hi = 2 * std::numbers::pi;
    double best_angle = 0.0;
    for (int level = 0; level < 6; ++level) {
      double level_best = 1e300;
      for (int k = 0; k <= 400; ++k) {
        const double a = lo + (hi - lo) * k / 400.0;
        const auto rot = std::polar(1.0, a);
        double num = 0.0, den = 0.0;
        for (int i = 0; i < n; ++i) {
          num += std::real(std::conj(rot * y[i]) * x[i]);
          den += std::norm(y[i]);
        }
        const double s = std::max(0.0, num / den);
        double e = 0.0;
        for (int i = 0; i < n; ++i) e += std::norm(x[i] - s * rot * y[i]);
        if (e < level_best) {
          level_best = e;
          best_angle = a;
        }
      }
      const double span = (hi - lo) / 400.0 * 2;
      lo = best_angle - span;
      hi = best_angle + span;
      best = std::min(best, std::sqrt(level_best / n));
    }
  }
  return best;
}

TEST(ProcrustesError, MatchesBruteForceOnRandomInputs) {
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const Matrix truth = testing::RandomLayout(7, 2, seed);
    Matrix estimate = testing::RandomLayout(7, 2, seed + 77);
    // a noisy similar copy, so errors span small and large
    const Matrix copy = Similarity(truth, seed, 3.0, seed % 2, 1, 1);
    for (size_t e = 0; e < estimate.data.size(); ++e) {
      estimate.data[e] = copy.data[e] + (seed % 5) * 0.2 * estimate.data[e];
    }
    EXPECT_NEAR(ProcrustesError(truth, estimate), ProcrustesBruteForce2d(truth, estimate), 1e-7)
        << seed;
  }
}

TEST(ProcrustesError, AlignedEstimateLandsOnTheTruth) {
  const Matrix truth = testing::RandomLayout(6, 3, 4);
  const Matrix copy = Similarity(truth, 1.1, 0.2, true, 3, 4, 5);
  const ProcrustesAlignment alignment = AlignProcrustes(truth, copy);
  for (size_t e = 0; e < truth.data.size(); ++e) {
    EXPECT_NEAR(alignment.aligned.data[e], truth.data[e], 1e-9);
  }
}

TEST(ErrorMeasures, CollapsedEstimateIsFiniteAndWorst) {
  const Matrix truth = testing::RandomLayout(8, 2, 3);
  const Matrix collapsed(8, 2, 0.25);
  EXPECT_NEAR(ProcrustesError(truth, collapsed), 1.0, 1e-12);
  const double e = RelativeError(truth, collapsed);
  EXPECT_TRUE(std::isfinite(e));
  EXPECT_GT(e, 0.5);
}

TEST(RelativeError, ReferenceSensorAtTheCentroidFallsBackToTheNext) {
  Matrix truth(4, 2);
  truth.data = {0, 0.5, 1, 0, -1, 0, 0, 1.5};  // sensor 1 sits at the centroid (0, 0.5)
  const Matrix estimate = testing::RandomLayout(4, 2, 31);
  // the same as eq. (8) with sensor 2 as the reference: swap rows 0 and 1
  auto swapped = [](Matrix p) {
    std::swap(p(0, 0), p(1, 0));
    std::swap(p(0, 1), p(1, 1));
    return p;
  };
  const double expected =
      std::min(RelativeErrorLiteral2d(swapped(truth), swapped(estimate)),
               RelativeErrorLiteral2d(swapped(truth), MirrorY(swapped(estimate))));
  EXPECT_GT(expected, 0.1);
  EXPECT_NEAR(RelativeError(truth, estimate), expected, 1e-12);
}

TEST(EvaluateSchema, NamesTheSensorThatFixesEquationEightsFrameAndHowFarOutItSits) {
  Matrix truth(4, 2);
  truth.data = {0, 0.5, 1, 0, -1, 0, 0, 1.5};  // sensor 1 at the centroid (0, 0.5)
  const SchemaErrors errors = EvaluateSchema(truth, testing::RandomLayout(4, 2, 31), {});
  EXPECT_EQ(errors.frame_sensor, 1);  // the next, as eq. (8) falls back
  // |(1, -0.5)| over the RMS radius sqrt((0 + 1.25 + 1.25 + 1) / 4)
  EXPECT_NEAR(errors.frame_sensor_radius, std::sqrt(1.25) / std::sqrt(3.5 / 4.0), 1e-12);
  // a sensor left out is skipped: the frame sensor is a row of the truth
  EXPECT_EQ(EvaluateSchema(truth, testing::RandomLayout(4, 2, 31), {1}).frame_sensor, 0);
}

TEST(ErrorMeasures, BadShapesThrow) {
  EXPECT_THROW(RelativeError(Matrix(3, 2), Matrix(3, 3)), std::invalid_argument);
  EXPECT_THROW(ProcrustesError(Matrix(3, 2), Matrix(3, 2)), std::invalid_argument);
}

TEST(ProjectToDimension, FlatRingKeepsItsDistances) {
  Matrix ring(8, 3);
  for (int i = 0; i < 8; ++i) {
    ring(i, 0) = std::cos(i * 0.8);
    ring(i, 1) = std::sin(i * 0.8);
    ring(i, 2) = 0.02;
  }
  const Matrix flat = ProjectToDimension(ring, 2);
  ASSERT_EQ(flat.cols, 2);
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      const double d3 = std::hypot(ring(i, 0) - ring(j, 0), ring(i, 1) - ring(j, 1));
      const double d2 = std::hypot(flat(i, 0) - flat(j, 0), flat(i, 1) - flat(j, 1));
      EXPECT_NEAR(d2, d3, 1e-12);
    }
  }
}

TEST(ProjectToDimension, ConstantHeightIsDroppedKeepingTheFrame) {
  Matrix ring(3, 3);
  ring.data = {1, 2, 0.5, 3, 4, 0.5, 5, 7, 0.5};
  const Matrix flat = ProjectToDimension(ring, 2);
  EXPECT_EQ(flat.data, (std::vector<double>{1, 2, 3, 4, 5, 7}));
}

TEST(EvaluateSchema, LeavesOutExcludedSensors) {
  const Matrix truth = testing::RandomLayout(5, 2, 6);
  Matrix estimate = Similarity(truth, 0.4, 2, false, 0, 0);
  estimate(4, 0) = 100.0;  // a wild sensor, excluded
  const SchemaErrors errors = EvaluateSchema(truth, estimate, {4});
  EXPECT_TRUE(errors.valid);
  EXPECT_EQ(errors.sensors_used, 4);
  EXPECT_NEAR(errors.procrustes, 0.0, 1e-9);
  EXPECT_FALSE(EvaluateSchema(truth, estimate, {0, 1, 2, 3}).valid);
  // two sensors left: any estimate of them aligns exactly, so no error is
  // given (a skin with two taxels measured once scored 0); three are enough
  const Matrix wild = testing::RandomLayout(5, 2, 99);
  EXPECT_FALSE(EvaluateSchema(truth, wild, {0, 1, 2}).valid);
  EXPECT_TRUE(EvaluateSchema(truth, wild, {0, 1}).valid);
  EXPECT_GT(EvaluateSchema(truth, wild, {0, 1}).procrustes, 0.01);
}

// Any finite scale of the truth or the estimate gives the errors of ordinary
// sizes: no overflow past 1e154 (whose squares overflow), no "not defined"
// for a truth of 1e-200 (whose squares underflow), never a NaN.
TEST(ErrorMeasures, AnyFiniteScaleGivesTheSameErrors) {
  const Matrix truth = testing::RandomLayout(7, 3, 61);
  Matrix estimate = truth;
  for (double& v : estimate.data) v = 40.0 * v + 0.01 * std::sin(17.0 * v);
  const SchemaErrors ordinary = EvaluateSchema(truth, estimate, {});
  ASSERT_TRUE(ordinary.valid);
  for (double truth_scale : {1e-200, 1e154, 1e300, 1.0}) {
    for (double estimate_scale : {1e-300, 1e200, 1.0}) {
      Matrix t = truth, e = estimate;
      for (double& v : t.data) v *= truth_scale;
      for (double& v : e.data) v *= estimate_scale;
      const SchemaErrors errors = EvaluateSchema(t, e, {});
      ASSERT_TRUE(errors.valid) << truth_scale << " " << estimate_scale;
      EXPECT_NEAR(errors.relative, ordinary.relative, 1e-9) << truth_scale << " " << estimate_scale;
      EXPECT_NEAR(errors.procrustes, ordinary.procrustes, 1e-9) << truth_scale;
      const ProcrustesAlignment aligned = AlignProcrustes(t, e);
      for (size_t k = 0; k < t.data.size(); ++k) {
        EXPECT_NEAR(aligned.aligned.data[k] / truth_scale,
                    AlignProcrustes(truth, estimate).aligned.data[k], 1e-9);
      }
      const Matrix projected = ProjectToDimension(t, 2);
      for (double v : projected.data) EXPECT_TRUE(std::isfinite(v));
    }
  }
}

TEST(KnownDistanceScale, MakesTheTwoSensorsThatFarApart) {
  const Matrix estimate = testing::RandomLayout(6, 3, 71);
  const double scale = KnownDistanceScale(estimate, 1, 4, 0.25);
  double squared = 0.0;
  for (int c = 0; c < 3; ++c) squared += std::pow(scale * (estimate(1, c) - estimate(4, c)), 2);
  EXPECT_NEAR(std::sqrt(squared), 0.25, 1e-15);
  EXPECT_THROW(KnownDistanceScale(estimate, 2, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(KnownDistanceScale(estimate, 0, 6, 1.0), std::invalid_argument);
  EXPECT_THROW(KnownDistanceScale(estimate, 0, 1, 0.0), std::invalid_argument);
  EXPECT_THROW(KnownDistanceScale(estimate, 0, 1, std::nan("")), std::invalid_argument);
  EXPECT_THROW(KnownDistanceScale(Matrix(3, 2), 0, 1, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace bodyschema
