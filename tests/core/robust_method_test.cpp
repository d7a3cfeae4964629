// The robust method: its time scale from the autocorrelation, weighted
// SMACOF, and the estimator end to end on motions the paper's w and T do not
// fit.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/estimator.hpp"
#include "bodyschema/mds.hpp"
#include "bodyschema/smacof.hpp"
#include "core/time_scale.hpp"
#include "support/refused_states.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

// Eight sensors on a ring turning at a steady rate, a light at one side:
// sensor i reads a bump of the angle it faces, plus white noise.
struct RotatingRing {
  Matrix layout;
  std::vector<double> rows;
};

// `scan` > 0: instead of turning steadily, the ring scans back and forth,
// heading = scan sin(2 pi t / period); `turns` gets the angle turned before
// each sample.
RotatingRing Rotating(double period, int num_samples, double noise, unsigned seed,
                      double scan = 0.0, std::vector<double>* turns = nullptr) {
  RotatingRing ring;
  const double angles[8] = {0.0, 0.7, 1.35, 2.1, 2.9, 3.5, 4.4, 5.3};
  ring.layout = Matrix(8, 2);
  for (int i = 0; i < 8; ++i) {
    ring.layout(i, 0) = std::cos(angles[i]);
    ring.layout(i, 1) = std::sin(angles[i]);
  }
  std::mt19937 random(seed);
  std::normal_distribution<double> gaussian(0.0, noise);
  double previous = 0.0;
  for (int t = 0; t < num_samples; ++t) {
    const double phase = 2.0 * std::numbers::pi * t / period;
    const double heading = scan > 0.0 ? scan * std::sin(phase) : phase;
    if (turns) turns->push_back(heading - previous);
    previous = heading;
    for (int i = 0; i < 8; ++i) {
      const double facing = std::cos(heading + angles[i]);
      ring.rows.push_back(std::exp(2.0 * (facing - 1.0)) + gaussian(random));
    }
  }
  return ring;
}

// The ring of Rotating, turning steadily at `period` samples a turn, whose
// sensor `moved` (-1: none) slides round the ring by `move_angle` (rad) at
// sample `change_at`, when the period also becomes `period_after`. `layout`
// is the ring after the change, `layout_before` before it.
struct ChangingRing {
  Matrix layout_before, layout;
  std::vector<double> rows;
};

ChangingRing Changing(double period, double period_after, int moved, double move_angle,
                      int change_at, int num_samples, unsigned seed) {
  double angles[8] = {0.0, 0.7, 1.35, 2.1, 2.9, 3.5, 4.4, 5.3};
  ChangingRing ring;
  ring.layout_before = ring.layout = Matrix(8, 2);
  std::mt19937 random(seed);
  std::normal_distribution<double> gaussian(0.0, 0.1);
  double heading = 0.0;
  for (int t = 0; t < num_samples; ++t) {
    if (t == change_at && moved >= 0) angles[moved] += move_angle;
    heading += 2.0 * std::numbers::pi / (t < change_at ? period : period_after);
    for (int i = 0; i < 8; ++i) {
      const double facing = std::cos(heading + angles[i]);
      ring.rows.push_back(std::exp(2.0 * (facing - 1.0)) + gaussian(random));
    }
  }
  for (int i = 0; i < 8; ++i) {
    ring.layout(i, 0) = std::cos(angles[i]);
    ring.layout(i, 1) = std::sin(angles[i]);
    const double before = angles[i] - (i == moved ? move_angle : 0.0);
    ring.layout_before(i, 0) = std::cos(before);
    ring.layout_before(i, 1) = std::sin(before);
  }
  return ring;
}

EstimatorOptions Robust() {
  EstimatorOptions options = EstimatorOptions::Khepera();
  options.method = EstimatorMethod::kRobust;
  options.mapper = MapperKind::kWeightedSmacof;
  return options;
}

