// The streaming estimator: option checks, update schedule, eq. (7), flat
// channels, state round trip.
#include "bodyschema/estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "bodyschema/error_measures.hpp"
#include "support/refused_states.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

TEST(EstimatorOptions, PresetsAreTableOne) {
  const EstimatorOptions k = EstimatorOptions::Khepera();
  EXPECT_EQ(k.window, 60);
  EXPECT_EQ(k.max_lag, 90);
  EXPECT_EQ(k.stride, 10);
  EXPECT_EQ(k.rate, 0.001);
  EXPECT_EQ(k.dim, 2);
  const EstimatorOptions q = EstimatorOptions::Quadruped();
  EXPECT_EQ(q.window, 80);
  EXPECT_EQ(q.max_lag, 200);
  EXPECT_EQ(q.stride, 10);
  EXPECT_EQ(q.rate, 0.001);
  EXPECT_EQ(q.dim, 3);
  EXPECT_EQ(q.buffer_length(), 480);
}

TEST(EstimatorOptions, EachConstraintIsNamed) {
  struct Case {
    void (*mutate)(EstimatorOptions&);
    int sensors;
    const char* field;
    const char* text;
  };
  const Case cases[] = {
      {[](EstimatorOptions& o) { o.window = 1; }, 8, "window", "window 1 must be >= 2"},
      {[](EstimatorOptions& o) { o.max_lag = -1; }, 8, "max_lag", "max_lag -1 must be >= 0"},
      {[](EstimatorOptions& o) { o.stride = 0; }, 8, "stride", "stride 0 must be >= 1"},
      {[](EstimatorOptions& o) { o.rate = 0.0; }, 8, "rate", "0 < rate <= 1"},
      {[](EstimatorOptions& o) { o.rate = 1.5; }, 8, "rate", "rate 1.5"},
      {[](EstimatorOptions& o) { o.rate = std::nan(""); }, 8, "rate", "0 < rate <= 1"},
      {[](EstimatorOptions& o) { o.dim = 4; }, 8, "dim", "dim 4 must be 1, 2 or 3"},
      {[](EstimatorOptions& o) { o.dim = 0; }, 8, "dim", "dim 0"},
      {[](EstimatorOptions& o) { o.dim = 3; }, 3, "num_sensors", "need at least 4"},
      {[](EstimatorOptions& o) { o.max_lag = 40000000; }, 8, "max_lag", "at most 67108864"},
      {[](EstimatorOptions& o) { o.window = 70000000; }, 8, "window", "at most 67108864"},
      {[](EstimatorOptions& o) { o.threads = 0; }, 8, "threads", "threads 0 must be 1..1024"},
  };
  for (const Case& c : cases) {
    EstimatorOptions options;
    c.mutate(options);
    // the options alone, then against the sensor count: one of them fails
    std::optional<OptionError> error = options.Problem();
    if (!error) error = options.ProblemFor(c.sensors);
    ASSERT_TRUE(error.has_value()) << c.text;
    EXPECT_EQ(error->field(), c.field);
    EXPECT_NE(std::string(error->what()).find(c.text), std::string::npos) << error->what();
    // the sensor count is no concern of Problem()
    EXPECT_EQ(options.Problem().has_value(), std::string(c.field) != "num_sensors") << c.text;
    try {
      TdoaEstimator estimator(c.sensors, options);
      ADD_FAILURE() << "no error for " << c.text;
    } catch (const OptionError& e) {
      EXPECT_EQ(e.field(), c.field);
    }
  }
  EXPECT_FALSE(EstimatorOptions{}.Problem().has_value());
  EXPECT_FALSE(EstimatorOptions{}.ProblemFor(3).has_value());
  EstimatorOptions edge;
  edge.window = 2;
  edge.max_lag = 0;
  edge.rate = 1.0;
  edge.dim = 1;
  EXPECT_FALSE(edge.Problem().has_value());
  EXPECT_FALSE(edge.ProblemFor(2).has_value());
}

