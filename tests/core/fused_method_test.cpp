// The fused method: both statistics kept, saved and resumed states, states
// it cannot have written refused, its options, and a layout found.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/estimator.hpp"
#include "support/refused_states.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

EstimatorOptions FusedOptions() {
  EstimatorOptions options;
  options.method = EstimatorMethod::kFused;
  options.window = 20;
  options.max_lag = 10;
  options.stride = 5;
  return options;
}

TEST(FusedMethod, KeepsTheRobustLagsAndTheSimilaritySums) {
  const Matrix layout = testing::RandomLayout(6, 2, 3);
  const std::vector<double> rows = testing::SweepRecording(layout, 3000, 4);
  EstimatorOptions robust = FusedOptions(), similarity = FusedOptions();
  robust.method = EstimatorMethod::kRobust;
  similarity.method = EstimatorMethod::kSimilarity;
  similarity.smoothing = DefaultSmoothing(EstimatorMethod::kFused);
  TdoaEstimator fused(6, FusedOptions()), lags(6, robust), sums(6, similarity);
  fused.AddBlock(rows);
  lags.AddBlock(rows);
  sums.AddBlock(rows);
  EXPECT_EQ(fused.state().lag_location, lags.state().lag_location);
  EXPECT_EQ(fused.state().valid_count, lags.state().valid_count);
  EXPECT_EQ(fused.state().similarity_products, sums.state().similarity_products);
  // what a TDOA matrix shows: the lag cue
  const Snapshot snapshot = fused.TakeSnapshot();
  EXPECT_EQ(snapshot.dissimilarities.values.data, lags.TakeSnapshot().dissimilarities.values.data);
  EXPECT_EQ(fused.options().mapper, MapperKind::kNonmetricSmacof);
}

// Unset (0), each method smooths its signals over its own number of samples:
// the fused method 3, the similarity map 5, and both judge a taxel's activity
// over 5; a smoothing given is kept, and is the activity's window unless that
// is given too.
TEST(FusedMethod, SmoothsOverItsOwnSamplesUnlessAsked) {
  EstimatorOptions similarity = FusedOptions(), asked = FusedOptions();
  similarity.method = EstimatorMethod::kSimilarity;
  EXPECT_EQ(FusedOptions().smoothing, 0);
  EXPECT_EQ(TdoaEstimator(6, FusedOptions()).options().smoothing, 3);
  EXPECT_EQ(TdoaEstimator(6, FusedOptions()).options().activity_window, 0);  // from the data
  EXPECT_EQ(TdoaEstimator(6, similarity).options().smoothing, 5);
  EXPECT_EQ(TdoaEstimator(6, similarity).options().activity_window, 0);
  asked.smoothing = 4;
  EXPECT_EQ(TdoaEstimator(6, asked).options().smoothing, 4);
  EXPECT_EQ(TdoaEstimator(6, asked).options().activity_window, 4);
  asked.activity_window = 2;
  EXPECT_EQ(TdoaEstimator(6, asked).options().smoothing, 4);
  EXPECT_EQ(TdoaEstimator(6, asked).options().activity_window, 2);
  EstimatorChoices choices;
  choices.method = EstimatorMethod::kFused;
  EXPECT_EQ(TdoaEstimator(6, ResolveEstimatorOptions(choices)).options().smoothing, 3);
  EXPECT_EQ(TdoaEstimator(6, ResolveEstimatorOptions(choices)).options().activity_window, 0);
  choices.smoothing = 4;
  EXPECT_EQ(TdoaEstimator(6, ResolveEstimatorOptions(choices)).options().activity_window, 4);
  asked.activity_window = asked.buffer_length() + 1;
  ASSERT_TRUE(asked.Problem().has_value());
  EXPECT_EQ(asked.Problem()->field(), "activity_window");
  asked.activity_window = 0;
  asked.smoothing = -1;
  ASSERT_TRUE(asked.Problem().has_value());
  EXPECT_EQ(asked.Problem()->field(), "smoothing");
}

TEST(FusedMethod, AResumedStateGivesTheBitsOfOneRun) {
  const Matrix layout = testing::RandomLayout(7, 2, 8);
  const std::vector<double> rows = testing::SweepRecording(layout, 2500, 9);
  TdoaEstimator whole(7, FusedOptions());
  whole.AddBlock(rows);
  for (size_t cut : {3u, 900u, 2499u}) {
    TdoaEstimator first(7, FusedOptions());
    first.AddBlock(std::span<const double>(rows).first(cut * 7));
    TdoaEstimator rest(first.state());
    rest.AddBlock(std::span<const double>(rows).subspan(cut * 7));
    EXPECT_EQ(rest.TakeSnapshot().positions.data, whole.TakeSnapshot().positions.data) << cut;
  }
}

TEST(FusedMethod, StatesItCannotHaveWrittenAreRefused) {
  TdoaEstimator estimator(5, FusedOptions());
  estimator.AddBlock(testing::SweepRecording(testing::RandomLayout(5, 2, 1), 600, 2));
  testing::ExpectEachRefused(
      estimator.state(),
      {{"similarity_count", [](EstimatorState& s) { ++s.similarity_count; }},
       {"lag_location", [](EstimatorState& s) { s.lag_location[1] = -1.0; }},
       {"similarity_products", [](EstimatorState& s) { s.similarity_products.pop_back(); }}});
  EXPECT_NO_THROW(TdoaEstimator{estimator.state()});
}