// One channel's normalised autocorrelation straight from its definition, one
// lag at a time.
double DirectAutocorrelation(const std::vector<double>& samples, int channel, int length,
                             int lag) {
  const double* x = samples.data() + static_cast<size_t>(channel) * length;
  double mean = 0.0;
  for (int t = 0; t < length; ++t) mean += x[t] / length;
  double power = 0.0, product = 0.0;
  for (int t = 0; t < length; ++t) power += (x[t] - mean) * (x[t] - mean) / length;
  for (int t = 0; t + lag < length; ++t) product += (x[t] - mean) * (x[t + lag] - mean);
  return product / (length - lag) / power;
}

TEST(TimeScale, AutocorrelationMatchesItsDefinition) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int channels = 3, length = 200, lags = 20;
  std::vector<double> samples(channels * length);
  for (double& v : samples) v = uniform(random) + 5.0;
  // channel 1 flat: it adds nothing, so its lag 0 counts no buffer
  for (int t = 0; t < length; ++t) samples[length + t] = 0.25;
  std::vector<double> sums(channels * lags, 0.0);
  ASSERT_TRUE(internal::AddAutocorrelation(samples.data(), channels, length, 3, &sums));
  ASSERT_TRUE(internal::AddAutocorrelation(samples.data(), channels, length, 3, &sums));
  for (int c : {0, 2}) {
    for (int k = 0; k < lags; ++k) {
      EXPECT_NEAR(sums[c * lags + k], 2.0 * DirectAutocorrelation(samples, c, length, 3 * k),
                  1e-12)
          << c << " " << k;
    }
  }
  for (int k = 0; k < lags; ++k) EXPECT_EQ(sums[lags + k], 0.0) << k;
  std::vector<double> flat(2 * length, 0.25), none(8, 0.0);
  EXPECT_FALSE(internal::AddAutocorrelation(flat.data(), 2, length, 1, &none));
  EXPECT_EQ(none, std::vector<double>(8, 0.0));
}

// The sums one lag at a time, each lag's products added in the order of t:
// the loop AddAutocorrelation blocks (its lags a pass), kept to its bits.
void OneLagAtATime(const std::vector<double>& samples, int channels, int length, int step,
                   std::vector<double>* sums) {
  const int lags = static_cast<int>(sums->size()) / channels;
  std::vector<double> centred(length);
  for (int c = 0; c < channels; ++c) {
    const double* x = samples.data() + static_cast<size_t>(c) * length;
    double mean = 0.0;
    for (int t = 0; t < length; ++t) mean += x[t];
    mean /= length;
    double power = 0.0;
    for (int t = 0; t < length; ++t) {
      centred[t] = x[t] - mean;
      power += centred[t] * centred[t];
    }
    power /= length;
    for (int k = 0; k < lags && k * step < length; ++k) {
      double product = 0.0;
      for (int t = 0; t + k * step < length; ++t) product += centred[t] * centred[t + k * step];
      (*sums)[c * lags + k] += product / (length - k * step) / power;
    }
  }
}

