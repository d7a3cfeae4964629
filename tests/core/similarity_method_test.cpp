// The similarity method: its streaming correlations against the two-pass
// definition, flat sensors, saved and resumed states, and a layout found.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/estimator.hpp"
#include "support/refused_states.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

EstimatorOptions SimilarityOptions(int smoothing) {
  EstimatorOptions options;
  options.method = EstimatorMethod::kSimilarity;
  options.window = 10;
  options.max_lag = 5;
  options.stride = 3;
  options.smoothing = smoothing;
  return options;
}

// Pearson's r of each pair of the signals averaged over their newest
// `smoothing` samples, two passes over every smoothed sample.
Matrix ReferenceCorrelations(const std::vector<double>& rows, int n, int smoothing) {
  const int samples = static_cast<int>(rows.size()) / n;
  std::vector<std::vector<double>> y(n);
  for (int t = smoothing - 1; t < samples; ++t) {
    for (int c = 0; c < n; ++c) {
      double sum = 0.0;
      for (int k = 0; k < smoothing; ++k) sum += rows[static_cast<size_t>(t - k) * n + c];
      y[c].push_back(sum / smoothing);
    }
  }
  Matrix r(n, n);
  const double count = static_cast<double>(y[0].size());
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double mi = 0.0, mj = 0.0;
      for (size_t t = 0; t < y[i].size(); ++t) mi += y[i][t], mj += y[j][t];
      mi /= count, mj /= count;
      double sij = 0.0, sii = 0.0, sjj = 0.0;
      for (size_t t = 0; t < y[i].size(); ++t) {
        sij += (y[i][t] - mi) * (y[j][t] - mj);
        sii += (y[i][t] - mi) * (y[i][t] - mi);
        sjj += (y[j][t] - mj) * (y[j][t] - mj);
      }
      r(i, j) = sij / std::sqrt(sii * sjj);
    }
  }
  return r;
}

TEST(SimilarityMethod, StreamingCorrelationsMatchTheTwoPassDefinition) {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> noise;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 3 + trial % 5, smoothing = 1 + trial % 7, samples = 200 + 37 * trial;
    std::vector<double> rows(static_cast<size_t>(samples) * n);
    std::vector<double> offset(n), scale(n);
    // offsets up to a million times the signal: the sums must not cancel
    for (int c = 0; c < n; ++c) offset[c] = (c % 2 ? 1e6 : -3.0), scale[c] = 0.5 + c;
    // continuous signals: a sine well above the noise on every sensor (none
    // is event-like or at rest, activation_statistics_test.cpp has those)
    for (int t = 0; t < samples; ++t) {
      const double common = std::sin(0.05 * t);
      for (int c = 0; c < n; ++c) {
        rows[static_cast<size_t>(t) * n + c] =
            offset[c] + scale[c] * (common * (0.7 + (c + 1.0) / n) + 0.5 * noise(rng));
      }
    }
    TdoaEstimator estimator(n, SimilarityOptions(smoothing));
    estimator.AddBlock(rows);
    const Snapshot snapshot = estimator.TakeSnapshot();
    EXPECT_TRUE(snapshot.event_like_sensors.empty()) << trial;
    const Matrix expected = ReferenceCorrelations(rows, n, smoothing);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        EXPECT_NEAR(snapshot.correlation_statistic(i, j), expected(i, j), 1e-8) << trial;
        if (i == j) continue;
        EXPECT_NEAR(snapshot.dissimilarities.values(i, j), std::sqrt(1.0 - expected(i, j)), 1e-7);
        EXPECT_TRUE(snapshot.dissimilarities.is_known(i, j));
      }
    }
  }
}

TEST(SimilarityMethod, AFlatSensorIsUnmeasuredNotZero) {
  const Matrix layout = testing::RandomLayout(6, 2, 3);
  std::vector<double> rows = testing::SweepRecording(layout, 3000, 4);
  for (size_t t = 0; t < 3000; ++t) rows[t * 6 + 2] = 0.25;  // sensor 2 dead
  TdoaEstimator estimator(6, SimilarityOptions(5));
  estimator.AddBlock(rows);
  const Snapshot snapshot = estimator.TakeSnapshot();
  ASSERT_EQ(snapshot.status, MappingStatus::kOk) << snapshot.message;
  EXPECT_EQ(snapshot.unmeasured_sensors, std::vector<int>{2});
  for (int j = 0; j < 6; ++j) EXPECT_FALSE(snapshot.dissimilarities.is_known(2, j));
  for (double v : snapshot.positions.data) EXPECT_TRUE(std::isfinite(v));
}

TEST(SimilarityMethod, AResumedStateGivesTheBitsOfOneRun) {
  const Matrix layout = testing::RandomLayout(7, 2, 8);
  const std::vector<double> rows = testing::SweepRecording(layout, 2000, 9);
  TdoaEstimator whole(7, SimilarityOptions(5));
  whole.AddBlock(rows);
  for (size_t cut : {3u, 700u, 1999u}) {
    TdoaEstimator first(7, SimilarityOptions(5));
    first.AddBlock(std::span<const double>(rows).first(cut * 7));
    TdoaEstimator rest(first.state());
    rest.AddBlock(std::span<const double>(rows).subspan(cut * 7));
    EXPECT_EQ(rest.state().similarity_products, whole.state().similarity_products) << cut;
    EXPECT_EQ(rest.TakeSnapshot().positions.data, whole.TakeSnapshot().positions.data) << cut;
  }
}

