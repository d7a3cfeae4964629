// The far-field fit's first stages (far_field_problem.hpp): the coarse
// screen, the factorisation t ~ o + a b^T with Huber's weights, and the
// rejection of the cells it calls wild (docs/method.md, "Far-field events").
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "far_field_problem.hpp"

namespace bodyschema::far_field {

void MarkUsable(Problem& p) {
  const int event_need = std::max(p.event_unknowns, p.r) + 1, need = p.r + 1;
  p.event_used.assign(p.m, 0);
  p.sensor_used.assign(p.n, 0);
  for (int pass = 0; pass < 2; ++pass) {  // sensors dropped can unseat events
    for (int k = 0; k < p.m; ++k) {
      int count = 0;
      for (int i = 0; i < p.n; ++i) count += p.keep(i, k) && (pass == 0 || p.sensor_used[i]);
      p.event_used[k] = count >= event_need;
    }
    for (int i = 0; i < p.n; ++i) {
      int count = 0;
      for (int k = 0; k < p.m; ++k) count += p.keep(i, k) && p.event_used[k];
      p.sensor_used[i] = count >= need;
    }
  }
}

// The normal equations of a small least-squares problem; each diagonal entry
// raised by 1e-13 of itself keeps a rank-deficient one (sensors in a line)
// solvable without biasing a well-posed one beyond rounding.
SmallVector SolveSmall(const SmallMatrix& normal, const SmallVector& rhs) {
  SmallMatrix regularised = normal;
  regularised.diagonal() =
      regularised.diagonal() * (1.0 + 1e-13) + SmallVector::Constant(normal.rows(), 1e-300);
  return regularised.ldlt().solve(rhs);
}

double StandardiseResiduals(const Problem& p, const Eigen::MatrixXd& residual,
                            const Eigen::MatrixXd& leverage, double floor,
                            Eigen::MatrixXd* standardised) {
  *standardised = Eigen::MatrixXd::Zero(p.n, p.m);
  std::vector<double> magnitudes;
  for (int i = 0; i < p.n; ++i) {
    for (int k = 0; k < p.m; ++k) {
      if (!p.screened_in(i, k)) continue;
      // a cell that alone fixes an unknown (h near 1) says nothing of its own error
      (*standardised)(i, k) =
          std::abs(residual(i, k)) / std::sqrt(std::max(1.0 - leverage(i, k), 0.05));
      if (Active(p, i, k)) magnitudes.push_back((*standardised)(i, k));
    }
  }
  return RobustSigma(magnitudes, floor);
}

int64_t KeptCells(const Problem& p) {
  int64_t kept = 0;
  for (int i = 0; i < p.n; ++i)
    for (int k = 0; k < p.m; ++k) kept += Active(p, i, k);
  return kept;
}

// 1. The coarse screen: a cell farther from its event's median than kScreen
// typical deviations is wild. Returns the typical deviation.
double DropUnplacedSensors(Problem& p, const std::vector<double>& uncertainty,
                           const Eigen::MatrixXd& q, double* kept_rms) {
  Eigen::RowVectorXd centroid = Eigen::RowVectorXd::Zero(q.cols());
  int used = 0;
  for (int i = 0; i < p.n; ++i)
    if (p.sensor_used[i]) centroid += q.row(i), ++used;
  if (used > 0) centroid /= used;
  std::vector<double> distances;
  for (int i = 0; i < p.n; ++i)
    if (p.sensor_used[i]) distances.push_back((q.row(i) - centroid).norm());
  const double scale = Median(distances);
  int dropped = 0, kept = 0;
  double sum = 0.0;
  for (int i = 0; i < p.n; ++i) {
    if (!p.sensor_used[i]) continue;
    if (!(uncertainty[i] <= kMostUncertainty * scale)) {
      p.sensor_used[i] = 0;
      ++dropped;
    } else {
      sum += uncertainty[i] * uncertainty[i];
      ++kept;
    }
  }
  *kept_rms = std::sqrt(sum / std::max(kept, 1));
  return static_cast<double>(dropped) / std::max(dropped + kept, 1);
}

double ScreenWildCells(Problem& p) {
  std::vector<double> event_median(p.m, 0.0), deviations;
  for (int k = 0; k < p.m; ++k) {
    std::vector<double> column;
    for (int i = 0; i < p.n; ++i)
      if (p.keep(i, k)) column.push_back(p.t(i, k));
    event_median[k] = Median(column);
    for (double v : column) deviations.push_back(std::abs(v - event_median[k]));
  }
  const double typical = Median(deviations);
  for (int i = 0; i < p.n; ++i) {
    for (int k = 0; k < p.m; ++k) {
      if (p.keep(i, k) && std::abs(p.t(i, k) - event_median[k]) > kScreen * typical) {
        p.keep(i, k) = false;
      }
    }
  }
  return typical;
}

namespace {

// Whether the weakest of the r factors stands out of the noise: its squared
// singular value above twice the largest a rank-one fit of pure noise gets,
// sigma^2 (sqrt(n) + sqrt(m))^2 (the Marchenko-Pastur edge), and above 1e-10
// of the strongest (data of lower rank, fitted to rounding: a factor 1e-5 as
// strong as the first is no dimension of the array).
bool WeakestFactorIsSupported(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double sigma,
                              int sensors, int events) {
  // the squared singular values of a b^T: the eigenvalues of R (b^T b) R^T, a^T a = R^T R
  const Eigen::LLT<Eigen::MatrixXd> a_factor(a.transpose() * a);
  if (a_factor.info() != Eigen::Success) return false;
  const Eigen::MatrixXd r = a_factor.matrixU();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> energy(r * (b.transpose() * b) *
                                                              r.transpose());
  const double weakest = energy.eigenvalues()(0), strongest = energy.eigenvalues().maxCoeff();
  const double edge = sigma * sigma * std::pow(std::sqrt(sensors) + std::sqrt(events), 2);
  return weakest > 2.0 * edge && weakest > 1e-10 * strongest;
}

// Alternating least squares for t = o + A B^T, each cell weighted; returns
// the weighted sum of squared residuals once a sweep gains less than
// `tolerance` of it (or after `sweeps`).
double FitLowRank(const Problem& p, Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::VectorXd& o,
                  double tolerance = 1e-13, int sweeps = kMaxSweeps) {
  const int r = p.r;
  double previous = std::numeric_limits<double>::infinity(), sse = 0.0;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (int k = 0; k < p.m; ++k) {  // event step: (o_k, b_k)
      if (!p.event_used[k]) continue;
      SmallMatrix normal = SmallMatrix::Zero(r + 1, r + 1);
      SmallVector rhs = SmallVector::Zero(r + 1);
      SmallVector x(r + 1);
      for (int i = 0; i < p.n; ++i) {
        if (!Active(p, i, k)) continue;
        x(0) = 1.0;
        x.tail(r) = a.row(i).transpose();
        normal += p.weight(i, k) * x * x.transpose();
        rhs += p.weight(i, k) * x * p.t(i, k);
      }
      const SmallVector solution = SolveSmall(normal, rhs);
      o(k) = solution(0);
      b.row(k) = solution.tail(r).transpose();
    }
    sse = 0.0;
    for (int i = 0; i < p.n; ++i) {  // sensor step: a_i
      if (!p.sensor_used[i]) continue;
      SmallMatrix normal = SmallMatrix::Zero(r, r);
      SmallVector rhs = SmallVector::Zero(r);
      for (int k = 0; k < p.m; ++k) {
        if (!Active(p, i, k)) continue;
        normal += p.weight(i, k) * b.row(k).transpose() * b.row(k);
        rhs += p.weight(i, k) * b.row(k).transpose() * (p.t(i, k) - o(k));
      }
      a.row(i) = SolveSmall(normal, rhs).transpose();
      for (int k = 0; k < p.m; ++k) {
        if (!Active(p, i, k)) continue;
        const double e = p.t(i, k) - o(k) - a.row(i).dot(b.row(k));
        sse += p.weight(i, k) * e * e;
      }
    }
    if (sweep > 0 && previous - sse <= tolerance * previous) break;
    previous = sse;
  }
  return sse;
}

// The cells the start and Huber's fit use (weight 1; 0 for the others): a
// cell more than 4 x its sensor's median distance from its event's median
// (or 2 x the median over all sensors, for a sensor in the array's middle).
// A sensor's distances from the medians are bounded by its distance from the
// array's middle, 1.4 x their median for directions in a plane, 2 x on a
// sphere, so wild cells of any size beyond that stay out of the start; those
// that fit the model come back in the hard rejection. A median holds while
// fewer than half of a sensor's cells are wild.
void WeighSafeCells(Problem& p, Eigen::MatrixXd* centred, Eigen::VectorXd* medians) {
  *centred = Eigen::MatrixXd::Zero(p.n, p.m);
  *medians = Eigen::VectorXd::Zero(p.m);
  std::vector<double> all;
  for (int k = 0; k < p.m; ++k) {
    if (!p.event_used[k]) continue;
    std::vector<double> column;
    for (int i = 0; i < p.n; ++i)
      if (Active(p, i, k)) column.push_back(p.t(i, k));
    (*medians)(k) = Median(column);
    for (int i = 0; i < p.n; ++i) {
      if (!Active(p, i, k)) continue;
      (*centred)(i, k) = p.t(i, k) - (*medians)(k);
      all.push_back(std::abs((*centred)(i, k)));
    }
  }
  const double overall = Median(all);
  p.weight.setZero();
  for (int i = 0; i < p.n; ++i) {
    std::vector<double> distances;
    for (int k = 0; k < p.m; ++k)
      if (Active(p, i, k)) distances.push_back(std::abs((*centred)(i, k)));
    const double far = std::max(4.0 * Median(distances), 2.0 * overall);
    for (int k = 0; k < p.m; ++k) {
      if (!Active(p, i, k)) continue;
      if (std::abs((*centred)(i, k)) <= far) {
        p.weight(i, k) = 1.0;
      } else {
        (*centred)(i, k) = 0.0;
      }
    }
  }
}

// Huber's weights (1 within 2 robust sigmas, 2 sigma / |r| beyond) refitted
// until they settle: the wild cells the screen let through pull the fit by a
// bounded amount only, so the hard rejection after sees them.
void FitHuber(Problem& p, double typical, Eigen::MatrixXd& a, Eigen::MatrixXd& b,
              Eigen::VectorXd& o) {
  constexpr double kHuber = 2.0;
  const Eigen::Matrix<bool, -1, -1> safe = p.weight.array() > 0.0;
  double previous_sigma = 0.0;
  for (int round = 0; round < kMaxRejectionRounds; ++round) {
    FitLowRank(p, a, b, o, 1e-6, 200);
    std::vector<double> safe_residuals;
    for (int i = 0; i < p.n; ++i) {
      for (int k = 0; k < p.m; ++k) {
        if (Active(p, i, k) && safe(i, k)) {
          safe_residuals.push_back(std::abs(p.t(i, k) - o(k) - a.row(i).dot(b.row(k))));
        }
      }
    }
    const double sigma = RobustSigma(safe_residuals, 1e-9 * typical);
    for (int i = 0; i < p.n; ++i) {
      for (int k = 0; k < p.m; ++k) {
        if (!safe(i, k)) continue;
        const double r = std::abs(p.t(i, k) - o(k) - a.row(i).dot(b.row(k)));
        p.weight(i, k) = r > kHuber * sigma ? kHuber * sigma / r : 1.0;
      }
    }
    if (std::abs(sigma - previous_sigma) <= 1e-3 * sigma) break;
    previous_sigma = sigma;
  }
  p.weight.setOnes();
}

// Rejects the active cells whose standardised residual exceeds
// outlier_sigmas robust sigmas of all; returns how many.
int RejectStandardised(Problem& p, const Eigen::MatrixXd& residual, const Eigen::MatrixXd& leverage,
                       double outlier_sigmas, double floor) {
  Eigen::MatrixXd standardised;
  const double sigma = StandardiseResiduals(p, residual, leverage, floor, &standardised);
  int rejected = 0;
  for (int i = 0; i < p.n; ++i) {
    for (int k = 0; k < p.m; ++k) {
      if (Active(p, i, k) && standardised(i, k) > outlier_sigmas * sigma) {
        p.keep(i, k) = false;
        ++rejected;
      }
    }
  }
  if (rejected > 0) MarkUsable(p);
  return rejected;
}

}  // namespace