TEST(TimeScale, AutocorrelationHasTheBitsOfOneLagAtATime) {
  std::mt19937 random(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  // lags that fill whole blocks, leave a part of one, and run past the length
  for (const auto& [length, step, lags] : std::vector<std::array<int, 3>>{
           {200, 3, 20}, {200, 1, 64}, {97, 2, 60}, {500, 4, 91}, {31, 1, 7}, {50, 7, 9}}) {
    const int channels = 3;
    std::vector<double> samples(static_cast<size_t>(channels) * length);
    for (double& v : samples) v = uniform(random) + 2.0;
    std::vector<double> fast(static_cast<size_t>(channels) * lags, 0.5), slow = fast;
    ASSERT_TRUE(internal::AddAutocorrelation(samples.data(), channels, length, step, &fast));
    OneLagAtATime(samples, channels, length, step, &slow);
    for (size_t k = 0; k < fast.size(); ++k) {
      EXPECT_EQ(fast[k], slow[k]) << length << " " << step << " " << lags << " at " << k;
    }
  }
}

// Autocorrelation sums of channels that are cosines of the given periods
// (0: white noise), `length` samples, lag step 1.
std::vector<double> SumsOf(const std::vector<double>& periods, int length, int lags,
                           unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> samples;
  for (double period : periods) {
    for (int t = 0; t < length; ++t) {
      samples.push_back(period > 0.0 ? std::cos(2.0 * std::numbers::pi * t / period)
                                     : normal(random));
    }
  }
  std::vector<double> sums(periods.size() * lags, 0.0);
  internal::AddAutocorrelation(samples.data(), static_cast<int>(periods.size()), length, 1,
                               &sums);
  return sums;
}

TEST(TimeScale, APeriodSetsTheLagRangeAndNoiseTheWindow) {
  for (double period : {60.0, 137.0, 420.0}) {
    const internal::TimeScale scale =
        internal::ChooseTimeScale(SumsOf({period}, 2000, 900, 1), 1, 1, 60, 90, 180, 270);
    EXPECT_NEAR(scale.period, period, 1.0) << period;
    EXPECT_EQ(scale.max_lag, std::lround(0.43 * scale.period)) << period;
    EXPECT_EQ(scale.window, 60) << "no noise";
  }
  // no period (a decaying autocorrelation): the options' T stays
  std::vector<double> decaying(100);
  for (int k = 0; k < 100; ++k) decaying[k] = std::exp(-k / 10.0) * (k < 50 ? 1.0 : -0.01);
  EXPECT_EQ(internal::ChooseTimeScale(decaying, 1, 1, 60, 90, 180, 270).max_lag, 90);
  EXPECT_EQ(internal::ChooseTimeScale(decaying, 1, 1, 60, 90, 180, 270).period, 0.0);
  // white noise four times the signal's variance: a[1] = 0.2, w x 2; sums
  // of 5 buffers, and a channel never measured, which is left out
  std::vector<double> noisy(200, 0.0);
  for (int k = 0; k < 100; ++k) noisy[k] = 5.0 * (k == 0 ? 1.0 : 0.2 * std::cos(k / 10.0));
  EXPECT_EQ(internal::ChooseTimeScale(noisy, 2, 1, 60, 90, 180, 270).window, 120);
  // the limits hold: a period of 1000 asks for T 430, the limit is 270
  EXPECT_EQ(
      internal::ChooseTimeScale(SumsOf({1000.0}, 3000, 1500, 1), 1, 1, 60, 90, 180, 270).max_lag,
      270);
}

TEST(TimeScale, ThePeriodIsTheMedianOfTheChannels) {
  // The median against its definition: the sorted periods' middle (the
  // lower of two), a channel without a period sorting last; a period only
  // if half of the channels or more are within 10% of it.
  const std::vector<std::vector<double>> cases = {
      {210, 210, 210, 210, 210, 210, 130, 130, 130, 130},  // chassis and turret
      {210, 210, 210, 210, 130, 130, 130, 130, 130, 130},
      {210, 130},
      {300, 0, 150, 0, 200},  // scattered: the median 300, but 1 of 5 agree
      {300, 0, 310, 0, 200, 290},
      {300, 0, 150, 0, 0},
      {0, 0, 0}};
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::vector<double>& periods = cases[i];
    const int channels = static_cast<int>(periods.size());
    std::vector<double> sorted;
    for (double p : periods) sorted.push_back(p > 0.0 ? p : 1e300);
    std::sort(sorted.begin(), sorted.end());
    double expected = sorted[(sorted.size() - 1) / 2];
    if (2 * std::count_if(sorted.begin(), sorted.end(), [&](double p) {
          return std::abs(p - expected) <= 0.1 * expected;
        }) < static_cast<std::ptrdiff_t>(sorted.size())) {
      expected = 1e300;
    }
    const internal::TimeScale scale = internal::ChooseTimeScale(
        SumsOf(periods, 3000, 900, static_cast<unsigned>(i)), channels, 1, 60, 90, 180, 270);
    if (expected == 1e300) {
      EXPECT_EQ(scale.period, 0.0) << i;
      EXPECT_EQ(scale.max_lag, 90) << i;
    } else {
      EXPECT_NEAR(scale.period, expected, 1.0) << i;
    }
  }
  // each channel's own period, as ChannelPeriod finds it
  const std::vector<double> sums = SumsOf({137.0, 0.0}, 3000, 900, 7);
  std::vector<double> a(sums.begin(), sums.begin() + 900);
  EXPECT_NEAR(internal::ChannelPeriod(a.data(), 900, 1), 137.0, 1.0);
  a.assign(sums.begin() + 900, sums.end());
  EXPECT_EQ(internal::ChannelPeriod(a.data(), 900, 1), 0.0);
}

