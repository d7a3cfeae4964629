// The arrival-time models' shared parts (the far-field fit's stages and the
// point-source fit): the problem, its cells in use, and the robust scales.
#ifndef BODYSCHEMA_SRC_CORE_FAR_FIELD_PROBLEM_HPP_
#define BODYSCHEMA_SRC_CORE_FAR_FIELD_PROBLEM_HPP_

#include <Eigen/Dense>
#include <algorithm>
#include <cstdint>
#include <vector>

#include "bodyschema/far_field.hpp"
#include "far_field_refinement.hpp"

namespace bodyschema::far_field {

inline double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  double median = values[mid];
  if (values.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(values.begin(), values.begin() + mid));
  }
  return median;
}

// Cells a coarse screen calls wild: more than kScreen x the typical distance
// from their event's median time (an array's spread is the typical distance).
inline constexpr double kScreen = 50.0;
inline constexpr int kMaxSweeps = 2000;
inline constexpr int kMaxRejectionRounds = 30;
// The largest share of the cells present that a fit may reject: wild cells
// are a few percent in real logs; a fit that rejects more has fitted a few.
inline constexpr double kMostRejected = 0.2;

struct Problem {
  int n = 0, m = 0, r = 0;  // sensors, events, each sensor's unknowns (the dimension)
  int event_unknowns = 0;   // each event's: r for a plane wave, r + 1 for a point source
  Eigen::MatrixXd t;                        // n x m arrival times (NaN missing)
  Eigen::Matrix<bool, -1, -1> keep;         // n x m cells in use
  Eigen::MatrixXd weight;                   // n x m, Huber's weights while they settle, else 1
  Eigen::Matrix<bool, -1, -1> screened_in;  // n x m cells present that passed the coarse screen
  std::vector<uint8_t> event_used, sensor_used;
};

// Which events and sensors have enough kept cells: an event needs one more
// than its unknowns, a sensor r + 1 usable events.
void MarkUsable(Problem& p);

inline bool Active(const Problem& p, int i, int k) {
  return p.keep(i, k) && p.event_used[k] && p.sensor_used[i];
}

// The normal equations of a small least-squares problem, solved with each
// diagonal entry raised by 1e-13 of itself (a rank-deficient one stays solvable).
SmallVector SolveSmall(const SmallMatrix& normal, const SmallVector& rhs);

// 1.4826 x the median absolute residual, never below `floor` (rounding: an
// exact fit rejects nothing).
inline double RobustSigma(const std::vector<double>& absolute_residuals, double floor) {
  return std::max(1.4826 * Median(absolute_residuals), floor);
}

// Each active cell's leverage, approximately: its share of its own fit in
// the event's least squares (features event_row(i, k), the offset's 1 first)
// plus in the sensor's (features sensor_row(i, k)). Its residual's variance
// is sigma^2 (1 - leverage): in an event of few cells a good cell's residual
// is small, and a raw threshold would pass a wild one there and reject good
// ones elsewhere once sigma, shrunk by the fit's unknowns, is estimated.
template <typename EventRow, typename SensorRow>
Eigen::MatrixXd CellLeverage(const Problem& p, int event_unknowns, EventRow event_row,
                             SensorRow sensor_row) {
  Eigen::MatrixXd leverage = Eigen::MatrixXd::Zero(p.n, p.m);
  for (int k = 0; k < p.m; ++k) {
    if (!p.event_used[k]) continue;
    SmallMatrix normal = SmallMatrix::Zero(event_unknowns, event_unknowns);
    for (int i = 0; i < p.n; ++i) {
      if (Active(p, i, k)) normal += event_row(i, k) * event_row(i, k).transpose();
    }
    const Eigen::LDLT<SmallMatrix> solver(normal);
    for (int i = 0; i < p.n; ++i) {
      if (Active(p, i, k)) leverage(i, k) += event_row(i, k).dot(solver.solve(event_row(i, k)));
    }
  }
  for (int i = 0; i < p.n; ++i) {
    if (!p.sensor_used[i]) continue;
    SmallMatrix normal = SmallMatrix::Zero(p.r, p.r);
    for (int k = 0; k < p.m; ++k) {
      if (Active(p, i, k)) normal += sensor_row(i, k) * sensor_row(i, k).transpose();
    }
    const Eigen::LDLT<SmallMatrix> solver(normal);
    for (int k = 0; k < p.m; ++k) {
      if (Active(p, i, k)) leverage(i, k) += sensor_row(i, k).dot(solver.solve(sensor_row(i, k)));
    }
  }
  return leverage;
}

// Each screened cell's standardised residual, |r| / sqrt(1 - h) (h its
// leverage; 0 for a cell out of the fit), into `standardised`; returns their
// robust sigma over the active cells, never below `floor`.
double StandardiseResiduals(const Problem& p, const Eigen::MatrixXd& residual,
                            const Eigen::MatrixXd& leverage, double floor,
                            Eigen::MatrixXd* standardised);

int64_t KeptCells(const Problem& p);

// A sensor whose own expected position error exceeds this share of the
// sensors' median distance from their centroid is not placed by the events
// (on synthetic arrays the RMS uncertainty of wrong far-field fits was
// 0.7-1.8 of the array's RMS radius, of fits near the truth below 0.2); a
// fit where that holds for half of them has an axis open.
inline constexpr double kMostUncertainty = 0.3;

// Marks the used sensors whose `uncertainty` (q's units) exceeds
// kMostUncertainty of their median distance from their centroid in `q` as
// unused; returns their share of the used sensors, and the RMS uncertainty
// of the others in *kept_rms.
double DropUnplacedSensors(Problem& p, const std::vector<double>& uncertainty,
                           const Eigen::MatrixXd& q, double* kept_rms);

// 1. The coarse screen: a cell farther from its event's median than kScreen
// typical deviations is wild (no longer kept). Returns the typical deviation.
double ScreenWildCells(Problem& p);

// 2. The start of the factorisation t ~ o + a b^T (a: n x r, b: m x r).
void StartFactors(Problem& p, Eigen::MatrixXd* a, Eigen::MatrixXd* b, Eigen::VectorXd* o);

// 2-3. Huber's fit, then the cells beyond outlier_sigmas robust sigmas
// rejected and the factors refitted until none is; returns the sum of squares.
double FitAndReject(Problem& p, double typical, double outlier_sigmas, Eigen::MatrixXd& a,
                    Eigen::MatrixXd& b, Eigen::VectorXd& o);

// Whether every factor stands out of the noise (events in one plane give no
// third one).
bool FactorsSpanned(const Problem& p, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                    double sse, int used_events);

}  // namespace bodyschema::far_field

#endif  // BODYSCHEMA_SRC_CORE_FAR_FIELD_PROBLEM_HPP_