TEST(TdoaEstimator, UpdatesWhenBufferFullThenEveryStride) {
  EstimatorOptions options;
  options.window = 5;
  options.max_lag = 3;
  options.stride = 4;
  TdoaEstimator estimator(3, options);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> gauss;
  std::vector<int> update_at;
  for (int t = 1; t <= 40; ++t) {
    const double row[3] = {gauss(rng), gauss(rng), gauss(rng)};
    if (estimator.AddSample(row)) update_at.push_back(t);
  }
  // L = 11: updates after samples 11, 15, 19, ...
  EXPECT_EQ(update_at, (std::vector<int>{11, 15, 19, 23, 27, 31, 35, 39}));
  EXPECT_EQ(estimator.updates(), 8);
  EXPECT_EQ(estimator.samples_seen(), 40);
}

// A recording whose every update sees the same TDOAs: channel c is a
// white-noise stream delayed by delays[c] samples.
std::vector<double> DelayedStream(const std::vector<int>& delays, int num_samples, unsigned seed) {
  const int n = static_cast<int>(delays.size()), pad = 64;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss;
  std::vector<double> base(num_samples + 2 * pad);
  for (double& v : base) v = gauss(rng);
  std::vector<double> rows(static_cast<size_t>(num_samples) * n);
  for (int t = 0; t < num_samples; ++t) {
    for (int c = 0; c < n; ++c) rows[static_cast<size_t>(t) * n + c] = base[pad + t - delays[c]];
  }
  return rows;
}

TEST(TdoaEstimator, AverageOfAConstantIsThatConstant) {
  EstimatorOptions options;
  options.window = 40;
  options.max_lag = 20;
  options.stride = 5;
  options.rate = 0.05;
  const std::vector<int> delays = {0, 3, -7, 12};
  TdoaEstimator estimator(4, options);
  estimator.AddBlock(DelayedStream(delays, 2000, 9));
  const Snapshot snapshot = estimator.TakeSnapshot();
  const int64_t k = estimator.updates();
  ASSERT_GT(k, 300);
  const double weight = 1.0 - std::pow(1.0 - options.rate, static_cast<double>(k));
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (i == j) continue;
      const double dt = std::abs(delays[i] - delays[j]);
      EXPECT_EQ(snapshot.valid_count[i * 4 + j], k);
      // eq. (7) from zero: the constant times the accumulated weight
      EXPECT_NEAR(snapshot.lag_statistic(i, j), dt * weight, 1e-9);
      // bias-corrected and symmetrised: exactly the constant
      EXPECT_NEAR(snapshot.dissimilarities.values(i, j), dt, 1e-9);
      EXPECT_NEAR(snapshot.correlation_statistic(i, j), weight, 1e-9);
    }
  }
  EXPECT_EQ(estimator.last_lag_search().tdoa[0 * 4 + 1], -3);
}

TEST(TdoaEstimator, RecoversSweptLayout) {
  const Matrix layout = testing::RandomLayout(10, 2, 4);
  TdoaEstimator estimator(10, EstimatorOptions::Khepera());
  estimator.AddBlock(testing::SweepRecording(layout, 20000, 21));
  const Matrix positions = estimator.Positions();
  ASSERT_EQ(positions.rows, 10);
  ASSERT_EQ(positions.cols, 2);
  EXPECT_LT(ProcrustesError(layout, positions), 0.05);
}

TEST(TdoaEstimator, RecoversARingWithBothErrorsSmall) {
  // eight sensors on a circle, as on the Khepera: sensor 1 is far from the
  // centroid, so eq. (8) is well conditioned
  Matrix ring(8, 2);
  for (int i = 0; i < 8; ++i) {
    ring(i, 0) = std::cos(0.8 * i + 0.1 * i * i);
    ring(i, 1) = std::sin(0.8 * i + 0.1 * i * i);
  }
  TdoaEstimator estimator(8, EstimatorOptions::Khepera());
  estimator.AddBlock(testing::SweepRecording(ring, 20000, 8));
  const Matrix positions = estimator.Positions();
  EXPECT_LT(ProcrustesError(ring, positions), 0.05);
  EXPECT_LT(RelativeError(ring, positions), 0.1);
}

