// Synthetic recordings for tests: a smooth random signal sweeping across a
// known sensor layout from changing directions, so the true TDOA of two
// sensors is their separation along the sweep direction.
#ifndef BODYSCHEMA_TESTS_SUPPORT_SYNTHETIC_HPP_
#define BODYSCHEMA_TESTS_SUPPORT_SYNTHETIC_HPP_

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "bodyschema/matrix.hpp"

namespace bodyschema::testing {

// A smooth random signal: a sum of sinusoids with random periods between 40
// and 400 samples, evaluable at fractional times.
class SmoothSignal {
 public:
  explicit SmoothSignal(std::mt19937_64& rng, int components = 12) {
    std::uniform_real_distribution<double> period(40.0, 400.0), phase(0.0, 2 * std::numbers::pi),
        amplitude(0.3, 1.0);
    for (int k = 0; k < components; ++k) {
      omega_.push_back(2 * std::numbers::pi / period(rng));
      phase_.push_back(phase(rng));
      amplitude_.push_back(amplitude(rng));
    }
  }
  double operator()(double t) const {
    double value = 0.0;
    for (size_t k = 0; k < omega_.size(); ++k) value += amplitude_[k] * std::sin(omega_[k] * t + phase_[k]);
    return value;
  }

 private:
  std::vector<double> omega_, phase_, amplitude_;
};

// Row-major samples (num_samples x layout.rows) of the signal sweeping at
// `samples_per_unit` samples per unit of distance: sensor i at sample t reads
// s(t - (p_i . u(t)) * samples_per_unit). In 2D the direction u turns steadily,
// a full turn every `turn` samples from a random start, so every direction is
// seen equally often; in 3D it is redrawn uniformly every `turn / 8` samples.
inline std::vector<double> SweepRecording(const Matrix& layout, int num_samples, unsigned seed,
                                          double samples_per_unit = 30.0, int turn = 2000,
                                          double noise = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(0.0, 2 * std::numbers::pi);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const int n = layout.rows, d = layout.cols;
  std::vector<double> out(static_cast<size_t>(num_samples) * n);
  const SmoothSignal signal(rng);
  const double start = angle(rng);
  std::vector<double> u(d, 0.0);
  for (int t = 0; t < num_samples; ++t) {
    if (d == 2) {
      const double a = start + 2 * std::numbers::pi * t / turn;
      u = {std::cos(a), std::sin(a)};
    } else if (t % std::max(1, turn / 8) == 0) {
      double norm = 0.0;
      for (double& c : u) {
        c = gauss(rng);
        norm += c * c;
      }
      for (double& c : u) c /= std::sqrt(norm);
    }
    for (int i = 0; i < n; ++i) {
      double projection = 0.0;
      for (int c = 0; c < d; ++c) projection += layout(i, c) * u[c];
      out[static_cast<size_t>(t) * n + i] =
          signal(t - projection * samples_per_unit) + noise * gauss(rng);
    }
  }
  return out;
}

// n points uniform in [-1, 1]^d.
inline Matrix RandomLayout(int n, int d, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix m(n, d);
  for (double& v : m.data) v = u(rng);
  return m;
}

// The RMS distance of the rows of `points` from their centroid.
inline double RmsRadius(const Matrix& points) {
  double total = 0.0;
  for (int c = 0; c < points.cols; ++c) {
    double mean = 0.0;
    for (int r = 0; r < points.rows; ++r) mean += points(r, c) / points.rows;
    for (int r = 0; r < points.rows; ++r) total += (points(r, c) - mean) * (points(r, c) - mean);
  }
  return std::sqrt(total / points.rows);
}

// The n x n Euclidean distances between the rows of `points`.
inline Matrix EuclideanDistances(const Matrix& points) {
  Matrix d(points.rows, points.rows);
  for (int i = 0; i < points.rows; ++i) {
    for (int j = 0; j < points.rows; ++j) {
      double s = 0.0;
      for (int c = 0; c < points.cols; ++c) {
        s += (points(i, c) - points(j, c)) * (points(i, c) - points(j, c));
      }
      d(i, j) = std::sqrt(s);
    }
  }
  return d;
}

}  // namespace bodyschema::testing

#endif  // BODYSCHEMA_TESTS_SUPPORT_SYNTHETIC_HPP_
