// The mapping stage: the dissimilarities against a direct computation from
// the state, the mapper factory, and a snapshot that carries the mapper's
// status.
#include "bodyschema/mapping.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bodyschema/estimator.hpp"
#include "bodyschema/mds.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

TEST(Mapper, NamesRoundTripAndTheFactoryBuildsEachKind) {
  for (MapperKind kind : {MapperKind::kClassicalMds, MapperKind::kLandmarkMds,
                          MapperKind::kWeightedSmacof, MapperKind::kIsomap}) {
    MapperKind parsed{};
    ASSERT_TRUE(ParseMapperKind(MapperKindName(kind), &parsed));
    EXPECT_EQ(parsed, kind);
    EXPECT_EQ(CreateMapper(kind)->kind(), kind);
  }
  MapperKind unused{};
  EXPECT_FALSE(ParseMapperKind("smacof-of-the-future", &unused));
}

// D_ij = (F_ij / c_ij + F_ji / c_ji) / 2 over the measured ordered pairs,
// c = 1 - (1 - lambda)^count, computed here with std::pow.
// Kruskal's stress-1 by hand: 0 for an exact map, and for three points
// where one pair wants 6 and the map gives 5: sqrt(1 / (9 + 16 + 36)).
TEST(MapStress, ZeroForAnExactMapAndTheDefinitionOtherwise) {
  Dissimilarities d;
  d.num_sensors = 3;
  d.values = Matrix(3, 3);
  d.values(0, 1) = d.values(1, 0) = 3.0;
  d.values(0, 2) = d.values(2, 0) = 4.0;
  d.values(1, 2) = d.values(2, 1) = 5.0;
  d.known.assign(9, 1);
  Matrix exact(3, 2);  // a right angle at sensor 0
  exact(1, 0) = 3.0;
  exact(2, 1) = 4.0;
  EXPECT_NEAR(MapStress(d, exact), 0.0, 1e-15);
  d.values(1, 2) = d.values(2, 1) = 6.0;  // the map's distance stays 5
  EXPECT_NEAR(MapStress(d, exact), std::sqrt(1.0 / (9.0 + 16.0 + 36.0)), 1e-15);
  d.known[1 * 3 + 2] = d.known[2 * 3 + 1] = 0;  // an unknown pair counts nothing
  EXPECT_NEAR(MapStress(d, exact), 0.0, 1e-15);
  EXPECT_THROW(MapStress(d, Matrix(2, 2)), std::invalid_argument);
}

// ... and on random maps with unknown pairs.
TEST(MapStress, MatchesItsDefinitionOnARandomMap) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.1, 2.0);
  const int n = 7;
  Dissimilarities d;
  d.num_sensors = n;
  d.values = Matrix(n, n);
  d.known.assign(n * n, 0);
  d.weights.assign(n * n, 1.0);
  Matrix x(n, 2);
  for (double& v : x.data) v = u(rng);
  double misfit = 0.0, total = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if ((i + j) % 4 == 0) continue;  // some pairs unknown
      d.values(i, j) = d.values(j, i) = u(rng);
      d.known[i * n + j] = d.known[j * n + i] = 1;
      const double distance = std::hypot(x(i, 0) - x(j, 0), x(i, 1) - x(j, 1));
      misfit += std::pow(distance - d.values(i, j), 2);
      total += std::pow(d.values(i, j), 2);
    }
  }
  EXPECT_NEAR(MapStress(d, x), std::sqrt(misfit / total), 1e-14);
}

TEST(TdoaEstimator, DissimilaritiesAreTheBiasCorrectedSymmetrisedAverages) {
  const Matrix layout = testing::RandomLayout(6, 2, 31);
  std::vector<double> rows = testing::SweepRecording(layout, 2500, 6);
  // sensor 4 dead for the first half: its pairs have fewer measurements
  for (size_t t = 0; t < 1250; ++t) rows[t * 6 + 4] = 0.25;
  EstimatorOptions options = EstimatorOptions::Khepera();
  options.rate = 0.02;
  TdoaEstimator estimator(6, options);
  estimator.AddBlock(rows);
  const EstimatorState& s = estimator.state();
  const Dissimilarities d = estimator.CurrentDissimilarities();
  ASSERT_EQ(d.num_sensors, 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(d.values(i, i), 0.0);
    EXPECT_FALSE(d.is_known(i, i));
    for (int j = 0; j < 6; ++j) {
      if (i == j) continue;
      double sum = 0.0;
      int terms = 0;
      for (auto [a, b] : {std::pair{i, j}, std::pair{j, i}}) {
        const int64_t count = s.valid_count[a * 6 + b];
        if (count == 0) continue;
        sum += s.tdoa_average[a * 6 + b] / (1.0 - std::pow(1.0 - options.rate, count));
        ++terms;
      }
      ASSERT_EQ(d.is_known(i, j), terms > 0);
      if (terms == 0) continue;
      EXPECT_NEAR(d.values(i, j), sum / terms, 1e-12 * (1.0 + sum));
      EXPECT_EQ(d.values(i, j), d.values(j, i));
      EXPECT_EQ(d.weights[i * 6 + j], s.valid_count[i * 6 + j] + s.valid_count[j * 6 + i]);
    }
  }
  EXPECT_LT(d.weights[0 * 6 + 4], d.weights[0 * 6 + 1]);  // the late sensor has less evidence
}

TEST(TdoaEstimator, SnapshotIsTheMapperOnTheDissimilarities) {
  const Matrix layout = testing::RandomLayout(7, 2, 32);
  TdoaEstimator estimator(7, EstimatorOptions::Khepera());
  estimator.AddBlock(testing::SweepRecording(layout, 3000, 7));
  const Snapshot snapshot = estimator.TakeSnapshot();
  EXPECT_EQ(snapshot.status, MappingStatus::kOk);
  EXPECT_TRUE(snapshot.message.empty());
  const MappingResult direct =
      CreateMapper(MapperKind::kClassicalMds)->Map(estimator.CurrentDissimilarities(), 2);
  EXPECT_EQ(snapshot.positions, direct.positions);
  EXPECT_EQ(snapshot.unmeasured_sensors, direct.unmeasured_sensors);
  EXPECT_EQ(snapshot.dissimilarities.values, estimator.CurrentDissimilarities().values);
}

}  // namespace
}  // namespace bodyschema