// Dissimilarities of a layout, a share of the pairs unknown, unit weights.
Dissimilarities FromLayout(const Matrix& layout, double unknown_share, unsigned seed) {
  const int n = layout.rows;
  Dissimilarities d;
  d.num_sensors = n;
  d.values = Matrix(n, n);
  d.weights.assign(static_cast<size_t>(n) * n, 0.0);
  d.known.assign(static_cast<size_t>(n) * n, 0);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (uniform(random) < unknown_share) continue;
      double squared = 0.0;
      for (int c = 0; c < layout.cols; ++c) squared += std::pow(layout(i, c) - layout(j, c), 2);
      d.values(i, j) = d.values(j, i) = std::sqrt(squared);
      d.weights[i * n + j] = d.weights[j * n + i] = 0.5 + uniform(random);
      d.known[i * n + j] = d.known[j * n + i] = 1;
    }
  }
  return d;
}

TEST(WeightedSmacof, StressIsTheWeightedSumComputedDirectly) {
  const Matrix layout = testing::RandomLayout(7, 2, 3);
  const Dissimilarities d = FromLayout(layout, 0.3, 4);
  const Matrix other = testing::RandomLayout(7, 2, 5);
  double residual = 0.0, norm = 0.0;
  for (int i = 0; i < 7; ++i) {
    for (int j = i + 1; j < 7; ++j) {
      if (!d.is_known(i, j)) continue;
      const double w = d.weights[i * 7 + j], delta = d.values(i, j);
      const double distance = std::hypot(other(i, 0) - other(j, 0), other(i, 1) - other(j, 1));
      residual += w * (distance - delta) * (distance - delta);
      norm += w * delta * delta;
    }
  }
  EXPECT_NEAR(WeightedStress(d, other), residual / norm, 1e-14);
  EXPECT_EQ(WeightedStress(d, layout) < 1e-28, true);
}

TEST(WeightedSmacof, StressNeverIncreasesAndStopsOnTheWeightedStress) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Matrix layout = testing::RandomLayout(12, 2, seed);
    Dissimilarities d = FromLayout(layout, 0.2, seed);
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> noise(0.8, 1.25);
    for (double& v : d.values.data) v *= noise(random);  // not Euclidean: a real fit
    for (int i = 0; i < 12; ++i) {
      for (int j = 0; j < i; ++j) d.values(i, j) = d.values(j, i);
    }
    SmacofReport report;
    const MappingResult result = WeightedSmacof(d, 2, {}, &report);
    ASSERT_EQ(result.status, MappingStatus::kOk);
    ASSERT_GE(report.stress.size(), 2u);
    for (size_t k = 1; k < report.stress.size(); ++k) {
      EXPECT_LE(report.stress[k], report.stress[k - 1] * (1 + 1e-12)) << seed << " " << k;
    }
    EXPECT_TRUE(report.converged);
    // the result is the last (lowest) stress, measured afresh
    EXPECT_NEAR(WeightedStress(d, result.positions), report.stress.back(), 1e-9);
    EXPECT_LE(report.stress.back(), report.stress.front());
  }
}

