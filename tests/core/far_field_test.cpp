// The far-field model against the truth it was generated from: exact on
// exact data, near the noise floor on noisy data with gaps and wild values.
#include "bodyschema/far_field.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <string>

#include "bodyschema/error_measures.hpp"
#include "support/arrival_events.hpp"
#include "support/plane_wave_reference.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

using testing::EventNoise;
using testing::EventSet;
using testing::FarFieldEvents;
using testing::GeometryCase;
using testing::kGeometries;
using testing::RigidRmsError;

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

EventSet GeometryArray(const GeometryCase& g, double missing, double wild, unsigned seed) {
  std::mt19937_64 rng(seed);
  const Matrix layout = testing::BallLayout(g.dim == 3 ? 16 : 12, g.dim, 0.15, rng);
  return FarFieldEvents(layout, 400, 343.0, EventNoise{20e-6, missing, wild, 5e-3}, seed + 1,
                        g.spread);
}

// Procrustes errors against the truth, and the floor in the same units.
struct FitScore {
  double error = 0.0, floor = 0.0;
};

FitScore ScoreFit(const GeometryCase& g, const EventSet& set) {
  FarFieldOptions options;
  options.dim = g.dim;
  options.speed = 343.0;
  const FarFieldResult fit = FitFarField(set.times, options);
  EXPECT_EQ(fit.status, MappingStatus::kOk) << g.name << ": " << fit.message;
  const double radius = testing::RmsRadius(set.layout);
  return {ProcrustesError(set.layout, fit.positions),
          testing::PlaneWaveNoiseFloor(set, 20e-6, 343.0) / radius};
}

// FarFieldLong: 400-event arrays, labelled long (30-50x slower under the
// sanitizers, where the lighter tests here and arrivals_fuzz run the fit).
//
// The target: within 1.25 x the noise floor + 0.005 (in the mean of
// the arrays; each within 2 x, as one array's error scatters about it).
TEST(FarFieldLong, EveryGeometryWithGapsAndWildCellsComesToTheNoiseFloor) {
  for (const GeometryCase& g : kGeometries) {
    double error = 0.0, floor = 0.0;
    constexpr int kArrays = 5;
    for (unsigned seed = 0; seed < kArrays; ++seed) {
      const FitScore score = ScoreFit(g, GeometryArray(g, 0.15, 0.01, 100 + 7 * seed));
      EXPECT_LE(score.error, 2.0 * score.floor + 0.005) << g.name << " array " << seed;
      error += score.error / kArrays;
      floor += score.floor / kArrays;
    }
    EXPECT_LE(error, 1.25 * floor + 0.005)
        << g.name << ": mean error " << error << ", floor " << floor;
  }
}

// The far end of the faults the model takes: 30% missing, 5% wild cells,
// wild by +-5 ms or by +-0.3 ms (inside the array's own spread of times).
TEST(FarFieldLong, ThirtyPercentMissingAndFivePercentWildCellsStillFit) {
  for (const GeometryCase& g : {kGeometries[0], kGeometries[1], kGeometries[3]}) {
    for (double wild_scale : {5e-3, 3e-4}) {
      for (unsigned seed = 0; seed < 2; ++seed) {
        std::mt19937_64 rng(seed);
        const Matrix layout = testing::BallLayout(g.dim == 3 ? 16 : 12, g.dim, 0.15, rng);
        const EventSet set = FarFieldEvents(
            layout, 400, 343.0, EventNoise{20e-6, 0.3, 0.05, wild_scale}, seed, g.spread);
        const FitScore score = ScoreFit(g, set);
        EXPECT_LE(score.error, 1.25 * score.floor + 0.005)
            << g.name << ", wild +-" << wild_scale << " s, array " << seed << ": floor "
            << score.floor;
      }
    }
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

// A 3D fit of `times` at 343 m/s must be refused with a message that says `why`.
void ExpectRefusal(const Matrix& times, const std::string& why) {
  FarFieldOptions options;
  options.dim = 3;
  options.speed = 343.0;
  const FarFieldResult fit = FitFarField(times, options);
  EXPECT_NE(fit.status, MappingStatus::kOk);
  EXPECT_NE(fit.message.find(why), std::string::npos) << fit.message;
}

// Plane waves within 1 degree of the horizon: heights are not in the data.
TEST(FarField, DirectionsInAThinBandAreSaidNotToSpanThreeDimensions) {
  std::mt19937_64 rng(5);
  const Matrix layout = testing::BallLayout(16, 3, 0.15, rng);
  EventSet set = FarFieldEvents(layout, 400, 343.0, EventNoise{}, 9);
  std::uniform_real_distribution<double> azimuth(0.0, 2 * std::numbers::pi), tilt(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 20e-6);
  for (int k = 0; k < 400; ++k) {
    const double a = azimuth(rng), e = tilt(rng) * std::numbers::pi / 180.0;
    for (int i = 0; i < 16; ++i) {
      set.times(i, k) = 1.0 + noise(rng) +
                        (layout(i, 0) * std::cos(e) * std::cos(a) +
                         layout(i, 1) * std::cos(e) * std::sin(a) + layout(i, 2) * std::sin(e)) /
                            343.0;
    }
  }
  ExpectRefusal(set.times, "do not span 3 dimensions");
}

// A table where a third of the cells are wild: no plane-wave fit of the rest
// is trusted, and the message says how much of the table it would fit.
TEST(FarFieldLong, ATableMostlyOffTheModelIsRefusedWithTheShareItFits) {
  std::mt19937_64 rng(12);
  const Matrix layout = testing::BallLayout(16, 3, 0.15, rng);
  const EventSet set = FarFieldEvents(layout, 300, 343.0, EventNoise{2e-6, 0.0, 0.3, 5e-3}, 4);
  ExpectRefusal(set.times, "the far-field model fits only");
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
