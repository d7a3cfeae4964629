// Isomap against a slow reference (the neighbour graph built by its
// definition, Floyd-Warshall), and on what it is for: a curved layout that
// only near pairs describe.
#include "bodyschema/isomap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/mds.hpp"

namespace bodyschema {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Dissimilarities FromMatrix(const Matrix& values, const std::vector<uint8_t>& known) {
  Dissimilarities d;
  d.num_sensors = values.rows;
  d.values = values;
  d.known = known;
  d.weights.assign(known.size(), 0.0);
  for (size_t k = 0; k < known.size(); ++k) d.weights[k] = known[k] ? 1.0 : 0.0;
  return d;
}

Dissimilarities Euclidean(const Matrix& points) {
  const int n = points.rows;
  Matrix values(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double sum = 0.0;
      for (int c = 0; c < points.cols; ++c) sum += std::pow(points(i, c) - points(j, c), 2);
      values(i, j) = std::sqrt(sum);
    }
  }
  std::vector<uint8_t> known(static_cast<size_t>(n) * n, 1);
  for (int i = 0; i < n; ++i) known[static_cast<size_t>(i) * n + i] = 0;
  return FromMatrix(values, known);
}

// By the definition: sensor i's k nearest known pairs (value, then index),
// a link if either end chose it, the groups joined by their shortest known
// pairs one at a time, then Floyd-Warshall.
Matrix ReferenceGeodesics(const Dissimilarities& d, int k) {
  const int n = d.num_sensors;
  auto known = [&](int i, int j) { return i != j && d.is_known(i, j); };
  Matrix g(n, n);
  std::fill(g.data.begin(), g.data.end(), kInf);
  for (int i = 0; i < n; ++i) {
    g(i, i) = 0.0;
    std::vector<std::pair<double, int>> near;
    for (int j = 0; j < n; ++j) {
      if (known(i, j)) near.push_back({d.values(i, j), j});
    }
    std::sort(near.begin(), near.end());
    for (int c = 0; c < k && c < static_cast<int>(near.size()); ++c) {
      g(i, near[c].second) = g(near[c].second, i) = near[c].first;
    }
  }
  auto group = [&](const Matrix& links) {  // each sensor's group: the lowest index it reaches
    std::vector<int> label(n);
    for (int i = 0; i < n; ++i) label[i] = i;
    for (bool changed = true; changed;) {
      changed = false;
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          if (std::isfinite(links(i, j)) && label[j] < label[i]) label[i] = label[j], changed = true;
        }
      }
    }
    return label;
  };
  for (;;) {
    const std::vector<int> label = group(g);
    double best = kInf;
    int bi = -1, bj = -1;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (known(i, j) && label[i] != label[j] && d.values(i, j) < best) {
          best = d.values(i, j), bi = i, bj = j;
        }
      }
    }
    if (bi < 0) break;
    g(bi, bj) = g(bj, bi) = best;
  }
  for (int m = 0; m < n; ++m) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) g(i, j) = std::min(g(i, j), g(i, m) + g(m, j));
    }
  }
  return g;
}

TEST(Isomap, GeodesicsMatchTheSlowReferenceOnRandomInputs) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> value(0.1, 3.0), unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 14);
    const double missing = unit(rng) * 0.8;
    Matrix values(n, n);
    std::vector<uint8_t> known(static_cast<size_t>(n) * n, 0);
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        values(i, j) = values(j, i) = value(rng);
        known[i * n + j] = known[j * n + i] = unit(rng) >= missing;
      }
    }
    const int k = 1 + static_cast<int>(rng() % n);
    const Dissimilarities d = FromMatrix(values, known);
    int measured = 0;
    for (int i = 0; i < n; ++i) {
      bool any = false;
      for (int j = 0; j < n; ++j) any = any || (i != j && d.is_known(i, j));
      measured += any;
    }
    const Matrix fast = GeodesicDistances(d, k);
    const Matrix slow = ReferenceGeodesics(d, IsomapNeighbours(k, measured));
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (std::isinf(slow(i, j))) {
          EXPECT_TRUE(std::isinf(fast(i, j))) << trial << " " << i << " " << j;
        } else {
          EXPECT_NEAR(fast(i, j), slow(i, j), 1e-12 * (1.0 + slow(i, j))) << trial;
        }
      }
    }
  }
}

TEST(Isomap, UnrollsAnArcThatClassicalMdsFolds) {
  // 30 sensors on three quarters of a circle: along the arc they are a line
  const int n = 30;
  Matrix arc(n, 2), line(n, 1);
  for (int i = 0; i < n; ++i) {
    const double angle = 1.5 * std::numbers::pi * i / (n - 1);
    arc(i, 0) = std::cos(angle);
    arc(i, 1) = std::sin(angle);
    line(i, 0) = angle;
  }
  const MappingResult isomap = Isomap(Euclidean(arc), 1, 2);
  ASSERT_EQ(isomap.status, MappingStatus::kOk);
  EXPECT_LT(ProcrustesError(line, isomap.positions), 0.01);
  const MappingResult mds = ClassicalMds(Euclidean(arc).values, 1);
  EXPECT_GT(ProcrustesError(line, mds.positions), 0.2);
}

TEST(Isomap, GroupsNoPairJoinsAreStillPlacedAndUnmeasuredSensorsSitAtTheOrigin) {
  // sensors 0-2 and 3-5 known among themselves only, sensor 6 never
  const int n = 7;
  Matrix values(n, n);
  std::vector<uint8_t> known(n * n, 0);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      if (i != j && (i < 3) == (j < 3)) {
        values(i, j) = 1.0 + 0.1 * std::abs(i - j);
        known[i * n + j] = 1;
      }
    }
  }
  const Dissimilarities d = FromMatrix(values, known);
  EXPECT_TRUE(std::isinf(GeodesicDistances(d, 2)(0, 4)));
  const MappingResult apart = Isomap(d, 2, 2);
  ASSERT_EQ(apart.status, MappingStatus::kOk);
  EXPECT_EQ(apart.unmeasured_sensors, std::vector<int>{6});
  EXPECT_EQ(apart.positions(6, 0), 0.0);
  EXPECT_EQ(apart.positions(6, 1), 0.0);
  for (double v : apart.positions.data) EXPECT_TRUE(std::isfinite(v));
  // one known pair across joins the groups through it, however long
  Dissimilarities joined = d;
  joined.values(2, 3) = joined.values(3, 2) = 5.0;
  joined.known[2 * n + 3] = joined.known[3 * n + 2] = 1;
  EXPECT_DOUBLE_EQ(GeodesicDistances(joined, 2)(0, 4), 1.2 + 5.0 + 1.1);
  EXPECT_EQ(Isomap(joined, 2, 2).status, MappingStatus::kOk);
}

TEST(Isomap, TooFewSensorsAndBadArgumentsAreSaid) {
  Matrix values(3, 3);
  const Dissimilarities none = FromMatrix(values, std::vector<uint8_t>(9, 0));
  EXPECT_EQ(Isomap(none, 2, 0).status, MappingStatus::kNotEnoughData);
  EXPECT_THROW(Isomap(none, 2, -1), std::invalid_argument);
  EXPECT_THROW(Isomap(none, 0, 1), std::invalid_argument);
  EXPECT_EQ(IsomapNeighbours(0, 30), 8);
  EXPECT_EQ(IsomapNeighbours(0, 5), 4);
  EXPECT_EQ(IsomapNeighbours(12, 30), 12);
}

}  // namespace
}  // namespace bodyschema
