// `--model auto`'s choice: each kind of table gets the model it was made
// with, tables no model fits get the pairwise statistics, and the scores
// match a plain recomputation from the fits.
#include "bodyschema/arrival_model_choice.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/arrival_events.hpp"
#include "support/plane_wave_reference.hpp"

namespace bodyschema {
namespace {

using testing::EventNoise;
using testing::EventSet;
using testing::RigidRmsError;

constexpr EventNoise kFaults{0.0, 0.15, 0.01, 0.0};  // sigma and wild scale set per kind

struct Table {
  EventSet set;
  int dim;
  double speed;
};

// Small tables of each kind: 15% of the cells missing, 1% wild.
Table MakeTable(const std::string& kind, unsigned seed) {
  std::mt19937_64 rng(seed);
  EventNoise noise = kFaults;
  if (kind == "ball" || kind == "disc") {
    const int dim = kind == "ball" ? 3 : 2;
    noise.sigma = 2e-5, noise.wild_scale = 5e-3;
    return {testing::FarFieldEvents(testing::BallLayout(14, dim, 0.15, rng), 150, 343.0, noise,
                                    seed + 50),
            dim, 343.0};
  }
  if (kind == "room") {
    noise.sigma = 2e-5, noise.wild_scale = 5e-3;
    return {testing::RoomEvents(testing::BallLayout(12, 3, 0.25, rng), 40, 343.0, noise, seed + 50),
            3, 343.0};
  }
  noise.sigma = 2e-4, noise.wild_scale = 0.05;
  const Matrix layout = testing::UniformLayout(16, 2, 0.2, rng);
  if (kind == "skin")
    return {testing::SkinEvents(layout, 150, 0.2, 20.0, noise, seed + 50), 2, 20.0};
  if (kind == "strokes")
    return {testing::StrokeEvents(layout, 150, 20.0, noise, seed + 50), 2, 20.0};
  // times that say nothing of the layout
  EventSet set = testing::SkinEvents(layout, 150, 0.2, 20.0, noise, seed + 50);
  std::uniform_real_distribution<double> anything(0.0, 0.01);
  for (double& t : set.times.data) {
    if (!std::isnan(t)) t = std::floor(t) + anything(rng);
  }
  return {set, 2, 20.0};
}

// A room's claps 1-3 m from a 0.25 m array are nearly plane waves: there
// either model may win, and the chosen one's error is within 1.25x the other's.
// (Long: 18 tables, 8 s; the command's tests run the choice under the sanitizers.)
TEST(ArrivalModelChoiceLong, EachKindOfTableGetsTheModelItWasMadeWith) {
  const std::pair<const char*, ArrivalModelKind> kinds[] = {
      {"ball", ArrivalModelKind::kFarField},    {"disc", ArrivalModelKind::kFarField},
      {"room", ArrivalModelKind::kPointSource}, {"skin", ArrivalModelKind::kPointSource},
      {"strokes", ArrivalModelKind::kPairwise}, {"random", ArrivalModelKind::kPairwise}};
  for (const auto& [kind, expected] : kinds) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Table table = MakeTable(kind, seed);
      const ArrivalModelChoice choice = ChooseArrivalModel(table.set.times, table.dim, table.speed);
      if (std::string(kind) == "room" && choice.model == ArrivalModelKind::kFarField) {
        const double far = RigidRmsError(table.set.layout, choice.far_field_fit.positions);
        const double point = RigidRmsError(table.set.layout, choice.point_source_fit.positions);
        EXPECT_LE(far, 1.25 * point) << "room seed " << seed << ": " << choice.reason;
        continue;
      }
      EXPECT_EQ(choice.model, expected) << kind << " seed " << seed << ": " << choice.reason;
      const std::string name = EnumNameOf(kArrivalModelKindNames, choice.model);
      if (expected == ArrivalModelKind::kPairwise) {
        EXPECT_EQ(choice.reason.rfind("neither model fits", 0), 0u) << choice.reason;
      } else {
        EXPECT_EQ(choice.reason.rfind(name + " (", 0), 0u) << choice.reason;
      }
      EXPECT_NE(choice.reason.find("far-field"), std::string::npos);
      EXPECT_NE(choice.reason.find("point-source"), std::string::npos);
    }
  }
}