TEST(WeightedSmacof, RecoversAnExactLayoutFromSomeOfItsPairs) {
  for (int dim : {2, 3}) {
    const Matrix layout = testing::RandomLayout(15, dim, 7 + dim);
    const Dissimilarities d = FromLayout(layout, 0.4, 11);  // 40% of the pairs unknown
    const MappingResult result = WeightedSmacof(d, dim);
    ASSERT_EQ(result.status, MappingStatus::kOk);
    EXPECT_LT(ProcrustesError(layout, result.positions), 1e-4) << dim;
    // classical MDS with the gaps filled by the mean cannot
    EXPECT_GT(ProcrustesError(layout, ClassicalMdsWithGaps(d, dim).positions), 0.05) << dim;
  }
}

TEST(WeightedSmacof, IsolatedSensorsAndSeparateGroupsStayFinite) {
  const Matrix layout = testing::RandomLayout(8, 2, 2);
  Dissimilarities d = FromLayout(layout, 0.0, 1);
  // sensor 7 knows nobody; sensors 0-2 and 3-6 know nothing of each other
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      const bool cut = i == 7 || j == 7 || ((i < 3) != (j < 3));
      if (cut) d.known[i * 8 + j] = 0, d.weights[i * 8 + j] = 0.0;
    }
  }
  const MappingResult result = WeightedSmacof(d, 2);
  ASSERT_EQ(result.status, MappingStatus::kOk);
  EXPECT_EQ(result.unmeasured_sensors, std::vector<int>{7});
  for (double v : result.positions.data) EXPECT_TRUE(std::isfinite(v));
  EXPECT_EQ(result.positions(7, 0), 0.0);
  // within each group the fit is exact
  Matrix group(4, 2), fitted(4, 2);
  for (int a = 0; a < 4; ++a) {
    for (int c = 0; c < 2; ++c)
      group(a, c) = layout(3 + a, c), fitted(a, c) = result.positions(3 + a, c);
  }
  EXPECT_LT(ProcrustesError(group, fitted), 1e-3);

  Dissimilarities lonely = FromLayout(layout, 1.0, 1);  // nothing known
  EXPECT_EQ(WeightedSmacof(lonely, 2).status, MappingStatus::kNotEnoughData);
  Dissimilarities broken = FromLayout(layout, 0.0, 1);
  broken.values(1, 2) = std::nan("");
  EXPECT_EQ(WeightedSmacof(broken, 2).status, MappingStatus::kFailed);
  EXPECT_THROW(WeightedSmacof(d, 0), std::invalid_argument);
}

TEST(RobustMethod, FollowsRotationsThePapersRangeDoesNotFit) {
  // the paper's T = 90 fits a turn of about 210 samples; at 100 a lag and its
  // image a period away are both in range, at 450 the far pairs are beyond it
  for (double period : {100.0, 450.0}) {
    const RotatingRing ring = Rotating(period, 10000, 0.1, 3);
    TdoaEstimator paper(8, EstimatorOptions::Khepera());
    paper.AddBlock(ring.rows);
    TdoaEstimator robust(8, Robust());
    robust.AddBlock(ring.rows);
    const Snapshot snapshot = robust.TakeSnapshot();
    const double paper_error = ProcrustesError(ring.layout, paper.Positions());
    const double robust_error = ProcrustesError(ring.layout, snapshot.positions);
    std::cout << "rotating ring, period " << period << ": procrustes paper " << paper_error
              << ", robust " << robust_error << " (period found " << snapshot.period << ", T "
              << snapshot.max_lag_used << ")\n";
    EXPECT_NEAR(snapshot.period, period, 0.03 * period);
    EXPECT_LT(robust_error, 0.06) << period;
    EXPECT_LT(robust_error, 0.5 * paper_error) << period << ": paper " << paper_error;
  }
}