TEST(TdoaEstimator, DeadChannelIsLeftOutWithoutNan) {
  const Matrix layout = testing::RandomLayout(6, 2, 8);
  std::vector<double> rows = testing::SweepRecording(layout, 3000, 3);
  for (size_t t = 0; t < rows.size() / 6; ++t) rows[t * 6 + 2] = 0.5;  // sensor 2 dead
  TdoaEstimator estimator(6, EstimatorOptions::Khepera());
  estimator.AddBlock(rows);
  const Snapshot snapshot = estimator.TakeSnapshot();
  EXPECT_EQ(snapshot.unmeasured_sensors, std::vector<int>{2});
  for (double v : snapshot.positions.data) EXPECT_TRUE(std::isfinite(v));
  for (double v : snapshot.dissimilarities.values.data) EXPECT_TRUE(std::isfinite(v));
  EXPECT_EQ(snapshot.positions(2, 0), 0.0);
  EXPECT_EQ(snapshot.positions(2, 1), 0.0);
  for (int j = 0; j < 6; ++j) EXPECT_EQ(snapshot.valid_count[2 * 6 + j], 0);
  const SchemaErrors errors = EvaluateSchema(layout, snapshot.positions, {2});
  EXPECT_TRUE(errors.valid);
  EXPECT_EQ(errors.sensors_used, 5);
}

TEST(TdoaEstimator, NoSampleYetGivesCollapsedFinitePositions) {
  TdoaEstimator estimator(4, EstimatorOptions::Khepera());
  const Snapshot snapshot = estimator.TakeSnapshot();
  EXPECT_EQ(snapshot.updates, 0);
  EXPECT_EQ(snapshot.unmeasured_sensors.size(), 4u);
  EXPECT_EQ(snapshot.status, MappingStatus::kNotEnoughData);
  EXPECT_FALSE(snapshot.message.empty());
  for (double v : snapshot.positions.data) EXPECT_EQ(v, 0.0);
}

TEST(TdoaEstimator, StateRoundTripResumesExactly) {
  const Matrix layout = testing::RandomLayout(5, 2, 12);
  const std::vector<double> rows = testing::SweepRecording(layout, 1500, 5);
  const size_t half = 737 * 5;
  TdoaEstimator whole(5, EstimatorOptions::Khepera());
  whole.AddBlock(rows);
  TdoaEstimator first(5, EstimatorOptions::Khepera());
  first.AddBlock(std::span(rows).first(half));
  const EstimatorState saved = first.state();  // plain data: a copy
  TdoaEstimator resumed(saved);
  resumed.AddBlock(std::span(rows).subspan(half));
  EXPECT_EQ(resumed.state().tdoa_average, whole.state().tdoa_average);
  EXPECT_EQ(resumed.state().valid_count, whole.state().valid_count);
  EXPECT_EQ(resumed.Positions(), whole.Positions());
}

// Every way a saved state can contradict itself is refused, with the field named.
TEST(TdoaEstimator, InconsistentStateIsRefused) {
  const Matrix layout = testing::RandomLayout(5, 2, 12);
  TdoaEstimator first(5, EstimatorOptions::Khepera());
  first.AddBlock(testing::SweepRecording(layout, 900, 5));
  const EstimatorState saved = first.state();
  EXPECT_NO_THROW(TdoaEstimator{saved});
  testing::ExpectEachRefused(saved, {
      {"ring", [](EstimatorState& s) { s.ring.pop_back(); }},
      {"ring", [](EstimatorState& s) { s.ring[7] = std::nan(""); }},
      {"ring_head", [](EstimatorState& s) { s.ring_head = (s.ring_head + 1) % 240; }},
      {"updates", [](EstimatorState& s) { ++s.updates; }},
      {"samples_seen", [](EstimatorState& s) { s.samples_seen = -1; }},
      {"samples_seen", [](EstimatorState& s) {
         s.samples_seen = INT64_MAX - 1;  // ring_head and updates made to agree
         s.ring_head = static_cast<int>(s.samples_seen % 240);
         s.updates = (s.samples_seen - 240) / 10 + 1;
       }},
      {"averages", [](EstimatorState& s) { s.correlation_average.pop_back(); }},
      {"valid_count", [](EstimatorState& s) { s.valid_count[1] = s.updates + 1; }},
      {"valid_count", [](EstimatorState& s) { s.valid_count[0] = 1; }},
      {"tdoa_average", [](EstimatorState& s) { s.tdoa_average[1] = 91.0; }},
      {"tdoa_average", [](EstimatorState& s) { s.tdoa_average[2] = -1.0; }},
      {"correlation_average", [](EstimatorState& s) { s.correlation_average[3] = std::nan(""); }},
      {"robust method's statistics", [](EstimatorState& s) { s.edge_count.assign(25, 0); }},
      {"part similarit", [](EstimatorState& s) { s.part_similarity_spread.pop_back(); }},
      {"part similarity", [](EstimatorState& s) { s.part_similarity_mean[1] = 1.5; }},
      {"part similarity", [](EstimatorState& s) { s.part_similarity_mean[2] = NAN; }},
      {"part similarity", [](EstimatorState& s) { s.part_similarity_spread[3] = -0.1; }},
      {"part similarity", [](EstimatorState& s) { s.part_similarity_count[0] = 1; }},
      {"part similarity", [](EstimatorState& s) { s.part_similarity_count[1] = s.updates + 1; }},
      {"part signal", [](EstimatorState& s) { s.part_signal_products.pop_back(); }},
      {"part signal sums", [](EstimatorState& s) { s.part_signal_count = s.samples_seen + 1; }},
      {"part signal sums", [](EstimatorState& s) { s.part_signal_count = -1; }},
      {"part signal sums", [](EstimatorState& s) { s.part_signal_products[5] = 0.5; }},
      {"part signal sums", [](EstimatorState& s) { s.part_signal_products[6] = -1.0; }},
      {"part signal sums", [](EstimatorState& s) { s.part_signal_sum[2] = INFINITY; }},
  });
  EstimatorState bad_options = saved;
  bad_options.options.window = 1;
  EXPECT_THROW(TdoaEstimator{bad_options}, OptionError);
}

