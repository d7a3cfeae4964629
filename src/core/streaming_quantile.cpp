// The P-squared quantile estimator (Jain and Chlamtac 1985, "The P2 algorithm
// for dynamic calculation of quantiles and histograms without storing
// observations", CACM 28(10)), in the paper's notation: markers q_1..q_5 at
// positions n_1..n_5 with desired positions n'_i.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bodyschema/arrivals.hpp"

namespace bodyschema {

StreamingQuantile::StreamingQuantile(double probability) : probability_(probability) {
  if (!(probability > 0.0 && probability < 1.0)) {
    throw std::invalid_argument("StreamingQuantile: probability must be in (0, 1)");
  }
}

void StreamingQuantile::Add(double value) {
  const double p = probability_;
  if (count_ < 5) {
    heights_[count_++] = value;
    std::sort(heights_.begin(), heights_.begin() + count_);
    if (count_ == 5) {
      positions_ = {1, 2, 3, 4, 5};
      desired_ = {1, 1 + 2 * p, 1 + 4 * p, 3 + 2 * p, 5};
    }
    return;
  }
  ++count_;
  auto& q = heights_;
  auto& n = positions_;
  int k;  // the cell q_k <= value < q_{k+1} (0-based), extremes moved to fit
  if (value < q[0]) {
    q[0] = value;
    k = 0;
  } else if (value >= q[4]) {
    q[4] = value;
    k = 3;
  } else {
    k = 0;
    while (k < 3 && value >= q[k + 1]) ++k;
  }
  for (int i = k + 1; i < 5; ++i) n[i] += 1;
  const double increment[5] = {0, p / 2, p, (1 + p) / 2, 1};
  for (int i = 0; i < 5; ++i) desired_[i] += increment[i];
  for (int i = 1; i <= 3; ++i) {
    const double d = desired_[i] - n[i];
    if ((d >= 1 && n[i + 1] - n[i] > 1) || (d <= -1 && n[i - 1] - n[i] < -1)) {
      const double s = d > 0 ? 1.0 : -1.0;
      const double parabolic =
          q[i] + s / (n[i + 1] - n[i - 1]) *
                     ((n[i] - n[i - 1] + s) * (q[i + 1] - q[i]) / (n[i + 1] - n[i]) +
                      (n[i + 1] - n[i] - s) * (q[i] - q[i - 1]) / (n[i] - n[i - 1]));
      if (q[i - 1] < parabolic && parabolic < q[i + 1]) {
        q[i] = parabolic;
      } else {
        const int j = i + static_cast<int>(s);
        q[i] = q[i] + s * (q[j] - q[i]) / (n[j] - n[i]);
      }
      n[i] += s;
    }
  }
}

double StreamingQuantile::Value() const {
  if (count_ == 0) return 0.0;
  if (count_ <= 5) {
    // linear interpolation between the sorted values (numpy's default)
    const double rank = probability_ * static_cast<double>(count_ - 1);
    const int below = static_cast<int>(std::floor(rank));
    const int above = std::min(below + 1, static_cast<int>(count_ - 1));
    const double f = rank - below;
    return heights_[below] + f * (heights_[above] - heights_[below]);
  }
  return heights_[2];
}

}  // namespace bodyschema
