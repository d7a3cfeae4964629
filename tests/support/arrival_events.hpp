// Synthetic arrival-time events for tests: plane waves crossing an array (far
// field) and touches on a skin patch (near field), with timing noise,
// missing cells and wild values.
#ifndef BODYSCHEMA_TESTS_SUPPORT_ARRIVAL_EVENTS_HPP_
#define BODYSCHEMA_TESTS_SUPPORT_ARRIVAL_EVENTS_HPP_

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <sstream>
#include <string>

#include "bodyschema/format.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema::testing {

struct EventSet {
  Matrix layout;      // sensors x dim, the truth
  Matrix times;       // sensors x events; NaN = missing
  Matrix directions;  // events x dim (far field), else empty
  Matrix wild;        // sensors x events: 1 where a wild value was put
  Matrix sources;     // events x dim (point sources), else empty
  std::vector<double> emitted;  // events: emission times (point sources)
};

struct EventNoise {
  double sigma = 0.0;     // timing noise, time units
  double missing = 0.0;   // fraction of cells left empty
  double wild = 0.0;      // fraction of cells replaced by a wild value
  double wild_scale = 100.0;  // wild values: +- up to this many time units
};

inline Matrix UniformLayout(int n, int dim, double size, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, size);
  Matrix layout(n, dim);
  for (double& v : layout.data) v = u(rng);
  return layout;
}

inline void Spoil(EventSet& set, const EventNoise& noise, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  set.wild = Matrix(set.times.rows, set.times.cols);
  for (int i = 0; i < set.times.rows; ++i) {
    for (int k = 0; k < set.times.cols; ++k) {
      double& t = set.times(i, k);
      t += noise.sigma * gauss(rng);
      if (u(rng) < noise.wild) {
        t += noise.wild_scale * (2 * u(rng) - 1);
        set.wild(i, k) = 1;
      }
      if (u(rng) < noise.missing) t = std::numeric_limits<double>::quiet_NaN();
    }
  }
}

// Where plane waves come from: the whole circle (2D) or sphere (3D), the
// upper hemisphere, or a band within 20 degrees of the horizon (3D, as the
// Pyramic recordings' loudspeakers).
enum class DirectionSpread { kAll, kHemisphere, kHorizonBand };

// Plane waves from uniformly random directions of `spread`, speed `speed`,
// each event at a random time offset in [0, 10).
inline EventSet FarFieldEvents(const Matrix& layout, int events, double speed,
                               const EventNoise& noise, unsigned seed,
                               DirectionSpread spread = DirectionSpread::kAll) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> offset(0.0, 10.0), unit(-1.0, 1.0);
  const int n = layout.rows, d = layout.cols;
  EventSet set{layout, Matrix(n, events), Matrix(events, d), Matrix(), Matrix(), {}};
  for (int k = 0; k < events; ++k) {
    double norm = 0.0;
    for (int c = 0; c < d; ++c) norm += std::pow(set.directions(k, c) = gauss(rng), 2);
    for (int c = 0; c < d; ++c) set.directions(k, c) /= std::sqrt(norm);
    if (d == 3 && spread == DirectionSpread::kHemisphere) {
      set.directions(k, 2) = std::abs(set.directions(k, 2));
    }
    if (d == 3 && spread == DirectionSpread::kHorizonBand) {
      // uniform in azimuth, elevation uniform in +-20 degrees
      const double azimuth = std::atan2(set.directions(k, 1), set.directions(k, 0));
      const double elevation = unit(rng) * 20.0 * std::numbers::pi / 180.0;
      set.directions(k, 0) = std::cos(elevation) * std::cos(azimuth);
      set.directions(k, 1) = std::cos(elevation) * std::sin(azimuth);
      set.directions(k, 2) = std::sin(elevation);
    }
    const double o = offset(rng);
    for (int i = 0; i < n; ++i) {
      double along = 0.0;
      for (int c = 0; c < d; ++c) along += layout(i, c) * set.directions(k, c);
      set.times(i, k) = o + along / speed;
    }
  }
  Spoil(set, noise, rng);
  return set;
}

// n sensors uniformly in a ball (disc in 2D) of radius `radius` about the origin.
inline Matrix BallLayout(int n, int dim, double radius, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Matrix layout(n, dim);
  for (int i = 0; i < n; ++i) {
    double norm = 0.0;
    for (int c = 0; c < dim; ++c) norm += std::pow(layout(i, c) = gauss(rng), 2);
    const double r = radius * std::pow(u(rng), 1.0 / dim) / std::sqrt(norm);
    for (int c = 0; c < dim; ++c) layout(i, c) *= r;
  }
  return layout;
}

