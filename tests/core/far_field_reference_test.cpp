// The fast far-field fit against the slow, obviously right one
// (plane_wave_reference.hpp) on random small arrays. A ...Long suite (label
// long): the dense reference is slow under the sanitizers. BODYSCHEMA_REFERENCE_ARRAYS
// sets the number of arrays (16 by default) and prints the counts.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "bodyschema/far_field.hpp"
#include "support/arrival_events.hpp"
#include "support/plane_wave_reference.hpp"

namespace bodyschema {
namespace {

using testing::EventNoise;  // the fit's inputs
using testing::EventSet;
using testing::GeometryCase;  // and the geometries all far-field tests draw from
using testing::kGeometries;

// The truth as the slow fit's start: q = p / c, the true directions, and
// each event's time as its median residual.
testing::PlaneWaveParameters TrueParameters(const EventSet& set, double speed) {
  testing::PlaneWaveParameters truth;
  const Matrix& layout = set.layout;
  truth.q.resize(layout.rows, layout.cols);
  truth.v.resize(set.directions.rows, set.directions.cols);
  for (int i = 0; i < layout.rows; ++i) {
    for (int c = 0; c < layout.cols; ++c) truth.q(i, c) = layout(i, c) / speed;
  }
  for (int k = 0; k < set.directions.rows; ++k) {
    for (int c = 0; c < layout.cols; ++c) truth.v(k, c) = set.directions(k, c);
  }
  truth.o = Eigen::VectorXd::Zero(set.times.cols);
  for (int k = 0; k < set.times.cols; ++k) {
    std::vector<double> offsets;
    for (int i = 0; i < set.times.rows; ++i) {
      if (!std::isnan(set.times(i, k))) {
        offsets.push_back(set.times(i, k) - truth.q.row(i).dot(truth.v.row(k)));
      }
    }
    std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
    truth.o(k) = offsets.empty() ? 0.0 : offsets[offsets.size() / 2];
  }
  return truth;
}

// The fast fit and the slow one from the truth, over the cells the fast fit
// used (its events and sensors; wild cells it rejected are weighed by
// Huber's loss in the slow one), and the slow one started from the fast
// fit's solution.
struct FitAgainstReference {
  bool fitted = false;
  double apart = 0.0;           // rigid RMS distance of the two, in noise floors
  double fast_cost = 0.0;       // Huber's cost at the fast fit's solution
  double reference_cost = 0.0;  // at the slow fit's optimum from the truth
  double polished_cost = 0.0;   // the slow fit's, started from the fast solution
};

FitAgainstReference CompareWithReference(const EventSet& set, int dim, double sigma,
                                         double huber_delta) {
  constexpr double kSpeed = 343.0;
  FarFieldOptions options;
  options.dim = dim;
  options.speed = kSpeed;
  const FarFieldResult fit = FitFarField(set.times, options);
  if (fit.status != MappingStatus::kOk || !fit.unmeasured_sensors.empty()) return {};
  Matrix used_times = set.times;  // the events the fit used
  for (int k = 0; k < set.times.cols; ++k) {
    for (int i = 0; i < set.times.rows && !fit.event_used[k]; ++i) {
      used_times(i, k) = std::numeric_limits<double>::quiet_NaN();
    }
  }
  const testing::PlaneWaveParameters reference =
      testing::ReferencePlaneWaveFit(used_times, TrueParameters(set, kSpeed), huber_delta);
  testing::PlaneWaveParameters fast = reference;
  for (int i = 0; i < set.layout.rows; ++i) {
    for (int c = 0; c < dim; ++c) fast.q(i, c) = fit.positions(i, c) / kSpeed;
  }
  for (int k = 0; k < set.times.cols; ++k) {  // the directions fitted, each event's best time
    for (int c = 0; c < dim; ++c) fast.v(k, c) = fit.event_used[k] ? fit.directions(k, c) : 1.0;
    std::vector<double> offsets;
    for (int i = 0; i < set.times.rows; ++i) {
      if (!std::isnan(used_times(i, k))) {
        offsets.push_back(used_times(i, k) - fast.q.row(i).dot(fast.v.row(k).normalized()));
      }
    }
    std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
    fast.o(k) = offsets.empty() ? 0.0 : offsets[offsets.size() / 2];
  }
  fast.o = testing::ReferencePlaneWaveFit(used_times, fast, huber_delta, /*offsets_only=*/true).o;
  Matrix reference_positions(set.layout.rows, dim);
  for (int i = 0; i < set.layout.rows; ++i) {
    for (int c = 0; c < dim; ++c) reference_positions(i, c) = kSpeed * reference.q(i, c);
  }
  FitAgainstReference result;
  result.fitted = true;
  result.apart = testing::RigidRmsError(reference_positions, fit.positions) /
                 testing::PlaneWaveNoiseFloor(set, sigma, kSpeed);
  result.fast_cost = testing::HuberCost(used_times, fast, huber_delta);
  result.reference_cost = testing::HuberCost(used_times, reference, huber_delta);
  result.polished_cost = testing::HuberCost(
      used_times, testing::ReferencePlaneWaveFit(used_times, fast, huber_delta), huber_delta);
  return result;
}

// Random small arrays: 8-10 sensors, 30-40 events, a geometry of kGeometries.
struct SmallArray {
  GeometryCase geometry;
  EventSet set;
};

SmallArray RandomSmallArray(std::mt19937_64& rng, const EventNoise& noise, unsigned seed) {
  std::uniform_int_distribution<int> sensors(8, 10), events(30, 40), geometry(0, 3);
  const GeometryCase g = kGeometries[geometry(rng)];
  const Matrix layout = testing::BallLayout(sensors(rng), g.dim, 0.15, rng);
  return {g, testing::FarFieldEvents(layout, events(rng), 343.0, noise, seed, g.spread)};
}

// The number of random arrays each comparison runs: 16, or the environment
// variable BODYSCHEMA_REFERENCE_ARRAYS for a long check, which prints its counts.
bool LongCheck() { return std::getenv("BODYSCHEMA_REFERENCE_ARRAYS") != nullptr; }
int ReferenceArrays() {
  return LongCheck() ? std::max(1, std::atoi(std::getenv("BODYSCHEMA_REFERENCE_ARRAYS"))) : 16;
}

// Without wild cells both are least squares over the same cells: the fast
// fit (factorisation, upgrade, refinement with the events eliminated) must
// be an optimum of the slow fit's cost (the slow fit started there gains
// nothing), as good as the one the slow fit reaches from the truth, and the
// same positions where the two optima are one.
TEST(FarFieldReferenceLong, OnCleanCellsTheFastFitIsAnOptimumAsGoodAsTheSlowReferences) {
  std::mt19937_64 rng(2024);
  std::uniform_int_distribution<int> gaps(0, 2);
  int fitted = 0, optimal = 0, same_optimum = 0, refused_elsewhere = 0;
  const int arrays = ReferenceArrays();
  for (int trial = 0; trial < arrays; ++trial) {
    const EventNoise noise{20e-6, 0.15 * gaps(rng), 0.0, 0.0};
    const SmallArray array = RandomSmallArray(rng, noise, static_cast<unsigned>(trial));
    const FitAgainstReference result =
        CompareWithReference(array.set, array.geometry.dim, 20e-6, 1e300);
    if (!result.fitted) {
      // a band of directions near the horizon may leave the heights open
      refused_elsewhere += array.geometry.spread != testing::DirectionSpread::kHorizonBand;
      continue;
    }
    ++fitted;
    const bool stationary = result.polished_cost >= result.fast_cost * (1 - 1e-9);
    const bool as_good = result.fast_cost <= result.reference_cost * (1 + 1e-6);
    optimal += stationary && as_good;
    if (stationary && as_good && result.fast_cost >= result.reference_cost * (1 - 1e-6)) {
      ++same_optimum;  // one optimum: one geometry
      EXPECT_LE(result.apart, 1e-3) << "trial " << trial << " " << array.geometry.name;
    }
  }
  // measured on 400 arrays: see docs/results.md (the others: a clean cell
  // rejected, or a worse local optimum)
  EXPECT_GE(optimal, fitted * 9 / 10) << optimal << " of " << fitted;
  EXPECT_GE(fitted, arrays * 3 / 4);
  EXPECT_GE(same_optimum, fitted / 2);
  EXPECT_LE(refused_elsewhere, arrays / 50);  // measured: 4 of 400, 3D with 30% missing
  if (LongCheck()) {
    printf(
        "clean: %d arrays, %d fitted, %d optimal, %d the same optimum, %d refused not in a band\n",
        arrays, fitted, optimal, same_optimum, refused_elsewhere);
  }
}

// With wild cells the fast fit rejects them and the slow one weighs them by
// Huber's loss at 3 sigma: two robust estimates of one geometry, which must
// agree to within the noise.
TEST(FarFieldReferenceLong, WithWildCellsTheFastFitAgreesWithTheRobustReference) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> scale(0, 1);
  const int arrays = ReferenceArrays();
  int compared = 0, agreed = 0, not_compared = 0;
  for (int trial = 0; trial < arrays; ++trial) {
    const EventNoise noise{20e-6, 0.15, 0.02, scale(rng) ? 5e-3 : 3e-4};
    SmallArray array = RandomSmallArray(rng, noise, static_cast<unsigned>(trial));
    if (array.geometry.spread == testing::DirectionSpread::kHorizonBand) continue;
    const FitAgainstReference result =
        CompareWithReference(array.set, array.geometry.dim, 20e-6, 3 * 20e-6);
    ++compared;
    not_compared += !result.fitted;  // refused, or a sensor left unplaced
    agreed += result.fitted && result.apart <= 1.5;
  }
  EXPECT_LE(not_compared, compared / 50 + 1);  // measured: 2 of 297
  if (LongCheck()) printf("wild: %d of %d agree\n", agreed, compared);
  // measured: 380 of 400 within 1.5 floors (of the others, a sensor in few
  // events that Huber's fit moves far off, or the fast fit's worse optimum)
  EXPECT_GE(agreed, compared * 9 / 10) << agreed << " of " << compared << " arrays agree";
}

}  // namespace
}  // namespace bodyschema