TEST(SimilarityMethod, StatesItCannotHaveWrittenAreRefused) {
  TdoaEstimator estimator(5, SimilarityOptions(5));
  estimator.AddBlock(testing::SweepRecording(testing::RandomLayout(5, 2, 1), 300, 2));
  testing::ExpectEachRefused(
      estimator.state(),
      {{"similarity_count", [](EstimatorState& s) { ++s.similarity_count; }},
       // (1, 0): below the diagonal
       {"similarity_products", [](EstimatorState& s) { s.similarity_products[5 * 1 + 0] = 0.5; }},
       // past Cauchy-Schwarz
       {"similarity_products", [](EstimatorState& s) { s.similarity_products[1] = 1e9; }},
       {"similarity_sum", [](EstimatorState& s) { s.similarity_sum.pop_back(); }}});
  EXPECT_NO_THROW(TdoaEstimator{estimator.state()});
}

TEST(SimilarityMethod, FindsASweptLayout) {
  // a smooth field sweeping from every direction: near sensors see alike
  // signals; random positions score about 0.9 here
  const Matrix layout = testing::RandomLayout(12, 2, 31);
  EstimatorOptions options = SimilarityOptions(5);
  TdoaEstimator estimator(12, options);
  estimator.AddBlock(testing::SweepRecording(layout, 20000, 32, 30.0, 2000, 0.1));
  const Snapshot snapshot = estimator.TakeSnapshot();
  ASSERT_EQ(snapshot.status, MappingStatus::kOk) << snapshot.message;
  EXPECT_LT(ProcrustesError(layout, snapshot.positions), 0.2);
}

// A 12 x 12 binary skin stroked by a finger (a disk of radius 1.25 pitches
// sliding in random strokes, lifted between them), a tenth of its taxels
// flickering: each reading flipped with probability 0.01.
std::vector<double> FlickeringSkin(const Matrix& layout, int samples, unsigned seed) {
  const int n = layout.rows;
  std::vector<double> rows(static_cast<size_t>(samples) * n, 0.0);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double x = 0.0, y = 0.0, dx = 0.0, dy = 0.0;
  int left = 0;
  for (int t = 0; t < samples; ++t) {
    if (left-- <= 0) {
      x = u(rng) * 11.0, y = u(rng) * 11.0;
      const double angle = 6.283185307179586 * u(rng);
      dx = 0.3 * std::cos(angle), dy = 0.3 * std::sin(angle);
      left = 20 + static_cast<int>(u(rng) * 40);
    }
    x += dx, y += dy;
    for (int i = 0; i < n; ++i) {
      const bool touched = left > 5 && std::hypot(layout(i, 0) - x, layout(i, 1) - y) < 1.25;
      const bool flips = i % 10 == 3 && u(rng) < 0.01;
      rows[static_cast<size_t>(t) * n + i] = touched != flips ? 1.0 : 0.0;
    }
  }
  return rows;
}

// A flickering taxel is weakly like every other: with each sensor's 8
// nearest linked from either end, it joins far taxels and folds the map;
// the graph chosen from the data (mutual links) leaves it at its place.
TEST(SimilarityMethod, FlickeringTaxelsDoNotFoldASkin) {
  constexpr int kSide = 12, n = kSide * kSide;
  Matrix layout(n, 2);
  for (int i = 0; i < n; ++i) layout(i, 0) = i % kSide, layout(i, 1) = i / kSide;
  const std::vector<double> rows = FlickeringSkin(layout, 8000, 7);
  EstimatorOptions options = SimilarityOptions(5);
  options.window = 60, options.max_lag = 30, options.stride = 20;
  TdoaEstimator chosen(n, options);
  options.neighbours = 8;
  TdoaEstimator fixed(n, options);
  chosen.AddBlock(rows);
  fixed.AddBlock(rows);
  const Snapshot a = chosen.TakeSnapshot(), b = fixed.TakeSnapshot();
  ASSERT_EQ(a.status, MappingStatus::kOk) << a.message;
  ASSERT_TRUE(a.neighbour_graph.has_value());
  EXPECT_TRUE(a.neighbour_graph->mutual);
  // seeds 7-10: chosen 0.040-0.067, fixed 0.23-0.41 (this one: 0.040, 0.31)
  EXPECT_LT(ProcrustesError(layout, a.positions), 0.08);
  EXPECT_GT(ProcrustesError(layout, b.positions), 0.15);
}

TEST(SimilarityMethod, OptionsOutOfRangeAreNamed) {
  EstimatorOptions options = SimilarityOptions(21);  // the buffer holds 20
  ASSERT_TRUE(options.Problem().has_value());
  EXPECT_EQ(options.Problem()->field(), "smoothing");
  options.smoothing = 5;
  options.mapper = MapperKind::kIsomap;
  options.neighbours = 6;
  ASSERT_TRUE(options.ProblemFor(6).has_value());
  EXPECT_EQ(options.ProblemFor(6)->field(), "neighbours");
  EXPECT_FALSE(options.ProblemFor(7).has_value());
  EXPECT_THROW(TdoaEstimator(6, options), OptionError);
}

}  // namespace
}  // namespace bodyschema