// The reference: residuals from the fit's own positions, directions or
// sources, each event's median removed with a full sort.
double SortedMedian(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

struct ReferenceScore {
  double share, correlation, trend;
};

template <typename TravelTime>
ReferenceScore Recompute(const Matrix& times, const Matrix& positions,
                         const std::vector<uint8_t>& used, TravelTime travel) {
  const int n = times.rows, m = times.cols;
  Matrix residual(n, m, std::nan("")), centred(n, m, std::nan(""));
  std::vector<double> all_residuals, all_centred;
  for (int k = 0; k < m; ++k) {
    if (!used[k]) continue;
    std::vector<double> r, c;
    for (int i = 0; i < n; ++i) {
      if (std::isnan(times(i, k))) continue;
      r.push_back(times(i, k) - travel(i, k));
      c.push_back(times(i, k));
    }
    const double r_median = SortedMedian(r), c_median = SortedMedian(c);
    for (int i = 0; i < n; ++i) {
      if (std::isnan(times(i, k))) continue;
      residual(i, k) = times(i, k) - travel(i, k) - r_median;
      centred(i, k) = times(i, k) - c_median;
      all_residuals.push_back(std::abs(residual(i, k)));
      all_centred.push_back(std::abs(centred(i, k)));
    }
  }
  const double sigma = 1.4826 * SortedMedian(all_residuals);
  auto usable = [&](int i, int k) {
    return !std::isnan(residual(i, k)) && std::abs(residual(i, k)) <= 4 * sigma;
  };
  double cross = 0.0, own = 0.0, theirs = 0.0;
  for (int i = 0; i < n; ++i) {
    int nearest = -1;
    double best = 1e300;
    for (int j = 0; j < n; ++j) {
      double d2 = 0.0;
      for (int c = 0; c < positions.cols; ++c) d2 += std::pow(positions(i, c) - positions(j, c), 2);
      if (j != i && d2 < best) best = d2, nearest = j;
    }
    for (int k = 0; k < m; ++k) {
      if (!usable(i, k) || !usable(nearest, k)) continue;
      cross += residual(i, k) * residual(nearest, k);
      own += residual(i, k) * residual(i, k);
      theirs += residual(nearest, k) * residual(nearest, k);
    }
  }
  // each event's regression on [1, p] by its normal equations
  double explained = 0.0, left = 0.0, explained_dof = 0.0, left_dof = 0.0;
  const int d = positions.cols;
  for (int k = 0; k < m; ++k) {
    std::vector<int> rows;
    for (int i = 0; i < n; ++i) {
      if (!std::isnan(residual(i, k)) && std::abs(residual(i, k)) <= 4 * sigma) rows.push_back(i);
    }
    if (static_cast<int>(rows.size()) < d + 3) continue;
    Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(d + 1, d + 1);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(d + 1);
    double mean = 0.0;
    for (int i : rows) {
      Eigen::VectorXd x(d + 1);
      x(0) = 1.0;
      for (int c = 0; c < d; ++c) x(c + 1) = positions(i, c);
      normal += x * x.transpose();
      rhs += x * residual(i, k);
      mean += residual(i, k) / rows.size();
    }
    const Eigen::VectorXd beta = normal.ldlt().solve(rhs);
    double total = 0.0, rest = 0.0;
    for (int i : rows) {
      double predicted = beta(0);
      for (int c = 0; c < d; ++c) predicted += beta(c + 1) * positions(i, c);
      total += std::pow(residual(i, k) - mean, 2);
      rest += std::pow(residual(i, k) - predicted, 2);
    }
    explained += total - rest, left += rest;
    explained_dof += d, left_dof += rows.size() - d - 1;
  }
  return {sigma / (1.4826 * SortedMedian(all_centred)), cross / std::sqrt(own * theirs),
          (explained / explained_dof) / (left / left_dof)};
}

// (Long: 34 s under ASan; the ordinary build runs it.)
TEST(ArrivalModelChoiceLong, ScoresMatchAPlainRecomputationFromTheFits) {
  for (const char* kind : {"room", "skin"}) {
    const Table table = MakeTable(kind, 4);
    const ArrivalModelChoice choice = ChooseArrivalModel(table.set.times, table.dim, table.speed);
    ASSERT_TRUE(choice.far_field.fitted && choice.point_source.fitted) << choice.reason;
    ASSERT_TRUE(choice.far_field_fit.unmeasured_sensors.empty());
    ASSERT_TRUE(choice.point_source_fit.unmeasured_sensors.empty());
    const FarFieldResult& far = choice.far_field_fit;
    const ReferenceScore far_reference =
        Recompute(table.set.times, far.positions, far.event_used, [&](int i, int k) {
          double along = 0.0;
          for (int c = 0; c < table.dim; ++c) along += far.positions(i, c) * far.directions(k, c);
          return along / table.speed;
        });
    const PointSourceResult& point = choice.point_source_fit;
    const ReferenceScore point_reference =
        Recompute(table.set.times, point.positions, point.event_used, [&](int i, int k) {
          double squared = 0.0, along = 0.0;
          for (int c = 0; c < table.dim; ++c) {
            squared += std::pow(point.positions(i, c) - point.sources(k, c), 2);
            along += point.positions(i, c) * point.source_directions(k, c);
          }
          return (point.source_far[k] ? -along : std::sqrt(squared)) / table.speed;
        });
    EXPECT_NEAR(choice.far_field.residual_share, far_reference.share, 1e-9) << kind;
    EXPECT_NEAR(choice.far_field.position_trend, far_reference.trend, 1e-9 * far_reference.trend)
        << kind;
    EXPECT_NEAR(choice.point_source.residual_share, point_reference.share, 1e-9) << kind;
    EXPECT_NEAR(choice.far_field.neighbour_correlation, far_reference.correlation, 1e-9) << kind;
    EXPECT_NEAR(choice.point_source.neighbour_correlation, point_reference.correlation, 1e-9)
        << kind;
    EXPECT_NEAR(choice.point_source.position_trend, point_reference.trend,
                1e-9 * point_reference.trend)
        << kind;
    // the model the table was made with leaves the smaller residual
    EXPECT_LT(choice.point_source.residual_share, choice.far_field.residual_share) << kind;
  }
}

TEST(ArrivalModelChoice, OneDimensionTriesThePlaneWavesOnlyAndABadDimThrows) {
  std::mt19937_64 rng(5);
  EventNoise noise = kFaults;
  noise.sigma = 2e-5, noise.wild_scale = 5e-3;
  const EventSet line =
      testing::FarFieldEvents(testing::BallLayout(10, 1, 0.15, rng), 60, 343.0, noise, 6);
  const ArrivalModelChoice choice = ChooseArrivalModel(line.times, 1, 343.0);
  EXPECT_EQ(choice.model, ArrivalModelKind::kFarField) << choice.reason;
  EXPECT_FALSE(choice.point_source.fitted);
  EXPECT_NE(choice.reason.find("point-source refused (point sources need dim 2 or 3)"),
            std::string::npos)
      << choice.reason;
  // a table no plane wave along a line fits: both refused, each saying why
  Matrix three(3, 5);
  three.data = {0, 1, 1, 0.5, 0.1, 1, 0, 1, 1, 0.3, 1, 1, 0, 0.2, 0.9};  // sensors x events
  const ArrivalModelChoice neither = ChooseArrivalModel(three, 1, 1.0);
  EXPECT_EQ(neither.model, ArrivalModelKind::kPairwise);
  EXPECT_EQ(neither.reason,
            "neither model fits: both refused the table; far-field refused (the events do not "
            "fit plane waves along a line (the array is not 1D); try --dim 2 or 3); point-source "
            "refused (point sources need dim 2 or 3)");
  EXPECT_THROW(ChooseArrivalModel(line.times, 4, 343.0), std::invalid_argument);
  EXPECT_THROW(ChooseArrivalModel(line.times, 1, 0.0), std::invalid_argument);
}

// Times on a coarse clock (ticks of half the array's travel time): many
// cells tie with their event's median. Both models fit, and the scores and
// the reason stay finite.
TEST(ArrivalModelChoice, TimesOnACoarseClockGiveFiniteScores) {
  std::mt19937_64 rng(8);
  EventNoise noise = kFaults;
  noise.wild = 0.0;
  const EventSet set =
      testing::FarFieldEvents(testing::BallLayout(10, 2, 0.15, rng), 80, 343.0, noise, 9);
  Matrix coarse = set.times;
  for (double& t : coarse.data) {
    if (!std::isnan(t)) t = std::round(t / 2e-4) * 2e-4;  // 0.2 ms ticks, 0.9 ms across
  }
  const ArrivalModelChoice choice = ChooseArrivalModel(coarse, 2, 343.0);
  ASSERT_TRUE(choice.far_field.fitted && choice.point_source.fitted) << choice.reason;
  for (const ArrivalModelScore* score : {&choice.far_field, &choice.point_source}) {
    EXPECT_TRUE(std::isfinite(score->residual_share));
    EXPECT_TRUE(std::isfinite(score->neighbour_correlation));
    EXPECT_TRUE(std::isfinite(score->position_trend));
    EXPECT_TRUE(std::isfinite(score->criterion));
  }
  EXPECT_FALSE(std::regex_search(choice.reason, std::regex("\\b(nan|inf)\\b"))) << choice.reason;
}

}  // namespace
}  // namespace bodyschema
