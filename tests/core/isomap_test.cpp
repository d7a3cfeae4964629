// Isomap against a slow reference (the neighbour graph built by its
// definition, Floyd-Warshall), and on what it is for: a curved layout that
// only near pairs describe.
#include "bodyschema/isomap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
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
// a link if either end chose it (mutual: both), the groups joined by their
// shortest known pairs one at a time, then Floyd-Warshall.
Matrix ReferenceGeodesics(const Dissimilarities& d, int k, bool mutual = false) {
  const int n = d.num_sensors;
  auto known = [&](int i, int j) { return i != j && d.is_known(i, j); };
  std::vector<std::vector<bool>> chose(n, std::vector<bool>(n, false));
  for (int i = 0; i < n; ++i) {
    std::vector<std::pair<double, int>> near;
    for (int j = 0; j < n; ++j) {
      if (known(i, j)) near.push_back({d.values(i, j), j});
    }
    std::sort(near.begin(), near.end());
    for (int c = 0; c < k && c < static_cast<int>(near.size()); ++c)
      chose[i][near[c].second] = true;
  }
  Matrix g(n, n);
  std::fill(g.data.begin(), g.data.end(), kInf);
  for (int i = 0; i < n; ++i) {
    g(i, i) = 0.0;
    for (int j = 0; j < n; ++j) {
      if (mutual ? chose[i][j] && chose[j][i] : chose[i][j] || chose[j][i])
        g(i, j) = d.values(i, j);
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

Dissimilarities RandomDissimilarities(std::mt19937_64& rng, int n, double missing) {
  std::uniform_real_distribution<double> value(0.1, 3.0), unit(0.0, 1.0);
  Matrix values(n, n);
  std::vector<uint8_t> known(static_cast<size_t>(n) * n, 0);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      values(i, j) = values(j, i) = value(rng);
      known[i * n + j] = known[j * n + i] = unit(rng) >= missing;
    }
  }
  return FromMatrix(values, known);
}

// The sensors with a known pair, in order.
std::vector<int> MeasuredSensors(const Dissimilarities& d) {
  std::vector<int> measured;
  for (int i = 0; i < d.num_sensors; ++i) {
    bool any = false;
    for (int j = 0; j < d.num_sensors; ++j) any = any || (i != j && d.is_known(i, j));
    if (any) measured.push_back(i);
  }
  return measured;
}

int Measured(const Dissimilarities& d) { return static_cast<int>(MeasuredSensors(d).size()); }

// 1 - r^2 of the geodesics against the distances of their classical MDS
// layout, by two-pass means (the reachable pairs of the measured sensors).
double ReferenceResidualVariance(const Dissimilarities& d, const Matrix& g, int dim) {
  const std::vector<int> active = MeasuredSensors(d);
  const int m = static_cast<int>(active.size());
  double largest = 0.0;
  for (int a : active) {
    for (int b : active) {
      if (std::isfinite(g(a, b))) largest = std::max(largest, g(a, b));
    }
  }
  Matrix reduced(m, m);
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      reduced(a, b) =
          std::isfinite(g(active[a], active[b])) ? g(active[a], active[b]) : 1.5 * largest;
    }
  }
  const Matrix layout = ClassicalMds(reduced, dim).positions;
  std::vector<double> xs, ys;
  for (int a = 0; a < m; ++a) {
    for (int b = a + 1; b < m; ++b) {
      if (!std::isfinite(g(active[a], active[b]))) continue;
      double sum = 0.0;
      for (int c = 0; c < dim; ++c) sum += std::pow(layout(a, c) - layout(b, c), 2);
      xs.push_back(g(active[a], active[b]));
      ys.push_back(std::sqrt(sum));
    }
  }
  const double mx = std::accumulate(xs.begin(), xs.end(), 0.0) / xs.size();
  const double my = std::accumulate(ys.begin(), ys.end(), 0.0) / ys.size();
  double vx = 0, vy = 0, cxy = 0;
  for (size_t p = 0; p < xs.size(); ++p) {
    vx += (xs[p] - mx) * (xs[p] - mx), vy += (ys[p] - my) * (ys[p] - my);
    cxy += (xs[p] - mx) * (ys[p] - my);
  }
  return xs.size() < 2 || !(vx > 0 && vy > 0) ? 1.0 : 1.0 - cxy * cxy / (vx * vy);
}

