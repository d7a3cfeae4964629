// Nonmetric SMACOF of several cues (cue_fusion.hpp): the isotonic fit
// against the min-max formula, layouts recovered through unknown monotone
// curves, a cue of noise outweighed, missing pairs, and bad arguments.
#include "bodyschema/cue_fusion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "bodyschema/error_measures.hpp"
#include "core/pair_statistics.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

// The isotonic fit from its definition (Barlow et al. 1972, the min-max
// formula): h_i = max over j <= i of min over k >= i of the weighted mean of
// values j..k. O(m^3).
std::vector<double> ReferenceIsotonic(const std::vector<double>& y, const std::vector<double>& w) {
  const size_t m = y.size();
  std::vector<double> h(m);
  for (size_t i = 0; i < m; ++i) {
    double best = -INFINITY;
    for (size_t j = 0; j <= i; ++j) {
      double lowest = INFINITY;
      for (size_t k = i; k < m; ++k) {
        double sum = 0.0, weight = 0.0;
        for (size_t l = j; l <= k; ++l) sum += w[l] * y[l], weight += w[l];
        lowest = std::min(lowest, sum / weight);
      }
      best = std::max(best, lowest);
    }
    h[i] = best;
  }
  return h;
}

TEST(IsotonicRegression, MatchesTheMinMaxFormulaOnRandomInputs) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> weight(0.1, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const size_t m = 1 + trial % 25;
    std::vector<double> y(m), w(m);
    for (size_t k = 0; k < m; ++k) {
      // a trend, noise, and now and then ties
      y[k] = trial % 3 == 0 ? std::round(gauss(rng)) : 0.1 * k + gauss(rng);
      w[k] = trial % 2 == 0 ? 1.0 : weight(rng);
    }
    const std::vector<double> fit = IsotonicRegression(y, w), expected = ReferenceIsotonic(y, w);
    ASSERT_EQ(fit.size(), m);
    for (size_t k = 0; k < m; ++k) EXPECT_NEAR(fit[k], expected[k], 1e-12) << trial << " " << k;
    EXPECT_TRUE(std::is_sorted(fit.begin(), fit.end())) << trial;
  }
}

TEST(IsotonicRegression, SortedInputIsKeptAndBadArgumentsAreRefused) {
  const std::vector<double> sorted = {-1.0, 0.0, 0.0, 2.5, 7.0}, ones(5, 1.0);
  EXPECT_EQ(IsotonicRegression(sorted, ones), sorted);
  // a reversed pair pools to its mean; a zero weight follows its pool
  EXPECT_EQ(IsotonicRegression(std::vector<double>{2.0, 0.0}, std::vector<double>{1.0, 1.0}),
            (std::vector<double>{1.0, 1.0}));
  EXPECT_EQ(IsotonicRegression(std::vector<double>{2.0, 0.0}, std::vector<double>{1.0, 0.0}),
            (std::vector<double>{2.0, 2.0}));
  EXPECT_THROW(IsotonicRegression(sorted, std::vector<double>(4, 1.0)), std::invalid_argument);
  EXPECT_THROW(IsotonicRegression(sorted, std::vector<double>{1, 1, -1, 1, 1}),
               std::invalid_argument);
  EXPECT_THROW(IsotonicRegression(sorted, std::vector<double>{1, 1, NAN, 1, 1}),
               std::invalid_argument);
}

// A cue of the layout's distances through `curve`, every pair known unless
// `keep` says no.
template <typename Curve, typename Keep>
Dissimilarities CueOf(const Matrix& layout, Curve curve, Keep keep) {
  const int n = layout.rows;
  Dissimilarities d = internal::NoneKnown(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double d2 = 0.0;
      for (int c = 0; c < layout.cols; ++c) {
        d2 += (layout(i, c) - layout(j, c)) * (layout(i, c) - layout(j, c));
      }
      if (i == j || !keep(std::sqrt(d2))) continue;
      d.values(i, j) = curve(std::sqrt(d2));
      d.weights[static_cast<size_t>(i) * n + j] = 1.0;
      d.known[static_cast<size_t>(i) * n + j] = 1;
    }
  }
  return d;
}