// The estimate of a ring from its samples and the angles turned between them.
Matrix WithTurns(const RotatingRing& ring, const std::vector<double>& turns, TdoaEstimator* out) {
  EstimatorOptions ego = Robust();
  ego.ego_turn = true;
  TdoaEstimator estimator(8, ego);
  for (size_t t = 0; t < turns.size(); ++t) {
    estimator.AddSampleWithTurn(std::span(ring.rows).subspan(8 * t, 8), turns[t]);
  }
  const Matrix positions = estimator.Positions();
  if (out) *out = std::move(estimator);
  return positions;
}

TEST(RobustMethod, TheRobotsTurnsMakeLagsIntoAngles) {
  // turning steadily: the angles are the facing directions' differences,
  // their chords the ring's distances
  std::vector<double> turns;
  const RotatingRing steady = Rotating(210.0, 10000, 0.1, 4, 0.0, &turns);
  TdoaEstimator with_turns(8, Robust());
  const double steady_error = ProcrustesError(steady.layout, WithTurns(steady, turns, &with_turns));
  // scanning back and forth by +-2.5 rad: a lag in samples means another
  // angle at every moment of the scan, the angle turned over it does not
  std::vector<double> scan_turns;
  const RotatingRing scan = Rotating(400.0, 10000, 0.1, 4, 2.5, &scan_turns);
  TdoaEstimator without(8, Robust());
  without.AddBlock(scan.rows);
  const double ego_error = ProcrustesError(scan.layout, WithTurns(scan, scan_turns, nullptr));
  const double lag_error = ProcrustesError(scan.layout, without.Positions());
  std::cout << "ring turning steadily, with the turns: procrustes " << steady_error
            << "; scanning +-2.5 rad: with the turns " << ego_error << ", without " << lag_error
            << "\n";
  EXPECT_LT(steady_error, 0.01);
  EXPECT_LT(ego_error, 0.7 * lag_error);
  // a state with turns resumes as one with turns, and the turns are required
  TdoaEstimator resumed(with_turns.state());
  EXPECT_EQ(resumed.Positions(), with_turns.Positions());
  EXPECT_THROW(resumed.AddSample(std::span(steady.rows).first(8)), std::invalid_argument);
  EXPECT_THROW(resumed.AddBlock(steady.rows), std::invalid_argument);
  EXPECT_THROW(resumed.AddSampleWithTurn(std::span(steady.rows).first(8), std::nan("")),
               std::invalid_argument);
  EXPECT_THROW(without.AddSampleWithTurn(std::span(steady.rows).first(8), 0.1),
               std::invalid_argument);
  EstimatorOptions paper_with_turns = EstimatorOptions::Khepera();
  paper_with_turns.ego_turn = true;
  ASSERT_TRUE(paper_with_turns.Problem().has_value());
  EXPECT_EQ(paper_with_turns.Problem()->field(), "ego_turn");
  testing::ExpectEachRefused(with_turns.state(), {
      {"heading_ring", [](EstimatorState& s) { s.heading_ring.pop_back(); }},
      {"heading", [](EstimatorState& s) { s.heading = std::nan(""); }},
      {"lag_location", [](EstimatorState& s) { s.lag_location[1] = 3.2; }},
  });
}

TEST(RobustMethod, RecoversTheSweptLayoutAsThePapersDoes) {
  const Matrix layout = testing::RandomLayout(10, 2, 4);
  TdoaEstimator robust(10, Robust());
  robust.AddBlock(testing::SweepRecording(layout, 20000, 21));
  const Snapshot snapshot = robust.TakeSnapshot();
  EXPECT_LT(ProcrustesError(layout, snapshot.positions), 0.05);
  for (double v : snapshot.dissimilarities.values.data) EXPECT_TRUE(std::isfinite(v));
}