// A NaN or an infinity is refused before it reaches the averages, naming the
// sensor and the sample, and the estimator goes on exactly as if it had never
// been offered: with every backend.
class NonFiniteSampleTest : public ::testing::TestWithParam<LagSearchBackend> {};

TEST_P(NonFiniteSampleTest, IsRefusedAndLeavesTheStateAsItWas) {
  const Matrix layout = testing::RandomLayout(4, 2, 21);
  const std::vector<double> rows = testing::SweepRecording(layout, 700, 2);
  EstimatorOptions options = EstimatorOptions::Khepera();
  options.backend = GetParam();
  TdoaEstimator clean(4, options), offered(4, options);
  for (size_t t = 0; t < rows.size() / 4; ++t) {
    const std::span<const double> row(rows.data() + t * 4, 4);
    clean.AddSample(row);
    if (t == 300 || t == 450) {
      std::vector<double> bad(row.begin(), row.end());
      bad[2] = t == 300 ? std::nan("") : -std::numeric_limits<double>::infinity();
      try {
        offered.AddSample(bad);
        ADD_FAILURE() << "accepted a non-finite value";
      } catch (const std::invalid_argument& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("sensor 2"), std::string::npos) << message;
        EXPECT_NE(message.find("sample " + std::to_string(t) + " "), std::string::npos) << message;
        EXPECT_NE(message.find(t == 300 ? "NaN" : "infinite"), std::string::npos) << message;
      }
    }
    offered.AddSample(row);
  }
  EXPECT_EQ(offered.state().tdoa_average, clean.state().tdoa_average);
  EXPECT_EQ(offered.state().ring, clean.state().ring);
  EXPECT_EQ(offered.Positions(), clean.Positions());
  for (double v : offered.state().tdoa_average) EXPECT_TRUE(std::isfinite(v));
}

INSTANTIATE_TEST_SUITE_P(AllBackends, NonFiniteSampleTest,
                         ::testing::Values(LagSearchBackend::kReference, LagSearchBackend::kDirect),
                         [](const auto& info) { return LagSearchBackendName(info.param); });

