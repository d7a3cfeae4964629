// The point-source model against the truth it was generated from and against
// a dense reference fit: exact on exact data, within 1.5x the noise floor on
// noisy data with gaps and wild values, and refused in one line where the
// events cannot place the sensors.
#include "bodyschema/point_source.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "support/arrival_events.hpp"
#include "support/plane_wave_reference.hpp"
#include "support/point_source_reference.hpp"

namespace bodyschema {
namespace {

using testing::BallLayout;
using testing::EventNoise;
using testing::EventSet;
using testing::RigidRmsError;

// The target cases: a skin patch of 30 taxels (0.2 m, a surface wave of
// 20 m/s, 600 touches on it) and a room (12 microphones in a ball of 0.25 m,
// 40 claps about them, 343 m/s).
struct PointSourceCase {
  const char* name;
  int dim;
};
constexpr PointSourceCase kSkin{"skin", 2}, kRoom{"room", 3};

EventSet MakeEvents(const PointSourceCase& kind, const EventNoise& noise, unsigned seed,
                    double* speed) {
  std::mt19937_64 rng(seed);
  if (kind.dim == 2) {
    *speed = 20.0;
    return testing::SkinEvents(testing::UniformLayout(30, 2, 0.2, rng), 600, 0.2, 20.0, noise,
                               seed + 100);
  }
  *speed = 343.0;
  return testing::RoomEvents(BallLayout(12, 3, 0.25, rng), 40, 343.0, noise, seed + 100);
}

PointSourceResult Fit(const EventSet& set, int dim, double speed) {
  PointSourceOptions options;
  options.dim = dim;
  options.speed = speed;
  return FitPointSources(set.times, options);
}

// The rigid motion (with a mirror) that takes the fit's sensors onto the
// truth, applied to a fitted point.
struct RigidAlignment {
  Eigen::MatrixXd rotation;
  Eigen::RowVectorXd fit_mean, truth_mean;
  Eigen::RowVectorXd Apply(const Eigen::RowVectorXd& point) const {
    return (point - fit_mean) * rotation + truth_mean;
  }
};

RigidAlignment Align(const Matrix& truth, const Matrix& fit) {
  Eigen::MatrixXd a(truth.rows, truth.cols), b(fit.rows, fit.cols);
  for (int i = 0; i < truth.rows; ++i) {
    for (int c = 0; c < truth.cols; ++c) a(i, c) = truth(i, c), b(i, c) = fit(i, c);
  }
  RigidAlignment alignment{Eigen::MatrixXd(), b.colwise().mean(), a.colwise().mean()};
  a.rowwise() -= alignment.truth_mean;
  b.rowwise() -= alignment.fit_mean;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(b.transpose() * a,
                                        Eigen::ComputeFullU | Eigen::ComputeFullV);
  alignment.rotation = svd.matrixU() * svd.matrixV().transpose();
  return alignment;
}

// A small skin (12 taxels, 60 touches) or the room, noise-free.
EventSet SmallEvents(const PointSourceCase& kind, const EventNoise& noise, unsigned seed,
                     double* speed) {
  std::mt19937_64 rng(seed);
  *speed = kind.dim == 2 ? 20.0 : 343.0;
  return kind.dim == 2
             ? testing::SkinEvents(testing::UniformLayout(12, 2, 0.2, rng), 60, 0.2, *speed, noise,
                                   seed + 100)
             : testing::RoomEvents(BallLayout(12, 3, 0.25, rng), 40, *speed, noise, seed + 100);
}

TEST(PointSource, ExactSkinsAndRoomsComeBackExactlyWithTheirSourcesAndTimes) {
  for (const PointSourceCase& kind : {kSkin, kRoom}) {
    for (unsigned seed : {1u, 2u}) {
      double speed = 0.0;
      const EventSet set = SmallEvents(kind, EventNoise{}, seed, &speed);
      const PointSourceResult fit = Fit(set, kind.dim, speed);
      ASSERT_EQ(fit.status, MappingStatus::kOk) << kind.name << ": " << fit.message;
      EXPECT_LT(RigidRmsError(set.layout, fit.positions), 1e-7) << kind.name << " seed " << seed;
      EXPECT_EQ(fit.cells_rejected, 0) << kind.name;
      const RigidAlignment alignment = Align(set.layout, fit.positions);
      for (int k = 0; k < set.times.cols; ++k) {
        ASSERT_TRUE(fit.event_used[k]);
        ASSERT_FALSE(fit.source_far[k]) << kind.name << " event " << k;
        Eigen::RowVectorXd place(kind.dim), truth(kind.dim);
        for (int c = 0; c < kind.dim; ++c) {
          place(c) = fit.sources(k, c), truth(c) = set.sources(k, c);
        }
        EXPECT_LT((alignment.Apply(place) - truth).norm(), 1e-6) << kind.name << " event " << k;
        EXPECT_NEAR(fit.emission_times[k], set.emitted[k], 1e-8) << kind.name << " event " << k;
      }
    }
  }
}

// The target cases, 10-20 s in all: labelled long.
TEST(PointSourceLong, NoisyTablesWithGapsAndWildCellsComeWithinOneAndAHalfNoiseFloors) {
  // the skin: touch onsets to 0.2 ms (4 mm of a 20 m/s wave), 10% missing,
  // 1% wild; the room: 20 us, 15% missing, 1% wild of up to 5 ms
  for (const PointSourceCase& kind : {kSkin, kRoom}) {
    for (unsigned seed : {3u, 4u, 5u}) {
      const double sigma = kind.dim == 2 ? 2e-4 : 2e-5;
      const EventNoise noise{sigma, kind.dim == 2 ? 0.1 : 0.15, 0.01, kind.dim == 2 ? 0.05 : 5e-3};
      double speed = 0.0;
      const EventSet set = MakeEvents(kind, noise, seed, &speed);
      const PointSourceResult fit = Fit(set, kind.dim, speed);
      ASSERT_EQ(fit.status, MappingStatus::kOk) << kind.name << ": " << fit.message;
      const double error = RigidRmsError(set.layout, fit.positions);
      const double floor = testing::PointSourceNoiseFloor(set, sigma, speed);
      EXPECT_LT(error, 1.5 * floor) << kind.name << " seed " << seed << ": floor " << floor;
      if (kind.dim == 2) {
        EXPECT_LT(error, 0.02) << "seed " << seed;  // the target, in m
      }
      // the fit's own uncertainty is the floor at the fit: within a factor 1.5
      EXPECT_GT(fit.position_uncertainty, floor / 1.5) << kind.name << " seed " << seed;
      EXPECT_LT(fit.position_uncertainty, floor * 1.5) << kind.name << " seed " << seed;
      // the residuals' RMS is sigma less the fit's unknowns' share of the cells
      const int used =
          static_cast<int>(std::count(fit.event_used.begin(), fit.event_used.end(), 1));
      const double kept = static_cast<double>(fit.cells_observed - fit.cells_rejected);
      const double unknowns =
          set.layout.rows * kind.dim + used * (kind.dim + 1) - kind.dim * (kind.dim + 1) / 2;
      const double expected = sigma * std::sqrt((kept - unknowns) / kept);
      EXPECT_NEAR(fit.residual_rms, expected, 0.1 * expected) << kind.name << " seed " << seed;
    }
  }
}

TEST(PointSourceLong, TheFastFitReachesTheDenseReferencesOptimum) {
  // clean cells with noise: the reference started at the truth finds the
  // optimum there; the fast fit, started from the data alone, must reach it
  // (small tables: the reference's normal equations are dense)
  for (const PointSourceCase& kind : {kSkin, kRoom}) {
    for (unsigned seed : {6u, 7u}) {
      const double sigma = kind.dim == 2 ? 2e-4 : 2e-5;
      double speed = 0.0;
      const EventSet set = SmallEvents(kind, EventNoise{sigma, 0.1, 0.0, 0.0}, seed, &speed);
      const PointSourceResult fit = Fit(set, kind.dim, speed);
      ASSERT_EQ(fit.status, MappingStatus::kOk) << kind.name << ": " << fit.message;
      const testing::PointSourceParameters reference =
          testing::ReferencePointSourceFit(set.times, testing::TruePointSources(set, speed));
      Matrix reference_positions(set.layout.rows, kind.dim);
      for (int i = 0; i < set.layout.rows; ++i) {
        for (int c = 0; c < kind.dim; ++c) reference_positions(i, c) = speed * reference.q(i, c);
      }
      const double floor = testing::PointSourceNoiseFloor(set, sigma, speed);
      EXPECT_LT(RigidRmsError(reference_positions, fit.positions), 0.01 * floor)
          << kind.name << " seed " << seed;
      // no cell rejected: the same sum of squares, the fast one's no higher
      ASSERT_EQ(fit.cells_rejected, 0) << kind.name << " seed " << seed;
      const double reference_cost = testing::PointSourceCost(set.times, reference);
      const double fit_cost =
          fit.residual_rms * fit.residual_rms * static_cast<double>(fit.cells_observed);
      EXPECT_LT(fit_cost, reference_cost * (1.0 + 1e-6)) << kind.name << " seed " << seed;
      EXPECT_GT(fit_cost, reference_cost * (1.0 - 1e-3)) << kind.name << " seed " << seed;
    }
  }
}

TEST(PointSource, FarSourcesArePlaneWavesWithTheirDirections) {
  std::mt19937_64 rng(8);
  const Matrix layout = BallLayout(12, 3, 0.25, rng);
  const testing::EventSet waves =
      testing::FarFieldEvents(layout, 60, 343.0, EventNoise{}, 9, testing::DirectionSpread::kAll);
  const PointSourceResult fit = Fit(waves, 3, 343.0);
  ASSERT_EQ(fit.status, MappingStatus::kOk) << fit.message;
  EXPECT_LT(RigidRmsError(layout, fit.positions), 1e-7);
  const RigidAlignment alignment = Align(layout, fit.positions);
  for (int k = 0; k < waves.times.cols; ++k) {
    ASSERT_TRUE(fit.source_far[k]) << "event " << k;
    EXPECT_EQ(fit.sources(k, 0), 0.0);
    Eigen::RowVectorXd towards(3), travel(3);
    for (int c = 0; c < 3; ++c) {
      towards(c) = fit.source_directions(k, c), travel(c) = waves.directions(k, c);
    }
    // a wave travelling along u came from -u
    EXPECT_LT((towards * alignment.rotation + travel).norm(), 1e-6) << "event " << k;
  }
}

TEST(PointSource, TooFewSensorsOrEventsAreRefusedInOneLine) {
  double speed = 0.0;
  EventSet set = SmallEvents(kSkin, EventNoise{}, 10, &speed);
  Matrix three(3, set.times.cols);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < set.times.cols; ++k) three(i, k) = set.times(i, k);
  PointSourceResult fit = FitPointSources(three, {2, speed, 6.0});
  EXPECT_EQ(fit.status, MappingStatus::kNotEnoughData);
  EXPECT_EQ(fit.message, "the point-source model in 2D needs at least 4 sensors");
  Matrix few(set.times.rows, 3);
  for (int i = 0; i < set.times.rows; ++i)
    for (int k = 0; k < 3; ++k) few(i, k) = set.times(i, k);
  fit = FitPointSources(few, {2, speed, 6.0});
  EXPECT_EQ(fit.status, MappingStatus::kNotEnoughData);
  EXPECT_NE(fit.message.find("needs at least 4 events heard by 4 or more sensors; there are 3"),
            std::string::npos)
      << fit.message;
  EXPECT_EQ(fit.message.find('\n'), std::string::npos);
  EXPECT_THROW(FitPointSources(set.times, {1, speed, 6.0}), std::invalid_argument);
  EXPECT_THROW(FitPointSources(set.times, {2, 0.0, 6.0}), std::invalid_argument);
  EXPECT_THROW(FitPointSources(set.times, {2, std::nan(""), 6.0}), std::invalid_argument);
}

}  // namespace
}  // namespace bodyschema