TEST(FusedMethod, FindsASweptLayoutAtLeastAsWellAsEitherCue) {
  const Matrix layout = testing::RandomLayout(12, 2, 31);
  const std::vector<double> rows = testing::SweepRecording(layout, 12000, 32, 30.0, 2000, 0.1);
  double errors[3];
  const EstimatorMethod methods[] = {EstimatorMethod::kFused, EstimatorMethod::kRobust,
                                     EstimatorMethod::kSimilarity};
  for (int k = 0; k < 3; ++k) {
    EstimatorOptions options = FusedOptions();
    options.window = 60;
    options.max_lag = 40;
    options.stride = 20;  // a quick test under the sanitizers too
    options.method = methods[k];
    TdoaEstimator estimator(12, options);
    estimator.AddBlock(rows);
    const Snapshot snapshot = estimator.TakeSnapshot();
    ASSERT_EQ(snapshot.status, MappingStatus::kOk) << snapshot.message;
    errors[k] = ProcrustesError(layout, snapshot.positions);
  }
  EXPECT_LT(errors[0], 0.1);
  EXPECT_LE(errors[0], 1.1 * std::min(errors[1], errors[2]))
      << "robust " << errors[1] << ", similarity " << errors[2];
}

// Binary taxels of a grid under a disk that slides in straight
// strokes (lifted between them), and three sensors that see a sweep all the
// time: the lags know the three, the similarity every taxel.
std::vector<double> TaxelsAndThreeLights(const Matrix& layout, int samples, unsigned seed) {
  const int n = layout.rows;
  std::vector<double> rows = testing::SweepRecording(layout, samples, seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double x = 0.0, y = 0.0, dx = 0.0, dy = 0.0;
  int left = 0;
  for (int t = 0; t < samples; ++t) {
    if (left-- <= 0) {  // a new stroke after a lift
      x = u(rng) * 2.0 - 1.0, y = u(rng) * 2.0 - 1.0;
      const double angle = 6.283185307179586 * u(rng);
      dx = 0.01 * std::cos(angle), dy = 0.01 * std::sin(angle);
      left = 60 + static_cast<int>(u(rng) * 120);
    }
    x += dx, y += dy;
    const bool down = left > 10;
    for (int i = 3; i < n; ++i) {
      const double d = std::hypot(layout(i, 0) - x, layout(i, 1) - y);
      rows[static_cast<size_t>(t) * n + i] = down && d < 0.25 ? 1.0 : 0.0;
    }
  }
  return rows;
}

TEST(FusedMethod, AFewLagPairsAmongManyTaxelsDoNotStartTheFit) {
  constexpr int kSide = 10, n = 3 + kSide * kSide;
  Matrix layout(n, 2);
  for (int i = 0; i < n; ++i) {
    layout(i, 0) = i < 3 ? 0.3 * i - 0.3 : -1.0 + 0.2 * ((i - 3) % kSide);
    layout(i, 1) = i < 3 ? 0.0 : -1.0 + 0.2 * ((i - 3) / kSide);
  }
  const std::vector<double> rows = TaxelsAndThreeLights(layout, 10000, 5);
  EstimatorOptions fused = FusedOptions(), similarity = FusedOptions();
  fused.stride = 25;  // fewer lag searches of 103 sensors: quicker under the sanitizers
  similarity.method = EstimatorMethod::kSimilarity;
  TdoaEstimator a(n, fused), b(n, similarity);
  a.AddBlock(rows);
  b.AddBlock(rows);
  const Snapshot lags = a.TakeSnapshot(), sums = b.TakeSnapshot();
  ASSERT_EQ(lags.status, MappingStatus::kOk) << lags.message;
  ASSERT_EQ(sums.status, MappingStatus::kOk) << sums.message;
  int lag_sensors = 0;
  for (int i = 0; i < n; ++i) {
    bool any = false;
    for (int j = 0; j < n; ++j) any = any || (i != j && lags.dissimilarities.is_known(i, j));
    lag_sensors += any ? 1 : 0;
  }
  EXPECT_LT(lag_sensors, 20);  // the case: the lags know few sensors
  const double fused_error = ProcrustesError(layout, lags.positions);
  EXPECT_LT(fused_error, 0.4);  // random positions: about 0.9
  // against the similarity on the taxels: where the three lights sit on the
  // skin is in neither cue (no light moves with a taxel: their r is about 0,
  // and a taxel's windows are flat to the lags), so their share of the whole
  // error is arbitrary (whole: fused 0.19, similarity 0.16; taxels: 0.074, 0.086)
  auto taxels = [&](const Matrix& positions) {
    Matrix part(n - 3, 2);
    for (int i = 3; i < n; ++i) part(i - 3, 0) = positions(i, 0), part(i - 3, 1) = positions(i, 1);
    return part;
  };
  EXPECT_LT(ProcrustesError(taxels(layout), taxels(lags.positions)),
            1.1 * ProcrustesError(taxels(layout), taxels(sums.positions)) + 0.01);
}

TEST(FusedMethod, OptionsOutOfRangeAreNamed) {
  EstimatorOptions options = FusedOptions();
  options.mapper = MapperKind::kIsomap;
  ASSERT_TRUE(options.Problem().has_value());
  EXPECT_EQ(options.Problem()->field(), "mapper");
  options.mapper = MapperKind::kNonmetricSmacof;
  EXPECT_FALSE(options.Problem().has_value());
  options.smoothing = 3;
  options.follow_changes = false;
  EXPECT_FALSE(options.Problem().has_value());
  options.ego_turn = true;
  ASSERT_TRUE(options.Problem().has_value());
  EXPECT_EQ(options.Problem()->field(), "ego_turn");
  EXPECT_EQ(
      FusedOptions().RecordingLengthProblem(119).value_or(""),
      "119 samples, but the fused method's 3 x window 20 + 6 x max-lag 10 needs at least 120");
}

}  // namespace
}  // namespace bodyschema