TEST(RobustMethod, OptionsStateAndResume) {
  const EstimatorOptions options = Robust();
  EXPECT_EQ(options.buffer_length(), 3 * 60 + 6 * 90);
  EXPECT_EQ(
      *options.RecordingLengthProblem(719),
      "719 samples, but the robust method's 3 x window 60 + 6 x max-lag 90 needs at least 720");
  const RotatingRing ring = Rotating(150.0, 3000, 0.1, 5);
  const size_t half = 1333 * 8;
  TdoaEstimator whole(8, options);
  whole.AddBlock(ring.rows);
  TdoaEstimator first(8, options);
  first.AddBlock(std::span(ring.rows).first(half));
  TdoaEstimator resumed(first.state());
  resumed.AddBlock(std::span(ring.rows).subspan(half));
  EXPECT_EQ(resumed.state().lag_location, whole.state().lag_location);
  EXPECT_EQ(resumed.state().autocorrelation, whole.state().autocorrelation);
  EXPECT_EQ(resumed.Positions(), whole.Positions());

  const EstimatorState saved = first.state();
  testing::ExpectEachRefused(
      saved,
      {
          {"lag_location", [](EstimatorState& s) { s.lag_location[1] = 271.0; }},
          {"lag_spread", [](EstimatorState& s) { s.lag_spread[1] = -1.0; }},
          {"correlation_mean", [](EstimatorState& s) { s.correlation_mean[2] = 2.0; }},
          {"edge_count", [](EstimatorState& s) { s.edge_count[3] = s.updates + 1; }},
          {"robust method's statistics", [](EstimatorState& s) { s.weak_count.pop_back(); }},
          {"autocorrelation", [](EstimatorState& s) { s.autocorrelation.pop_back(); }},
          {"autocorrelation", [](EstimatorState& s) { s.autocorrelation[0] = 0.5; }},
          {"autocorrelation_count", [](EstimatorState& s) { s.autocorrelation_count = s.updates; }},
          // it keeps no eq. (7) averages: their arrays stay empty
          {"tdoa_average holds 64 values where this state's method keeps none",
           [](EstimatorState& s) { s.tdoa_average.assign(64, 0.0); }},
      });
  EstimatorState paper_with_robust = saved;
  paper_with_robust.options.method = EstimatorMethod::kPaper;
  EXPECT_THROW(TdoaEstimator{paper_with_robust}, std::invalid_argument);
}

// The sensors a change restarted, as pair counts: sensor i's entry counts
// the ordered pairs with i that restarted at least once.
std::vector<int> RestartedPairsPerSensor(const EstimatorState& state) {
  const int n = state.num_sensors;
  std::vector<int> per_sensor(static_cast<size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (state.restart_count[static_cast<size_t>(i) * n + j] == 0) continue;
      ++per_sensor[static_cast<size_t>(i)];
      ++per_sensor[static_cast<size_t>(j)];
    }
  }
  return per_sensor;
}

