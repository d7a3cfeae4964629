// Event-like channels (activation_statistics.hpp): the rest levels and
// activity sums against a two-pass reference, which channels are event-like,
// pressure taxels mapped as well as binary ones, resumed and refused states.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/estimator.hpp"
#include "core/activation_statistics.hpp"
#include "support/refused_states.hpp"

namespace bodyschema {
namespace activation_test {

EstimatorOptions SmallOptions(EstimatorMethod method, int smoothing) {
  EstimatorOptions options;
  options.method = method;
  options.window = 10;
  options.max_lag = 5;  // blocks of 20 samples
  options.stride = 3;
  options.smoothing = smoothing;
  return options;
}

// Channels of several kinds, row-major: 0 a pressure taxel (rest level 0.3,
// noise 0.02, pulses), 1 a binary taxel, 2 a taxel at rest the whole time,
// 3 a sine wave with noise, 4 and 5 more pressure taxels, 6 a weak signal
// (noise with bumps of 7 noise sigmas), then more pressure taxels.
std::vector<double> MixedChannels(int n, int samples, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> rows(static_cast<size_t>(samples) * n);
  std::vector<int> pressed(n, 0);
  for (int t = 0; t < samples; ++t) {
    for (int c = 0; c < n; ++c) {
      if (pressed[c] > 0) --pressed[c];
      if (pressed[c] == 0 && u(rng) < 0.01) pressed[c] = 5 + static_cast<int>(20 * u(rng));
      double& v = rows[static_cast<size_t>(t) * n + c];
      if (c == 1) {
        v = pressed[c] > 0 ? 1.0 : 0.0;
      } else if (c == 2) {
        v = 0.3 + noise(rng);
      } else if (c == 3) {
        v = std::sin(0.07 * t + 0.3) + noise(rng);
      } else if (c == 6) {
        v = 0.3 + noise(rng) + (pressed[c] > 0 ? 0.14 : 0.0);
      } else {
        v = 0.3 + noise(rng) + (pressed[c] > 0 ? 0.5 + u(rng) : 0.0);
      }
    }
  }
  return rows;
}

double UpperMedian(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// The same sums the slow way: every block's statistics from the rows
// themselves, each sample's activity from its newest `window` rows (the
// similarity's shift from the first `smoothing` rows).
struct ReferenceSums {
  std::vector<double> level, step, activity_sum, products, block_sum, block_square, block_beyond;
  std::vector<int64_t> block_count;
  int64_t samples = 0, blocks = 0;
};

ReferenceSums Reference(const std::vector<double>& rows, int n, int L, int smoothing, int window) {
  ReferenceSums r;
  r.level.assign(n, 0.0), r.step.assign(n, 0.0), r.activity_sum.assign(n, 0.0);
  r.products.assign(static_cast<size_t>(n) * n, 0.0);
  r.block_sum.assign(static_cast<size_t>(n) * 64, 0.0);
  r.block_beyond.assign(static_cast<size_t>(n) * 64, 0.0);
  r.block_square.assign(static_cast<size_t>(n) * 64, 0.0);
  r.block_count.assign(static_cast<size_t>(n) * 64, 0);
  auto at = [&](int t, int c) { return rows[static_cast<size_t>(t) * n + c]; };
  // 5 noise sigmas, a sigma per median |step| of Gaussian noise, as the code rounds it
  const double sigma_per_step = 1.0 / (0.6744897501960817 * 1.4142135623730951);
  auto band = [&](int c) { return 5.0 * sigma_per_step * r.step[c]; };
  std::vector<double> shift(n);
  for (int c = 0; c < n; ++c) {
    double first = 0.0;  // the similarity's shift: its first smoothed value
    for (int k = 0; k < smoothing; ++k) first += at(k, c);
    shift[c] = first / smoothing;
  }
  const int samples = static_cast<int>(rows.size()) / n;
  std::vector<std::vector<double>> levels(n), steps(n);  // every block's, oldest first
  for (int t = 0; t < samples; ++t) {
    if ((t + 1) % L == 0) {
      for (int c = 0; c < n; ++c) {
        std::vector<double> values, block_steps;
        for (int k = t + 1 - L; k <= t; ++k) values.push_back(at(k, c));
        for (int k = 1; k < L; ++k) block_steps.push_back(std::abs(values[k] - values[k - 1]));
        levels[c].push_back(UpperMedian(values));
        steps[c].push_back(UpperMedian(block_steps));
        const size_t first = levels[c].size() > 64 ? levels[c].size() - 64 : 0;  // the newest 64
        r.level[c] = UpperMedian({levels[c].begin() + first, levels[c].end()});
        r.step[c] = UpperMedian({steps[c].begin() + first, steps[c].end()});
        const size_t slot = static_cast<size_t>(c) * 64 + static_cast<size_t>(r.blocks % 64);
        r.block_count[slot] = 0, r.block_sum[slot] = r.block_square[slot] = 0.0;
        r.block_beyond[slot] = 0.0;
        for (double v : values) {
          if (std::abs(v - r.level[c]) > band(c)) {
            r.block_beyond[slot] += std::abs(v - r.level[c]);
            continue;
          }
          ++r.block_count[slot];
          r.block_sum[slot] += v - shift[c];
          r.block_square[slot] += (v - shift[c]) * (v - shift[c]);
        }
      }
      ++r.blocks;
    }
    if (r.blocks == 0) continue;
    // at the first block, every sample from the window-th on, with its band
    for (int u = r.blocks == 1 && (t + 1) == L ? window - 1 : t; u <= t; ++u) {
      std::vector<double> a(n, 0.0);
      for (int c = 0; c < n; ++c) {
        for (int k = 0; k < window; ++k) {
          if (std::abs(at(u - k, c) - r.level[c]) > band(c)) a[c] += 1.0;
        }
        a[c] /= window;
        r.activity_sum[c] += a[c];
      }
      for (int i = 0; i < n; ++i) {
        for (int j = i; j < n; ++j) r.products[static_cast<size_t>(i) * n + j] += a[i] * a[j];
      }
      ++r.samples;
    }
  }
  return r;
}

void ExpectNearEach(const std::vector<double>& got, const std::vector<double>& want,
                    const char* what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (size_t k = 0; k < got.size(); ++k) {
    EXPECT_NEAR(got[k], want[k], 1e-9 * (1.0 + std::abs(want[k]))) << what << " " << k;
  }
}

TEST(ActivationStatistics, MatchATwoPassReference) {
  for (int trial = 0; trial < 12; ++trial) {
    // up to 150 blocks: the history of 64 wraps
    const int n = 4 + trial % 4, smoothing = 1 + trial % 6, samples = 300 + 263 * trial;
    // the activity's window the smoothing's (unset) or one of its own
    const int window = trial % 3 == 0 ? smoothing : 1 + (5 * trial) % 7;
    const std::vector<double> rows = MixedChannels(n, samples, 40 + trial);
    const EstimatorMethod method =
        trial % 2 ? EstimatorMethod::kFused : EstimatorMethod::kSimilarity;
    EstimatorOptions options = SmallOptions(method, smoothing);
    if (trial % 3 != 0) options.activity_window = window;
    TdoaEstimator estimator(n, options);
    estimator.AddBlock(rows);
    const EstimatorState& s = estimator.state();
    EXPECT_EQ(s.options.activity_window, window);
    const ReferenceSums want = Reference(rows, n, s.options.buffer_length(), smoothing, window);
    EXPECT_EQ(s.rest_blocks, want.blocks);
    EXPECT_EQ(s.activity_count, want.samples);
    const internal::RestLevels rest = internal::CurrentRestLevels(s);
    EXPECT_EQ(rest.level, want.level) << trial;  // exact: medians of the readings
    EXPECT_EQ(rest.step, want.step) << trial;
    EXPECT_EQ(s.block_rest_count, want.block_count) << trial;
    ExpectNearEach(s.block_rest_sum, want.block_sum, "block_rest_sum");
    ExpectNearEach(s.block_rest_square, want.block_square, "block_rest_square");
    ExpectNearEach(s.block_active_deviation, want.block_beyond, "block_active_deviation");
    ExpectNearEach(s.activity_sum, want.activity_sum, "activity_sum");
    ExpectNearEach(s.activity_products, want.products, "activity_products");
  }
}

TEST(ActivationStatistics, TaxelsAreEventLikeAndOtherSignalsAreNot) {
  const int n = 7;
  const std::vector<double> rows = MixedChannels(n, 4000, 7);
  for (EstimatorMethod method : {EstimatorMethod::kSimilarity, EstimatorMethod::kFused}) {
    TdoaEstimator estimator(n, SmallOptions(method, 5));
    estimator.AddBlock(rows);
    // pressure taxels 0, 4, 5 and the binary one; not the sine wave or the
    // weak signal, nor the taxel never touched: noise at rest, unmeasured
    // by the similarity
    const Snapshot snapshot = estimator.TakeSnapshot();
    EXPECT_EQ(snapshot.event_like_sensors, (std::vector<int>{0, 1, 4, 5}));
    if (method != EstimatorMethod::kSimilarity) continue;  // the fused one shows its lags
    EXPECT_EQ(snapshot.unmeasured_sensors, std::vector<int>{2});
    for (int j = 0; j < n; ++j) {
      EXPECT_FALSE(snapshot.dissimilarities.is_known(2, j)) << j;
      EXPECT_EQ(snapshot.dissimilarities.is_known(3, j), j != 3 && j != 2) << j;
      EXPECT_EQ(snapshot.dissimilarities.is_known(6, j), j != 6 && j != 2) << j;
    }
  }
  TdoaEstimator paper(n, SmallOptions(EstimatorMethod::kPaper, 5));
  paper.AddBlock(rows);
  EXPECT_TRUE(paper.TakeSnapshot().event_like_sensors.empty());
}

TEST(ActivationStatistics, EventLikePairsCorrelateByTheirActivity) {
  const int n = 7, smoothing = 5;
  const std::vector<double> rows = MixedChannels(n, 4000, 7);
  TdoaEstimator estimator(n, SmallOptions(EstimatorMethod::kSimilarity, smoothing));
  estimator.AddBlock(rows);
  const Snapshot snapshot = estimator.TakeSnapshot();
  const EstimatorState& s = estimator.state();
  const ReferenceSums want =
      Reference(rows, n, s.options.buffer_length(), smoothing, s.options.activity_window);
  // Pearson's r of the activities, from the two-pass reference's sums
  const double count = static_cast<double>(want.samples);
  auto activity_r = [&](int i, int j) {
    auto product = [&](int a, int b) { return want.products[static_cast<size_t>(a) * n + b]; };
    const double mi = want.activity_sum[i] / count, mj = want.activity_sum[j] / count;
    const double vi = product(i, i) / count - mi * mi, vj = product(j, j) / count - mj * mj;
    return (product(i, j) / count - mi * mj) / std::sqrt(vi * vj);
  };
  const std::vector<int> event_like = snapshot.event_like_sensors;  // 0, 1, 4, 5
  ASSERT_EQ(event_like, (std::vector<int>{0, 1, 4, 5}));
  for (int i : event_like) {
    for (int j : event_like) {
      if (j <= i) continue;
      EXPECT_NEAR(snapshot.correlation_statistic(i, j), activity_r(i, j), 1e-9) << i << " " << j;
      EXPECT_EQ(snapshot.correlation_statistic(j, i), snapshot.correlation_statistic(i, j));
    }
  }
  // an event-like sensor beside a continuous one (the sine wave, 3): their
  // readings' r, not the activity's
  for (int i : event_like) {
    EXPECT_GT(
        std::abs(snapshot.correlation_statistic(i, 3) - activity_r(std::min(i, 3), std::max(i, 3))),
        1e-6)
        << i;
  }
}

// A finger of radius 1.5 stroking a patch of taxels about 1 apart (as
// bench/touch.py: straight strokes at 0.17-0.5 a sample, lifted 6-30 samples
// between them). Its force (random per stroke) goes to the taxels under it
// erratically, as a simulated skin's few contact points share it: pressure
// readings with noise of 0.02, or binary ones, 1 above 5 noise sigmas.
std::vector<double> StrokedPatch(const Matrix& layout, double width, int samples, bool binary,
                                 uint64_t seed) {
  const int n = layout.rows;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<double> rows(static_cast<size_t>(samples) * n), share(n);
  double x = 0, y = 0, dx = 0, dy = 0, force = 1;
  int left = 0, lifted = 0;
  for (int t = 0; t < samples; ++t) {
    if (left <= 0 && lifted-- <= 0) {
      x = width * u(rng), y = width * u(rng), force = 0.5 + 1.5 * u(rng);
      const double angle = 6.283185307179586 * u(rng), speed = 0.17 + 0.33 * u(rng);
      dx = speed * std::cos(angle), dy = speed * std::sin(angle);
      left = static_cast<int>((0.3 + 0.7 * u(rng)) * width / speed);
      lifted = 6 + static_cast<int>(24 * u(rng));
    }
    double total = 0.0;
    for (int i = 0; i < n; ++i) {
      const double d2 = std::pow(layout(i, 0) - x, 2) + std::pow(layout(i, 1) - y, 2);
      share[i] = left > 0 ? std::max(0.0, 1.0 - d2 / (1.5 * 1.5)) * std::pow(u(rng), 2) : 0.0;
      total += share[i];
    }
    for (int i = 0; i < n; ++i) {
      const double reading = (total > 0 ? 3.0 * force * share[i] / total : 0.0) + noise(rng);
      rows[static_cast<size_t>(t) * n + i] = binary ? (reading > 0.1 ? 1.0 : 0.0) : reading;
    }
    if (left > 0) x += dx, y += dy, --left;
  }
  return rows;
}

TEST(ActivationStatistics, PressureTaxelsMapAsWellAsTheirBinaryReadings) {
  constexpr int kSide = 9, n = kSide * kSide;
  Matrix layout(n, 2);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1);
  for (int i = 0; i < n; ++i) {
    layout(i, 0) = i % kSide + jitter(rng), layout(i, 1) = i / kSide + jitter(rng);
  }
  EstimatorOptions options = SmallOptions(EstimatorMethod::kSimilarity, 5);
  options.window = 30, options.max_lag = 30, options.stride = 50;
  options.mapper = MapperKind::kIsomap;
  double errors[2];
  for (bool binary : {false, true}) {
    TdoaEstimator estimator(n, options);
    estimator.AddBlock(StrokedPatch(layout, kSide - 1, 12000, binary, 3));
    const Snapshot snapshot = estimator.TakeSnapshot();
    ASSERT_EQ(snapshot.status, MappingStatus::kOk) << snapshot.message;
    EXPECT_EQ(snapshot.event_like_sensors.size(), static_cast<size_t>(n)) << binary;
    errors[binary] = ProcrustesError(layout, snapshot.positions);
  }
  EXPECT_LT(errors[1], 0.15);
  EXPECT_LT(errors[0], 1.15 * errors[1] + 0.01)
      << "pressure " << errors[0] << ", binary " << errors[1];
}

// The products wait in batches (PendingProducts) between updates: a state
// read often (batches of one to seven) holds the bits of one read at the
// end, and a read holds every sample so far (resumed from it mid-stride, the
// rest of the samples give the bits of one run).
TEST(ActivationStatistics, TheStateReadBetweenUpdatesHoldsEverySample) {
  constexpr int kSide = 6, n = kSide * kSide, kSamples = 1500;
  Matrix layout(n, 2);
  for (int i = 0; i < n; ++i) layout(i, 0) = i % kSide, layout(i, 1) = i / kSide;
  const std::vector<double> rows = StrokedPatch(layout, kSide - 1, kSamples, false, 4);
  for (const EstimatorMethod method : {EstimatorMethod::kSimilarity, EstimatorMethod::kFused}) {
    EstimatorOptions options = SmallOptions(method, 5);
    options.window = 30, options.max_lag = 30, options.stride = 50;  // 50 > a batch's 32
    TdoaEstimator read_often(n, options), read_once(n, options);
    read_once.AddBlock(rows);
    for (int t = 0; t < kSamples; ++t) {
      read_often.AddSample(std::span<const double>(rows).subspan(static_cast<size_t>(t) * n, n));
      if (t % 7 != 3 && t != 1013) continue;
      const EstimatorState& now = read_often.state();
      if (t != 1013) continue;  // 1014 samples: those since the update at 990 wait
      ASSERT_NE(now.activity_products, std::vector<double>(now.activity_products.size(), 0.0));
      TdoaEstimator resumed(now);
      resumed.AddBlock(std::span<const double>(rows).subspan(static_cast<size_t>(t + 1) * n));
      EXPECT_EQ(resumed.state().similarity_products, read_once.state().similarity_products);
      EXPECT_EQ(resumed.state().activity_products, read_once.state().activity_products);
    }
    const EstimatorState &often = read_often.state(), &once = read_once.state();
    EXPECT_EQ(often.similarity_products, once.similarity_products);
    EXPECT_EQ(often.activity_products, once.activity_products);
    EXPECT_EQ(read_often.TakeSnapshot().positions.data, read_once.TakeSnapshot().positions.data);
  }
}

TEST(ActivationStatistics, AResumedStateGivesTheBitsOfOneRun) {
  const int n = 6;
  const std::vector<double> rows = MixedChannels(n, 1500, 11);
  // the window given (by the smoothing), and chosen at the first block
  for (int smoothing : {4, 0}) {
    const EstimatorOptions options = SmallOptions(EstimatorMethod::kFused, smoothing);
    TdoaEstimator whole(n, options);
    whole.AddBlock(rows);
    // before the first block, at a block's end, just after it, late
    for (size_t cut : {7u, 20u, 21u, 1333u}) {
      TdoaEstimator first(n, options);
      first.AddBlock(std::span<const double>(rows).first(cut * n));
      TdoaEstimator rest(first.state());
      rest.AddBlock(std::span<const double>(rows).subspan(cut * n));
      EXPECT_EQ(rest.state().activity_products, whole.state().activity_products) << cut;
      EXPECT_EQ(rest.state().block_rest_square, whole.state().block_rest_square) << cut;
      EXPECT_EQ(rest.TakeSnapshot().positions.data, whole.TakeSnapshot().positions.data) << cut;
      EXPECT_EQ(rest.options().activity_window, whole.options().activity_window) << cut;
    }
  }
}

// Binary taxels touched for `contact` samples at a time, every `period`
// samples, one after the other.
std::vector<double> Contacts(int n, int samples, int contact, int period = 30) {
  std::vector<double> rows(static_cast<size_t>(n) * samples, 0.0);
  for (int t = 0; t < samples; ++t) {
    for (int c = 0; c < n; ++c) {
      rows[static_cast<size_t>(t) * n + c] = (t + 3 * c) % period < contact;
    }
  }
  return rows;
}

// Unless given, the window is the taxels' median contact, at least 5 and at
// most a quarter of the buffer; 5 where no sensor rests (a light sensor's
// readings), and the smoothing where that is given.
TEST(ActivationStatistics, TheWindowIsTheTaxelsContactUnlessGiven) {
  const int n = 6;
  EstimatorOptions options = SmallOptions(EstimatorMethod::kSimilarity, 0);
  options.window = 20;
  options.max_lag = 20;  // a buffer of 60 samples, a quarter 15
  for (const auto& [contact, window] : {std::pair{12, 12}, {2, 5}, {14, 14}}) {
    TdoaEstimator estimator(n, options);
    estimator.AddBlock(Contacts(n, 200, contact));
    EXPECT_EQ(estimator.options().activity_window, window) << contact;
  }
  TdoaEstimator long_contacts(n, options);
  long_contacts.AddBlock(Contacts(n, 200, 18, 40));
  EXPECT_EQ(long_contacts.options().activity_window, 15);
  std::vector<double> sines(static_cast<size_t>(n) * 200);
  for (size_t k = 0; k < sines.size(); ++k) sines[k] = std::sin(0.1 * static_cast<double>(k));
  TdoaEstimator lights(n, options);
  lights.AddBlock(sines);
  EXPECT_EQ(lights.options().activity_window, 5);
  options.smoothing = 4;
  TdoaEstimator given(n, options);
  given.AddBlock(Contacts(n, 200, 12));
  EXPECT_EQ(given.options().activity_window, 4);
}

TEST(ActivationStatistics, AStateWithoutThemStartsThemAtTheNextBlock) {
  // what a version-5 state file resumes to: the sums zero, samples seen
  const int n = 6;
  const std::vector<double> rows = MixedChannels(n, 4000, 12);
  TdoaEstimator first(n, SmallOptions(EstimatorMethod::kSimilarity, 5));
  first.AddBlock(std::span<const double>(rows).first(505 * n));
  EstimatorState old = first.state();
  for (auto* v : {&old.activity_sum, &old.activity_products,
                  &old.block_level, &old.block_step, &old.block_rest_sum, &old.block_rest_square,
                  &old.block_active_deviation}) {
    std::fill(v->begin(), v->end(), 0.0);
  }
  std::fill(old.block_rest_count.begin(), old.block_rest_count.end(), 0);
  old.activity_count = old.rest_blocks = 0;
  TdoaEstimator resumed(old);
  resumed.AddBlock(std::span<const double>(rows).subspan(505 * n));
  EXPECT_EQ(resumed.state().rest_blocks, 175);  // blocks at 520, 540, ..., 4000
  // from 520 on, and the ring's samples before it that the first block saw
  EXPECT_EQ(resumed.state().activity_count, (4000 - 520 + 1) + (20 - 5));
  EXPECT_EQ(resumed.TakeSnapshot().event_like_sensors, (std::vector<int>{0, 1, 4, 5}));
}

TEST(ActivationStatistics, StatesItCannotHaveWrittenAreRefused) {
  TdoaEstimator estimator(6, SmallOptions(EstimatorMethod::kSimilarity, 5));
  estimator.AddBlock(MixedChannels(6, 500, 13));
  testing::ExpectEachRefused(
      estimator.state(),
      {{"activity_count", [](EstimatorState& s) { s.activity_count = s.samples_seen; }},
       {"activity_count", [](EstimatorState& s) { --s.activity_count; }},
       {"rest_blocks", [](EstimatorState& s) { ++s.rest_blocks; }},
       {"block statistics", [](EstimatorState& s) { s.block_step[2 * 64] = -1.0; }},
       {"block statistics", [](EstimatorState& s) { s.block_level[3 * 64 + 63] = 0.5; }},
       {"activity_sum", [](EstimatorState& s) { s.activity_sum[0] = 1e9; }},
       {"block statistics", [](EstimatorState& s) { s.block_rest_count[64] = 10000; }},
       {"block statistics", [](EstimatorState& s) { s.block_rest_square[5] = -1.0; }},
       {"activity_products", [](EstimatorState& s) { s.activity_products[6 * 1 + 0] = 0.5; }},
       {"activity_products", [](EstimatorState& s) { s.activity_products[1] = -0.5; }},
       {"activity window is unset", [](EstimatorState& s) { s.options.activity_window = 0; }},
       {"block_level", [](EstimatorState& s) { s.block_level.pop_back(); }}});
  EXPECT_NO_THROW(TdoaEstimator{estimator.state()});
}

// The products' sparse path (few nonzero values) against the plain double
// loop over every pair: the same bits, zeros and negative values included.
TEST(AddUpperProducts, TheSameBitsAsEveryPairsProduct) {
  std::mt19937_64 rng(77);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<int> scratch;
  for (const double zero_share : {0.0, 0.5, 0.9, 0.99, 1.0}) {
    const size_t n = 97;
    std::vector<double> fast(n * n, 0.0), reference(n * n, 0.0), y(n);
    for (int sample = 0; sample < 50; ++sample) {
      for (double& v : y) v = u(rng) < zero_share ? (u(rng) < 0.5 ? 0.0 : -0.0) : normal(rng);
      internal::AddUpperProducts(y, fast.data(), &scratch);
      for (size_t i = 0; i < n; ++i) {
        for (size_t j = i; j < n; ++j) reference[i * n + j] += y[i] * y[j];
      }
    }
    for (size_t k = 0; k < n * n; ++k) {
      ASSERT_EQ(std::signbit(fast[k]), std::signbit(reference[k])) << zero_share << " " << k;
      ASSERT_EQ(fast[k], reference[k]) << zero_share << " " << k;
    }
  }
}

// A batch of samples' products (PendingProducts), added when full and when
// asked, against AddUpperProducts of each sample in turn: the same bits,
// whatever the batch's length and its mix of sparse and dense samples.
TEST(PendingProducts, TheSameBitsAsEachSampleInTurn) {
  std::mt19937_64 rng(78);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<int> scratch;
  const size_t n = 61;
  for (const int settle_every : {1, 3, internal::PendingProducts::kMostSamples, 1000}) {
    std::vector<double> batched(n * n, 0.0), reference(n * n, 0.0), y(n);
    internal::PendingProducts pending;
    for (int sample = 0; sample < 150; ++sample) {
      // dense, sparse (a few taxels touched) and all-zero samples, mixed
      const double zero_share = std::array{0.0, 0.6, 0.9, 0.99, 1.0}[sample % 5];
      for (double& v : y) v = u(rng) < zero_share ? (u(rng) < 0.5 ? 0.0 : -0.0) : normal(rng);
      pending.Add(y, batched.data());
      internal::AddUpperProducts(y, reference.data(), &scratch);
      if ((sample + 1) % settle_every == 0) pending.AddTo(batched.data());
    }
    const int batch = std::min(settle_every, internal::PendingProducts::kMostSamples);
    if (150 % batch != 0) {
      EXPECT_NE(batched, reference) << settle_every << ": some still wait";
    }
    pending.AddTo(batched.data());
    EXPECT_TRUE(pending.empty());
    for (size_t k = 0; k < n * n; ++k) {
      ASSERT_EQ(std::signbit(batched[k]), std::signbit(reference[k])) << settle_every << " " << k;
      ASSERT_EQ(batched[k], reference[k]) << settle_every << " " << k;
    }
  }
}

}  // namespace activation_test
}  // namespace bodyschema