// Touches at uniformly random points of [0, size]^2 (2D layouts), a surface
// wave of speed `speed` from each: t_ik = o_k + |p_i - s_k| / speed.
inline EventSet SkinEvents(const Matrix& layout, int events, double size, double speed,
                           const EventNoise& noise, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> where(0.0, size), offset(0.0, 10.0);
  const int n = layout.rows;
  EventSet set{layout, Matrix(n, events), Matrix(), Matrix(), Matrix(events, 2), {}};
  for (int k = 0; k < events; ++k) {
    const double sx = where(rng), sy = where(rng), o = offset(rng);
    set.sources(k, 0) = sx, set.sources(k, 1) = sy;
    set.emitted.push_back(o);
    for (int i = 0; i < n; ++i) {
      set.times(i, k) = o + std::hypot(layout(i, 0) - sx, layout(i, 1) - sy) / speed;
    }
  }
  Spoil(set, noise, rng);
  return set;
}

// Claps in a room: sources uniformly in the box [-2, 2] x [-2, 2] x [-1, 1.5]
// m about the array (3D layouts), t_ik = o_k + |p_i - s_k| / speed.
inline EventSet RoomEvents(const Matrix& layout, int events, double speed, const EventNoise& noise,
                           unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> across(-2.0, 2.0), height(-1.0, 1.5), offset(0.0, 10.0);
  const int n = layout.rows;
  EventSet set{layout, Matrix(n, events), Matrix(), Matrix(), Matrix(events, 3), {}};
  for (int k = 0; k < events; ++k) {
    const double source[3] = {across(rng), across(rng), height(rng)}, o = offset(rng);
    for (int c = 0; c < 3; ++c) set.sources(k, c) = source[c];
    set.emitted.push_back(o);
    for (int i = 0; i < n; ++i) {
      set.times(i, k) = o + std::hypot(layout(i, 0) - source[0], layout(i, 1) - source[1],
                                       layout(i, 2) - source[2]) /
                                speed;
    }
  }
  Spoil(set, noise, rng);
  return set;
}

// Strokes across a 2D layout that follow neither model: each a straight
// front in a random direction, its speed drawn from [0.5, 2] x `speed` anew
// for every event, t_ik = o_k + p_i . u_k / speed_k.
inline EventSet StrokeEvents(const Matrix& layout, int events, double speed,
                             const EventNoise& noise, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi), scale(0.5, 2.0),
      offset(0.0, 10.0);
  const int n = layout.rows;
  EventSet set{layout, Matrix(n, events), Matrix(events, 2), Matrix(), Matrix(), {}};
  for (int k = 0; k < events; ++k) {
    const double a = angle(rng), v = speed * scale(rng), o = offset(rng);
    set.directions(k, 0) = std::cos(a), set.directions(k, 1) = std::sin(a);
    for (int i = 0; i < n; ++i) {
      set.times(i, k) =
          o + (layout(i, 0) * set.directions(k, 0) + layout(i, 1) * set.directions(k, 1)) / v;
    }
  }
  Spoil(set, noise, rng);
  return set;
}

// Event k's times as AddEvent takes them.
inline std::vector<double> EventTimes(const EventSet& set, int k) {
  std::vector<double> times(set.times.rows);
  for (int i = 0; i < set.times.rows; ++i) times[i] = set.times(i, k);
  return times;
}

// The events as an arrival-time CSV: `event,<names>`, one row per event,
// 17 significant digits, empty cells where a time is NaN.
inline std::string ArrivalsCsv(const std::vector<std::string>& names, const EventSet& set) {
  std::ostringstream out;
  out << "event";
  for (const std::string& name : names) out << ',' << name;
  out << '\n';
  for (int k = 0; k < set.times.cols; ++k) {
    out << 'e' << k;
    for (int i = 0; i < set.times.rows; ++i) {
      out << ',';
      if (!std::isnan(set.times(i, k))) out << FormatNumber(set.times(i, k), 17);
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace bodyschema::testing

#endif  // BODYSCHEMA_TESTS_SUPPORT_ARRIVAL_EVENTS_HPP_