TEST(RobustMethod, FollowsASensorThatMoved) {
  // sensor 5 slides 1 rad round the ring after 6,000 samples; 3,000 later
  const ChangingRing ring = Changing(210.0, 210.0, 5, 1.0, 6000, 9000, 7);
  EstimatorOptions still = Robust();
  still.follow_changes = false;
  TdoaEstimator following(8, Robust()), not_following(8, still);
  const size_t before = 6000 * 8;
  following.AddBlock(std::span(ring.rows).first(before));
  not_following.AddBlock(std::span(ring.rows).first(before));
  // nothing restarts before the move: the same bits as without the test
  EXPECT_EQ(following.state().lag_location, not_following.state().lag_location);
  EXPECT_EQ(following.Positions(), not_following.Positions());
  const double error_before = ProcrustesError(ring.layout_before, following.Positions());
  following.AddBlock(std::span(ring.rows).subspan(before));
  not_following.AddBlock(std::span(ring.rows).subspan(before));
  const double error = ProcrustesError(ring.layout, following.Positions());
  const double error_without = ProcrustesError(ring.layout, not_following.Positions());
  std::cout << "ring with sensor 5 moved by 1 rad: procrustes before the move " << error_before
            << "; 3,000 samples after it, following " << error << ", not following "
            << error_without << "\n";
  // all of sensor 5's 14 ordered pairs restarted, and no other pair
  EXPECT_EQ(RestartedPairsPerSensor(following.state()),
            (std::vector<int>{2, 2, 2, 2, 2, 14, 2, 2}));
  EXPECT_EQ(following.TakeSnapshot().restart_count, following.state().restart_count);
  EXPECT_TRUE(not_following.TakeSnapshot().restart_count.empty());
  EXPECT_EQ(RestartedPairsPerSensor(not_following.state()), std::vector<int>(8, 0));
  EXPECT_LT(error, 0.05);
  EXPECT_LT(error, 0.3 * error_without);
}

TEST(RobustMethod, AChangeOfTheMotionRestartsNothing) {
  // the ring turns faster after 6,000 samples: every pair's lag shrinks at
  // once, which is the motion changing, not the body
  const ChangingRing ring = Changing(210.0, 150.0, -1, 0.0, 6000, 12000, 8);
  EstimatorOptions still = Robust();
  still.follow_changes = false;
  TdoaEstimator following(8, Robust()), not_following(8, still);
  following.AddBlock(ring.rows);
  not_following.AddBlock(ring.rows);
  EXPECT_EQ(RestartedPairsPerSensor(following.state()), std::vector<int>(8, 0));
  EXPECT_EQ(following.Positions(), not_following.Positions());
  EXPECT_LT(ProcrustesError(ring.layout, following.Positions()), 0.06);
}

TEST(RobustMethod, ResumingAcrossAChangeGivesTheSameBits) {
  const ChangingRing ring = Changing(210.0, 210.0, 2, -0.9, 3000, 6000, 9);
  TdoaEstimator whole(8, Robust());
  whole.AddBlock(ring.rows);
  ASSERT_EQ(RestartedPairsPerSensor(whole.state())[2], 14);
  // before the move, while the evidence grows, just after the restart (at
  // about 3,950-4,000 samples), later
  for (size_t k : {2500, 3600, 4100, 5500}) {
    TdoaEstimator first(8, Robust());
    first.AddBlock(std::span(ring.rows).first(k * 8));
    TdoaEstimator resumed(first.state());
    resumed.AddBlock(std::span(ring.rows).subspan(k * 8));
    EXPECT_EQ(resumed.state().lag_location, whole.state().lag_location) << k;
    EXPECT_EQ(resumed.state().recent_lag, whole.state().recent_lag) << k;
    EXPECT_EQ(resumed.state().lag_age, whole.state().lag_age) << k;
    EXPECT_EQ(resumed.state().change_evidence, whole.state().change_evidence) << k;
    EXPECT_EQ(resumed.state().restart_count, whole.state().restart_count) << k;
    EXPECT_EQ(resumed.Positions(), whole.Positions()) << k;
  }
  testing::ExpectEachRefused(
      whole.state(),
      {
          {"recent_lag", [](EstimatorState& s) { s.recent_lag[1] = -1.0; }},
          {"lag_age", [](EstimatorState& s) { s.lag_age[1] = s.valid_count[1] + 1; }},
          {"change_evidence", [](EstimatorState& s) { s.change_evidence[3] = 1000; }},
          {"restart_count", [](EstimatorState& s) { s.options.follow_changes = false; }},
          {"robust method's statistics", [](EstimatorState& s) { s.change_evidence.pop_back(); }},
      });
}

}  // namespace
}  // namespace bodyschema
