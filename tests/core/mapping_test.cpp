// The mapping stage: the dissimilarities against a direct computation from
// the state, the mapper factory, and a snapshot that carries the mapper's
// status.
#include "bodyschema/mapping.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