// The lag diagnostics are each update's lags counted by their definition
// (sensor 2's lags lie beyond T; a flat sensor is never measured).
TEST(TdoaEstimator, LagDiagnosticsCountEachUpdatesLags) {
  EstimatorOptions options;
  options.window = 40;
  options.max_lag = 10;
  options.stride = 7;
  const std::vector<int> delays = {0, 3, -25, 6};  // sensor 2 lags beyond T of every other
  std::vector<double> rows = DelayedStream(delays, 1500, 4);
  std::vector<double> with_flat;  // a fifth sensor that never changes
  for (size_t r = 0; r < rows.size() / 4; ++r) {
    with_flat.insert(with_flat.end(), rows.begin() + r * 4, rows.begin() + r * 4 + 4);
    with_flat.push_back(1.0);
  }
  TdoaEstimator estimator(5, options);
  LagDiagnostics expected;
  for (size_t r = 0; r < with_flat.size() / 5; ++r) {
    if (!estimator.AddSample(std::span<const double>(with_flat).subspan(r * 5, 5))) continue;
    const LagSearchResult& lags = estimator.last_lag_search();
    ++expected.updates;
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j) {
        if (i == j) continue;
        ++expected.pair_updates;
        if (!lags.valid[i * 5 + j]) continue;
        ++expected.measured;
        if (std::abs(lags.tdoa[i * 5 + j]) == options.max_lag) {
          ++expected.on_edge;
        } else if (lags.peak_correlation[i * 5 + j] < 0.0) {
          ++expected.weak;
        }
      }
    }
  }
  const LagDiagnostics got = estimator.TakeSnapshot().lag_diagnostics;
  ASSERT_GT(expected.updates, 100);
  EXPECT_EQ(got.updates, expected.updates);
  EXPECT_EQ(got.pair_updates, expected.pair_updates);
  EXPECT_EQ(got.measured, expected.measured);
  EXPECT_EQ(got.on_edge, expected.on_edge);
  EXPECT_EQ(got.weak, expected.weak);
  // the flat sensor's 8 ordered pairs of 20 are never measured
  EXPECT_NEAR(got.measured_share(), 12.0 / 20.0, 1e-12);
  // a resumed estimator counts from its resume on
  TdoaEstimator resumed(estimator.state());
  EXPECT_EQ(resumed.TakeSnapshot().lag_diagnostics.updates, 0);
}

TEST(EstimatorOptions, RecordingLengthCheckNamesWhatItNeeds) {
  const EstimatorOptions k = EstimatorOptions::Khepera();
  EXPECT_FALSE(k.RecordingLengthProblem(240).has_value());
  EXPECT_EQ(k.RecordingLengthProblem(239).value(),
            "239 samples, but window 60 + 2 x max-lag 90 needs at least 240");
}

TEST(TdoaEstimator, WrongRowSizeThrows) {
  TdoaEstimator estimator(3, EstimatorOptions::Khepera());
  const double row[2] = {1, 2};
  EXPECT_THROW(estimator.AddSample(row), std::invalid_argument);
}

}  // namespace
}  // namespace bodyschema

namespace bodyschema {
namespace {

// Readings of any finite size, or on a large offset, are not flat: the same
// layout comes back as from the plain signal (the exact power-of-two scalings
// give the very same bits).
TEST(TdoaEstimator, AnyFiniteScaleOrOffsetOfTheReadingsWorks) {
  const Matrix layout = testing::RandomLayout(6, 2, 51);
  const std::vector<double> rows = testing::SweepRecording(layout, 4000, 9);
  TdoaEstimator plain(6, EstimatorOptions::Khepera());
  plain.AddBlock(rows);
  const Matrix expected = plain.Positions();
  ASSERT_LT(ProcrustesError(layout, expected), 0.05);
  struct Case {
    const char* what;
    double scale, offset;
    bool same_bits;
  };
  for (const Case& c : {Case{"x 2^-900", std::ldexp(1.0, -900), 0.0, true},
                        Case{"x 2^1000", std::ldexp(1.0, 1000), 0.0, true},
                        Case{"x 1e-300", 1e-300, 0.0, false}, Case{"x 1e307", 1e307, 0.0, false},
                        Case{"+ 1e15", 1.0, 1e15, false}, Case{"- 3e9", 1.0, -3e9, false}}) {
    std::vector<double> transformed = rows;
    for (double& v : transformed) v = v * c.scale + c.offset;
    TdoaEstimator estimator(6, EstimatorOptions::Khepera());
    estimator.AddBlock(transformed);
    const Snapshot snapshot = estimator.TakeSnapshot();
    EXPECT_TRUE(snapshot.unmeasured_sensors.empty()) << c.what;
    if (c.same_bits) {
      EXPECT_EQ(snapshot.positions, expected) << c.what;
    } else {
      EXPECT_LT(ProcrustesError(layout, snapshot.positions), 0.06) << c.what;
    }
  }
}

}  // namespace
}  // namespace bodyschema