// 2. The start: an SVD of the event-centred matrix (centred on each event's
// median) over the safe cells, the others as zeros; the top r eigenpairs of
// the sensors' Gram matrix give centred ~ a b^T.
void StartFactors(Problem& p, Eigen::MatrixXd* a, Eigen::MatrixXd* b, Eigen::VectorXd* o) {
  Eigen::MatrixXd centred;
  WeighSafeCells(p, &centred, o);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gram(centred * centred.transpose());
  const Eigen::MatrixXd top = gram.eigenvectors().rightCols(p.r);
  const Eigen::VectorXd root = gram.eigenvalues().tail(p.r).cwiseMax(0.0).cwiseSqrt();
  *a = top * root.asDiagonal();
  *b = centred.transpose() * top * root.cwiseMax(1e-300).cwiseInverse().asDiagonal();
}

// 2-3. Fit, reject the cells beyond outlier_sigmas robust sigmas, refit,
// until none is rejected. Returns the fit's sum of squared residuals.
double FitAndReject(Problem& p, double typical, double outlier_sigmas, Eigen::MatrixXd& a,
                    Eigen::MatrixXd& b, Eigen::VectorXd& o) {
  FitHuber(p, typical, a, b, o);
  double sse = 0.0;
  SmallVector x(p.r + 1);
  for (int round = 0; round < kMaxRejectionRounds; ++round) {
    const Eigen::MatrixXd residual = (p.t - a * b.transpose()).rowwise() - o.transpose();
    const Eigen::MatrixXd leverage = CellLeverage(
        p, p.r + 1,
        [&](int i, int) {
          x(0) = 1.0;
          x.tail(p.r) = a.row(i).transpose();
          return x;
        },
        [&](int, int k) { return SmallVector(b.row(k).transpose()); });
    const int rejected = RejectStandardised(p, residual, leverage, outlier_sigmas, 1e-9 * typical);
    // the refinement polishes the fit: 1e-9 is close enough to judge cells by
    sse = FitLowRank(p, a, b, o, 1e-9, 500);
    if (rejected == 0) break;
    // beyond the share a fit may reject it will be refused: no more rounds
    if (p.keep.count() < (1.0 - kMostRejected) * p.screened_in.count()) break;
  }
  return sse;
}

// Every factor must be in the data (dim 3 of events in one plane is not):
// a is known up to a shift the offsets absorb, so centred, a b^T is the data's.
bool FactorsSpanned(const Problem& p, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                    double sse, int used_events) {
  Eigen::MatrixXd a_used = a, b_used = b;
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(p.r);
  int sensors = 0;
  for (int i = 0; i < p.n; ++i)
    if (p.sensor_used[i]) mean += a.row(i), ++sensors;
  mean /= std::max(sensors, 1);
  for (int i = 0; i < p.n; ++i) {
    if (p.sensor_used[i]) {
      a_used.row(i) -= mean;
    } else {
      a_used.row(i).setZero();
    }
  }
  for (int k = 0; k < p.m; ++k)
    if (!p.event_used[k]) b_used.row(k).setZero();
  const int64_t kept = KeptCells(p);
  const double sigma = kept ? std::sqrt(sse / static_cast<double>(kept)) : 0.0;
  return WeakestFactorIsSupported(a_used, b_used, sigma, p.n, used_events);
}

}  // namespace bodyschema::far_field