TEST(Isomap, TheChosenGraphMatchesTheSlowReferenceOnRandomInputs) {
  std::mt19937_64 rng(23);
  const NeighbourGraph candidates[] = {{8, false}, {4, true},  {5, true}, {6, true},
                                       {8, true},  {10, true}, {12, true}};
  int chose_mutual = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 3 + static_cast<int>(rng() % 42);
    const int dim = 1 + static_cast<int>(rng() % 2);
    const Dissimilarities d = RandomDissimilarities(rng, n, 0.3 * (trial % 3));
    const int m = Measured(d);
    if (m < 3) continue;
    // every candidate's residual variance, each of them by its definition
    double least = kInf;
    std::vector<double> residual;
    for (NeighbourGraph c : candidates) {
      if (c.mutual && 4 * c.neighbours > m) {  // not local among so few
        residual.push_back(kInf);
        continue;
      }
      residual.push_back(ReferenceResidualVariance(
          d, ReferenceGeodesics(d, std::min(c.neighbours, m - 1), c.mutual), dim));
      least = std::min(least, residual.back());
    }
    const NeighbourGraph chosen = ChooseNeighbourGraph(d, dim, 0);
    chose_mutual += chosen.mutual;
    // the chosen one is the least, up to rounding between equal graphs
    const auto at =
        std::find_if(std::begin(candidates), std::end(candidates), [&](NeighbourGraph c) {
          return c.mutual == chosen.mutual && std::min(c.neighbours, m - 1) == chosen.neighbours;
        });
    if (m < 16) {
      EXPECT_EQ(chosen, (NeighbourGraph{std::min(8, m - 1), false})) << trial;
    }
    ASSERT_NE(at, std::end(candidates)) << trial;
    EXPECT_NEAR(residual[at - std::begin(candidates)], least, 1e-9) << trial;
    // and its geodesics are the reference's
    const Matrix fast = GeodesicDistances(d, chosen);
    const Matrix slow = ReferenceGeodesics(d, chosen.neighbours, chosen.mutual);
    for (size_t k = 0; k < fast.data.size(); ++k) {
      EXPECT_TRUE(std::isinf(slow.data[k])
                      ? std::isinf(fast.data[k])
                      : std::abs(fast.data[k] - slow.data[k]) <= 1e-12 * (1 + slow.data[k]))
          << trial;
    }
    // a number of neighbours given is taken as it is, either end
    EXPECT_EQ(ChooseNeighbourGraph(d, dim, 3), (NeighbourGraph{std::min(3, m - 1), false}));
  }
  EXPECT_GT(chose_mutual, 0);  // the random cases exercise both kinds
}

// A sheet of side x side sensors whose dissimilarity saturates with distance
// (a signal similarity's), and six far pairs, each of a sensor on the border
// and one inside, that look as alike as diagonal neighbours (two taxels
// touched at once by two fingers). Among a border sensor's 8 nearest, not
// among the inner one's: linked if either end chose them, they short-circuit
// the geodesics. Without them the candidate graphs give 0.03-0.11 on 20 x 20
// (the sheet's own distortion under a saturating cue). 24 x 24 is above the
// size where the choice measures the landmark form's residual variance.
TEST(Isomap, FarPairsThatLookNearDoNotFoldTheDefaultLayout) {
  for (const int side : {20, 24}) {
    const int n = side * side;
    Matrix sheet(n, 2);
    for (int i = 0; i < n; ++i) sheet(i, 0) = i % side, sheet(i, 1) = i / side;
    Dissimilarities d = Euclidean(sheet);
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, 0.005);
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        d.values(i, j) = d.values(j, i) =
            std::sqrt(1.0 - std::exp(-d.values(i, j) / 2.0)) + noise(rng);
      }
    }
    const double near_level = std::sqrt(1.0 - std::exp(-1.45 / 2.0));  // a diagonal's, about
    // (row, col) of each end: the first on the border
    const int far[][4] = {{0, 3, 12, 10}, {0, 10, 16, 10}, {0, 16, 14, 8},
                          {3, 0, 11, 16}, {7, 0, 15, 17},  {18, side - 1, 2, 4}};
    for (const auto& p : far) {
      const int i = p[0] * side + p[1], j = p[2] * side + p[3];
      d.values(i, j) = d.values(j, i) = near_level;
    }
    const MappingResult fixed = Isomap(d, 2, 8);
    const MappingResult chosen = Isomap(d, 2, 0);
    ASSERT_EQ(chosen.status, MappingStatus::kOk);
    ASSERT_TRUE(chosen.neighbour_graph.has_value());
    EXPECT_TRUE(chosen.neighbour_graph->mutual) << side;
    EXPECT_EQ(fixed.neighbour_graph, (NeighbourGraph{8, false}));
    EXPECT_GT(ProcrustesError(sheet, fixed.positions), 0.5) << side;    // 0.88, 0.72
    EXPECT_LT(ProcrustesError(sheet, chosen.positions), 0.06) << side;  // 0.048, 0.047
  }
}

TEST(Isomap, GeodesicsMatchTheSlowReferenceOnRandomInputs) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 14);
    const Dissimilarities d = RandomDissimilarities(rng, n, unit(rng) * 0.8);
    const NeighbourGraph graph{1 + static_cast<int>(rng() % n), trial % 2 == 1};
    const Matrix fast = GeodesicDistances(d, graph);
    const Matrix slow =
        ReferenceGeodesics(d, IsomapNeighbours(graph.neighbours, Measured(d)), graph.mutual);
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

// The form that takes the geodesics (the fused method finds them once for
// its start and its cue) gives the same map, bit for bit.
TEST(Isomap, GivenGeodesicsGiveTheSameMapAsFoundOnes) {
  std::mt19937_64 rng(19);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 4 + static_cast<int>(rng() % 12);
    const Dissimilarities d = RandomDissimilarities(rng, n, 0.2);
    const NeighbourGraph graph{1 + static_cast<int>(rng() % (n - 1)), trial % 2 == 1};
    const MappingResult found = Isomap(d, 2, graph);
    const MappingResult given = Isomap(d, 2, graph, GeodesicDistances(d, graph));
    EXPECT_EQ(given.status, found.status) << trial;
    EXPECT_EQ(given.positions.data, found.positions.data) << trial;
    EXPECT_EQ(given.unmeasured_sensors, found.unmeasured_sensors) << trial;
  }
  const Dissimilarities d = RandomDissimilarities(rng, 6, 0.0);
  EXPECT_THROW(Isomap(d, 2, NeighbourGraph{3, false}, Matrix(5, 5)), std::invalid_argument);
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
  EXPECT_TRUE(std::isinf(GeodesicDistances(d, NeighbourGraph{2})(0, 4)));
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
  EXPECT_DOUBLE_EQ(GeodesicDistances(joined, NeighbourGraph{2})(0, 4), 1.2 + 5.0 + 1.1);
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
