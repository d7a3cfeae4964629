// The far-field model against the truth it was generated from: exact on
// exact data, near the noise floor on noisy data with gaps and wild values.
#include "bodyschema/far_field.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "bodyschema/error_measures.hpp"
#include "support/arrival_events.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

using testing::EventNoise;
using testing::EventSet;
using testing::FarFieldEvents;

// The RMS distance between the fit and the truth after a rotation (and
// mirror) and a translation, but no scaling: the fit must be metric.
double RigidRmsError(const Matrix& truth, const Matrix& fit) {
  Eigen::MatrixXd a(truth.rows, truth.cols), b(fit.rows, fit.cols);
  for (int i = 0; i < truth.rows; ++i) {
    for (int c = 0; c < truth.cols; ++c) a(i, c) = truth(i, c), b(i, c) = fit(i, c);
  }
  a.rowwise() -= a.colwise().mean();
  b.rowwise() -= b.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(b.transpose() * a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::MatrixXd rotation = svd.matrixU() * svd.matrixV().transpose();
  return std::sqrt((b * rotation - a).squaredNorm() / a.rows());
}

// The noise floor: the RMS position error of least squares given the true
// directions and event times, sigma c sqrt(tr((sum_k u_k u_k^T)^-1)) for a
// sensor, over the cells the generator left clean and present.
double NoiseFloor(const EventSet& set, double sigma, double speed) {
  const int d = set.layout.cols;
  double total = 0.0;
  for (int i = 0; i < set.times.rows; ++i) {
    Eigen::MatrixXd information = Eigen::MatrixXd::Zero(d, d);
    for (int k = 0; k < set.times.cols; ++k) {
      if (std::isnan(set.times(i, k)) || set.wild(i, k)) continue;
      Eigen::VectorXd u(d);
      for (int c = 0; c < d; ++c) u(c) = set.directions(k, c);
      information += u * u.transpose();
    }
    total += sigma * sigma * speed * speed * information.inverse().trace();
  }
  return std::sqrt(total / set.times.rows);
}

TEST(FarField, RecoversAnExactArrayInMetresWithItsDirections) {
  std::mt19937_64 rng(3);
  for (int dim : {2, 3}) {
    const Matrix layout = testing::UniformLayout(12, dim, 0.2, rng);
    const EventSet set = FarFieldEvents(layout, 60, 343.0, EventNoise{}, 11);
    FarFieldOptions options;
    options.dim = dim;
    options.speed = 343.0;
    const FarFieldResult fit = FitFarField(set.times, options);
    ASSERT_EQ(fit.status, MappingStatus::kOk) << fit.message;
    EXPECT_LT(RigidRmsError(layout, fit.positions), 1e-9) << dim << "D";
    EXPECT_EQ(fit.cells_rejected, 0);
    EXPECT_LT(fit.residual_rms, 1e-12);
    // the directions, in the fit's frame: |u| = 1 and p_i . u_k / c reproduce the lags
    for (int k = 0; k < 60; ++k) {
      double norm = 0.0;
      for (int c = 0; c < dim; ++c) norm += fit.directions(k, c) * fit.directions(k, c);
      EXPECT_NEAR(norm, 1.0, 1e-9);
      double lag_fit = 0.0, lag_true = 0.0;
      for (int c = 0; c < dim; ++c) {
        lag_fit += (fit.positions(1, c) - fit.positions(0, c)) * fit.directions(k, c);
        lag_true += (layout(1, c) - layout(0, c)) * set.directions(k, c);
      }
      EXPECT_NEAR(lag_fit, lag_true, 1e-9);
    }
  }
}

TEST(FarField, NoisyArraysWithGapsAndWildValuesComeWithinTwiceTheNoiseFloor) {
  struct Case { int sensors, dim, events; double size, sigma; };
  for (const Case c : {Case{16, 2, 200, 0.3, 2e-6}, Case{48, 3, 540, 0.25, 5e-6},
                       Case{8, 3, 300, 0.1, 1e-6}, Case{24, 2, 1000, 1.0, 2e-5}}) {
    std::mt19937_64 rng(c.sensors);
    const Matrix layout = testing::UniformLayout(c.sensors, c.dim, c.size, rng);
    EventNoise noise{c.sigma, 0.2, 0.01, 0.1};
    const EventSet set = FarFieldEvents(layout, c.events, 343.0, noise, 5 + c.sensors);
    FarFieldOptions options;
    options.dim = c.dim;
    options.speed = 343.0;
    const FarFieldResult fit = FitFarField(set.times, options);
    ASSERT_EQ(fit.status, MappingStatus::kOk) << fit.message;
    const double floor = NoiseFloor(set, c.sigma, 343.0);
    const double error = RigidRmsError(layout, fit.positions);
    EXPECT_LE(error, 2.0 * floor) << c.sensors << " sensors " << c.dim << "D: error " << error
                                  << " m, floor " << floor << " m";
    // the Procrustes error (scale-free) of the target, for the record
    EXPECT_LE(ProcrustesError(layout, fit.positions), 2.0 * floor / testing::RmsRadius(layout));
  }
}

TEST(FarField, DirectionsInOnePlaneCannotGiveThreeDimensions) {
  std::mt19937_64 rng(4);
  const Matrix layout = testing::UniformLayout(10, 3, 0.2, rng);
  // plane waves in the xy plane only: heights are unobserved
  Matrix flat_layout = layout;
  EventSet set = FarFieldEvents(Matrix(10, 2), 80, 343.0, EventNoise{}, 2);
  for (int i = 0; i < 10; ++i) {
    for (int k = 0; k < 80; ++k) {
      set.times(i, k) = 1.0 + (layout(i, 0) * set.directions(k, 0) +
                               layout(i, 1) * set.directions(k, 1)) / 343.0;
    }
  }
  FarFieldOptions options;
  options.dim = 3;
  options.speed = 343.0;
  const FarFieldResult fit = FitFarField(set.times, options);
  EXPECT_NE(fit.status, MappingStatus::kOk);
  EXPECT_NE(fit.message.find("do not span 3 dimensions"), std::string::npos) << fit.message;
  options.dim = 2;  // the xy projection is what the events observe
  const FarFieldResult planar = FitFarField(set.times, options);
  ASSERT_EQ(planar.status, MappingStatus::kOk) << planar.message;
  Matrix xy(10, 2);
  for (int i = 0; i < 10; ++i) xy(i, 0) = layout(i, 0), xy(i, 1) = layout(i, 1);
  EXPECT_LT(RigidRmsError(xy, planar.positions), 1e-9);
  // with timing noise the third factor fits noise only: still refused
  std::mt19937_64 noise_rng(6);
  std::normal_distribution<double> noise(0.0, 1e-6);
  for (double& t : set.times.data) t += noise(noise_rng);
  options.dim = 3;
  const FarFieldResult noisy = FitFarField(set.times, options);
  EXPECT_NE(noisy.status, MappingStatus::kOk);
  EXPECT_NE(noisy.message.find("do not span 3 dimensions"), std::string::npos) << noisy.message;
}

TEST(FarField, TooLittleDataIsSaidNotGuessed) {
  FarFieldOptions options;
  options.dim = 3;
  const Matrix too_few_sensors(4, 50, 0.0);
  FarFieldResult fit = FitFarField(too_few_sensors, options);
  EXPECT_EQ(fit.status, MappingStatus::kNotEnoughData);
  EXPECT_NE(fit.message.find("at least 5 sensors"), std::string::npos) << fit.message;
  std::mt19937_64 rng(1);
  const EventSet set = FarFieldEvents(testing::UniformLayout(8, 3, 0.2, rng), 5, 1.0, {}, 1);
  fit = FitFarField(set.times, options);
  EXPECT_EQ(fit.status, MappingStatus::kNotEnoughData);
  EXPECT_NE(fit.message.find("at least 7 events"), std::string::npos) << fit.message;
  options.speed = 0.0;
  EXPECT_THROW(FitFarField(set.times, options), std::invalid_argument);
}

TEST(FarField, ASensorInTooFewEventsSitsAtTheCentroidAndIsListed) {
  std::mt19937_64 rng(8);
  const Matrix layout = testing::UniformLayout(9, 2, 0.2, rng);
  EventSet set = FarFieldEvents(layout, 100, 343.0, EventNoise{}, 3);
  for (int k = 2; k < 100; ++k) set.times(4, k) = std::nan("");  // sensor 4 in two events only
  FarFieldOptions options;
  options.dim = 2;
  options.speed = 343.0;
  const FarFieldResult fit = FitFarField(set.times, options);
  ASSERT_EQ(fit.status, MappingStatus::kOk) << fit.message;
  EXPECT_EQ(fit.unmeasured_sensors, std::vector<int>{4});
  EXPECT_EQ(fit.positions(4, 0), 0.0);
}

}  // namespace
}  // namespace bodyschema