// The layout, each coordinate moved by up to `amount` (a start near it).
Matrix Jittered(const Matrix& layout, double amount, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  Matrix start = layout;
  for (double& v : start.data) v += u(rng);
  return start;
}

auto every = [](double) { return true; };

TEST(FuseCues, RecoversALayoutThroughAnUnknownMonotoneCurve) {
  // the cue saturates like a signal similarity: classical MDS of it bends
  // the layout; the order of the pairs alone pins it
  const Matrix layout = testing::RandomLayout(20, 2, 7);
  const Dissimilarities cue = CueOf(
      layout, [](double d) { return 1.0 - std::exp(-d); }, every);
  CueFusionReport report;
  const MappingResult result = FuseCues({&cue, 1}, Jittered(layout, 0.3, 8), 2,
                                        {.max_iterations = 2000, .tolerance = 1e-10}, &report);
  ASSERT_EQ(result.status, MappingStatus::kOk) << result.message;
  EXPECT_LT(report.cue_stress[0], 1e-6);
  EXPECT_LT(ProcrustesError(layout, result.positions), 0.01);
}

TEST(FuseCues, ACueOfNoiseIsOutweighed) {
  const Matrix layout = testing::RandomLayout(16, 2, 11);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Dissimilarities good = CueOf(
      layout, [](double d) { return d * d + 0.3; }, every);
  Dissimilarities noise = CueOf(
      layout, [&](double) { return u(rng); }, every);
  const Dissimilarities cues[] = {good, noise};
  const Matrix start = Jittered(layout, 0.4, 13);
  CueFusionReport report;
  const MappingResult fused = FuseCues(cues, start, 2, {}, &report);
  ASSERT_EQ(fused.status, MappingStatus::kOk) << fused.message;
  EXPECT_GT(report.cue_weight[0], 3.0 * report.cue_weight[1]);
  EXPECT_LT(report.cue_stress[0], report.cue_stress[1]);
  // with equal weights the noise pulls the layout further off
  const MappingResult equal = FuseCues(cues, start, 2, {.adapt_weights = false});
  EXPECT_LT(ProcrustesError(layout, fused.positions), 0.05);
  EXPECT_LT(ProcrustesError(layout, fused.positions), ProcrustesError(layout, equal.positions));
  // and so with a line per cue, of a cue that is a line (the noise's is flat, or nearly)
  const Dissimilarities line_cues[] = {CueOf(
                                           layout, [](double d) { return 2.0 * d + 0.3; }, every),
                                       noise};
  const MappingResult lines =
      FuseCues(line_cues, start, 2,
               {.transforms = {CueTransform::kInterval, CueTransform::kInterval}}, &report);
  ASSERT_EQ(lines.status, MappingStatus::kOk) << lines.message;
  EXPECT_GT(report.cue_weight[0], 3.0 * report.cue_weight[1]);
  EXPECT_LT(ProcrustesError(layout, lines.positions), 0.05);
}

TEST(FuseCues, CuesThatKnowDifferentPairsMakeOneLayout) {
  // near pairs from one cue, far ones from another, each its own curve
  const Matrix layout = testing::RandomLayout(18, 2, 21);
  const Dissimilarities near = CueOf(
      layout, [](double d) { return std::sqrt(d); }, [](double d) { return d < 1.0; });
  const Dissimilarities far = CueOf(
      layout, [](double d) { return 10.0 * d - 5.0; }, [](double d) { return d >= 0.8; });
  const Dissimilarities cues[] = {near, far};
  const MappingResult result = FuseCues(cues, Jittered(layout, 0.3, 22), 2);
  ASSERT_EQ(result.status, MappingStatus::kOk) << result.message;
  EXPECT_LT(ProcrustesError(layout, result.positions), 0.02);
}

TEST(FuseCues, LinesPinAFewSensorsWhereTheOrderOfTheirPairsDoesNot) {
  // 8 sensors, 28 pairs: many layouts keep every pair's order, so the
  // ordinal fit stays near its start; lines with offsets (a lag's, a
  // similarity's) pin the layout
  std::mt19937_64 rng(61);
  std::normal_distribution<double> gauss;
  double ordinal_error = 0.0, interval_error = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    const Matrix layout = testing::RandomLayout(8, 2, 62 + trial);
    const Dissimilarities lags = CueOf(
        layout, [&](double d) { return 0.5 + d + 0.02 * gauss(rng); }, every);
    const Dissimilarities similarity = CueOf(
        layout, [&](double d) { return 0.2 + 3.0 * d + 0.06 * gauss(rng); }, every);
    const Dissimilarities cues[] = {lags, similarity};
    const Matrix start = Jittered(layout, 0.4, 72 + trial);
    const MappingResult ordinal = FuseCues(cues, start, 2);
    const MappingResult interval = FuseCues(
        cues, start, 2, {.transforms = {CueTransform::kInterval, CueTransform::kInterval}});
    ASSERT_EQ(interval.status, MappingStatus::kOk) << interval.message;
    ordinal_error += ProcrustesError(layout, ordinal.positions) / 10.0;
    interval_error += ProcrustesError(layout, interval.positions) / 10.0;
  }
  EXPECT_LT(interval_error, 0.03);
  EXPECT_LT(interval_error, 0.5 * ordinal_error) << ordinal_error;
}

TEST(FuseCues, UnmeasuredSensorsSitAtTheOriginAndTooFewAreSaid) {
  const Matrix layout = testing::RandomLayout(8, 2, 31);
  const Dissimilarities cue = CueOf(
      layout, [](double d) { return d; }, every);
  Dissimilarities gap = cue;
  for (int j = 0; j < 8; ++j) gap.known[3 * 8 + j] = gap.known[j * 8 + 3] = 0;
  const MappingResult result = FuseCues({&gap, 1}, layout, 2);
  ASSERT_EQ(result.status, MappingStatus::kOk) << result.message;
  EXPECT_EQ(result.unmeasured_sensors, std::vector<int>{3});
  EXPECT_EQ(result.positions(3, 0), 0.0);
  EXPECT_EQ(result.positions(3, 1), 0.0);
  Dissimilarities none = cue;
  std::fill(none.known.begin(), none.known.end(), 0);
  EXPECT_EQ(FuseCues({&none, 1}, layout, 2).status, MappingStatus::kNotEnoughData);
  // the same inputs give the same bits
  EXPECT_EQ(FuseCues({&gap, 1}, layout, 2).positions.data, result.positions.data);
}

TEST(FuseCues, BadArgumentsAreRefused) {
  const Matrix layout = testing::RandomLayout(6, 2, 41);
  const Dissimilarities cue = CueOf(
      layout, [](double d) { return d; }, every);
  EXPECT_THROW(FuseCues({}, layout, 2), std::invalid_argument);
  EXPECT_THROW(FuseCues({&cue, 1}, Matrix(5, 2), 2), std::invalid_argument);
  EXPECT_THROW(FuseCues({&cue, 1}, layout, 3), std::invalid_argument);
  const Dissimilarities other = CueOf(
      testing::RandomLayout(7, 2, 1), [](double d) { return d; }, every);
  const Dissimilarities mixed[] = {cue, other};
  EXPECT_THROW(FuseCues(mixed, layout, 2), std::invalid_argument);
  // a transform per cue, or none
  EXPECT_THROW(FuseCues({&cue, 1}, layout, 2,
                        {.transforms = {CueTransform::kInterval, CueTransform::kOrdinal}}),
               std::invalid_argument);
  Matrix bad = layout;
  bad(0, 0) = NAN;
  EXPECT_THROW(FuseCues({&cue, 1}, bad, 2), std::invalid_argument);
}

TEST(ScaleToFit, PutsALayoutInTheCuesUnit) {
  const Matrix layout = testing::RandomLayout(9, 3, 51);
  const Dissimilarities doubled = CueOf(
      layout, [](double d) { return 2.0 * d; }, every);
  Matrix scaled = layout;
  ScaleToFit(doubled, &scaled);
  for (size_t k = 0; k < scaled.data.size(); ++k) {
    EXPECT_NEAR(scaled.data[k], 2.0 * layout.data[k], 1e-12);
  }
  Dissimilarities none = doubled;
  std::fill(none.known.begin(), none.known.end(), 0);
  Matrix kept = layout;
  ScaleToFit(none, &kept);
  EXPECT_EQ(kept.data, layout.data);
}

}  // namespace
}  // namespace bodyschema
