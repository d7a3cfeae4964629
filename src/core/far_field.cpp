// Far-field (plane-wave) factorisation of an arrival-time matrix with missing
// and wild cells. Steps (docs/method.md, "Far-field events"):
//  1. a coarse screen: cells far from their event's median are wild;
//  2. alternating least squares for t_ik = o_k + a_i . b_k over the kept
//     cells (rank dim plus a per-event offset), started from the top
//     eigenvectors of the event-centred matrix's Gram matrix;
//  3. cells whose residual exceeds outlier_sigmas robust sigmas are dropped
//     and 2 repeats, until none is;
//  4. the metric upgrade: p_i = L^T a_i, u_k = c L^-1 b_k with L L^T = G^-1,
//     G the symmetric matrix that best fits b_k^T G b_k = 1 / c^2.
#include "bodyschema/far_field.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bodyschema {

namespace {

double Median(std::vector<double> values) {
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
constexpr double kScreen = 50.0;
constexpr int kMaxSweeps = 2000;
constexpr int kMaxRejectionRounds = 30;

struct Problem {
  int n = 0, m = 0, r = 0;
  Eigen::MatrixXd t;                 // n x m arrival times (NaN missing)
  Eigen::Matrix<bool, -1, -1> keep;  // n x m cells in use
  std::vector<uint8_t> event_used, sensor_used;
};

// Which events and sensors have enough kept cells: an event needs r + 1
// sensors (its offset and r direction terms), a sensor r usable events.
void MarkUsable(Problem& p) {
  const int need = p.r + 1;
  p.event_used.assign(p.m, 0);
  p.sensor_used.assign(p.n, 0);
  for (int pass = 0; pass < 2; ++pass) {  // sensors dropped can unseat events
    for (int k = 0; k < p.m; ++k) {
      int count = 0;
      for (int i = 0; i < p.n; ++i) count += p.keep(i, k) && (pass == 0 || p.sensor_used[i]);
      p.event_used[k] = count >= need;
    }
    for (int i = 0; i < p.n; ++i) {
      int count = 0;
      for (int k = 0; k < p.m; ++k) count += p.keep(i, k) && p.event_used[k];
      p.sensor_used[i] = count >= need;
    }
  }
}

bool Active(const Problem& p, int i, int k) {
  return p.keep(i, k) && p.event_used[k] && p.sensor_used[i];
}

// The normal equations of a small least-squares problem; each diagonal entry
// raised by 1e-13 of itself keeps a rank-deficient one (sensors in a line)
// solvable without biasing a well-posed one beyond rounding.
Eigen::VectorXd SolveSmall(const Eigen::MatrixXd& normal, const Eigen::VectorXd& rhs) {
  Eigen::MatrixXd regularised = normal;
  regularised.diagonal() = regularised.diagonal() * (1.0 + 1e-13) +
                           Eigen::VectorXd::Constant(normal.rows(), 1e-300);
  return regularised.ldlt().solve(rhs);
}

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
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> energy(r * (b.transpose() * b) * r.transpose());
  const double weakest = energy.eigenvalues()(0), strongest = energy.eigenvalues().maxCoeff();
  const double edge = sigma * sigma * std::pow(std::sqrt(sensors) + std::sqrt(events), 2);
  return weakest > 2.0 * edge && weakest > 1e-10 * strongest;
}

// Alternating least squares for t = o + A B^T; returns the sum of squared residuals.
double FitLowRank(const Problem& p, Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::VectorXd& o) {
  const int r = p.r;
  double previous = std::numeric_limits<double>::infinity(), sse = 0.0;
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    for (int k = 0; k < p.m; ++k) {  // event step: (o_k, b_k)
      if (!p.event_used[k]) continue;
      Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(r + 1, r + 1);
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(r + 1);
      Eigen::VectorXd x(r + 1);
      for (int i = 0; i < p.n; ++i) {
        if (!Active(p, i, k)) continue;
        x(0) = 1.0;
        x.tail(r) = a.row(i).transpose();
        normal += x * x.transpose();
        rhs += x * p.t(i, k);
      }
      const Eigen::VectorXd solution = SolveSmall(normal, rhs);
      o(k) = solution(0);
      b.row(k) = solution.tail(r).transpose();
    }
    sse = 0.0;
    for (int i = 0; i < p.n; ++i) {  // sensor step: a_i
      if (!p.sensor_used[i]) continue;
      Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(r, r);
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(r);
      for (int k = 0; k < p.m; ++k) {
        if (!Active(p, i, k)) continue;
        normal += b.row(k).transpose() * b.row(k);
        rhs += b.row(k).transpose() * (p.t(i, k) - o(k));
      }
      a.row(i) = SolveSmall(normal, rhs).transpose();
      for (int k = 0; k < p.m; ++k) {
        if (!Active(p, i, k)) continue;
        const double e = p.t(i, k) - o(k) - a.row(i).dot(b.row(k));
        sse += e * e;
      }
    }
    if (sweep > 0 && previous - sse <= 1e-13 * previous) break;
    previous = sse;
  }
  return sse;
}

// G of the metric upgrade: the symmetric matrix with b_k^T G b_k = 1 / c^2
// for the used events, in the least-squares sense. An event whose b_k does
// not fit (a few cells left after rejections, a bad direction) has great
// leverage, so equations more than 6 robust sigmas off are dropped and G
// refitted until none is.
Eigen::MatrixXd FitMetric(const Eigen::MatrixXd& b, const std::vector<uint8_t>& event_used,
                          double speed) {
  const int r = static_cast<int>(b.cols()), m = static_cast<int>(b.rows());
  std::vector<std::pair<int, int>> entries;
  for (int x = 0; x < r; ++x) for (int y = x; y < r; ++y) entries.emplace_back(x, y);
  std::vector<uint8_t> in_fit = event_used;
  Eigen::MatrixXd g(r, r);
  for (int round = 0; round < kMaxRejectionRounds; ++round) {
    const int rows = static_cast<int>(std::count(in_fit.begin(), in_fit.end(), 1));
    Eigen::MatrixXd design(rows, static_cast<int>(entries.size()));
    int row = 0;
    for (int k = 0; k < m; ++k) {
      if (!in_fit[k]) continue;
      for (size_t e = 0; e < entries.size(); ++e) {
        const auto [x, y] = entries[e];
        design(row, static_cast<int>(e)) = (x == y ? 1.0 : 2.0) * b(k, x) * b(k, y) * speed * speed;
      }
      ++row;
    }
    const Eigen::VectorXd solution = SolveSmall(design.transpose() * design,
                                                design.transpose() * Eigen::VectorXd::Ones(rows));
    for (size_t e = 0; e < entries.size(); ++e) {
      const auto [x, y] = entries[e];
      g(x, y) = g(y, x) = solution(static_cast<int>(e));
    }
    // |u_k|^2 - 1 of each equation
    std::vector<double> misfit(m, 0.0), magnitudes;
    for (int k = 0; k < m; ++k) {
      if (!in_fit[k]) continue;
      misfit[k] = std::abs(speed * speed * b.row(k).dot(g * b.row(k).transpose()) - 1.0);
      magnitudes.push_back(misfit[k]);
    }
    const double sigma = std::max(1.4826 * Median(magnitudes), 1e-12);
    int dropped = 0;
    for (int k = 0; k < m; ++k) {
      if (in_fit[k] && misfit[k] > 6.0 * sigma && rows - dropped > static_cast<int>(entries.size()) + 1) {
        in_fit[k] = 0;
        ++dropped;
      }
    }
    if (dropped == 0) break;
  }
  return g;
}

// 1. The coarse screen: a cell farther from its event's median than kScreen
// typical deviations is wild. Returns the typical deviation.
double ScreenWildCells(Problem& p, FarFieldResult* result) {
  std::vector<double> event_median(p.m, 0.0), deviations;
  for (int k = 0; k < p.m; ++k) {
    std::vector<double> column;
    for (int i = 0; i < p.n; ++i) if (p.keep(i, k)) column.push_back(p.t(i, k));
    event_median[k] = Median(column);
    for (double v : column) deviations.push_back(std::abs(v - event_median[k]));
  }
  const double typical = Median(deviations);
  for (int i = 0; i < p.n; ++i) {
    for (int k = 0; k < p.m; ++k) {
      if (p.keep(i, k) && std::abs(p.t(i, k) - event_median[k]) > kScreen * typical) {
        p.keep(i, k) = false;
        ++result->cells_rejected;
      }
    }
  }
  return typical;
}

// 2. The start: an SVD of the event-centred matrix, gaps as zeros; the top
// r eigenpairs of the sensors' Gram matrix give centred ~ a b^T.
void StartFactors(const Problem& p, Eigen::MatrixXd* a, Eigen::MatrixXd* b, Eigen::VectorXd* o) {
  Eigen::MatrixXd centred = Eigen::MatrixXd::Zero(p.n, p.m);
  for (int k = 0; k < p.m; ++k) {
    if (!p.event_used[k]) continue;
    double sum = 0.0;
    int count = 0;
    for (int i = 0; i < p.n; ++i) if (Active(p, i, k)) sum += p.t(i, k), ++count;
    for (int i = 0; i < p.n; ++i) if (Active(p, i, k)) centred(i, k) = p.t(i, k) - sum / count;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gram(centred * centred.transpose());
  const Eigen::MatrixXd top = gram.eigenvectors().rightCols(p.r);
  const Eigen::VectorXd root = gram.eigenvalues().tail(p.r).cwiseMax(0.0).cwiseSqrt();
  *a = top * root.asDiagonal();
  *b = centred.transpose() * top * root.cwiseMax(1e-300).cwiseInverse().asDiagonal();
  *o = Eigen::VectorXd::Zero(p.m);
}

// 2-3. Fit, reject the cells beyond outlier_sigmas robust sigmas, refit,
// until none is rejected. Returns the fit's sum of squared residuals.
double FitAndReject(Problem& p, double typical, double outlier_sigmas, Eigen::MatrixXd& a,
                    Eigen::MatrixXd& b, Eigen::VectorXd& o, FarFieldResult* result) {
  double sse = FitLowRank(p, a, b, o);
  auto residual = [&](int i, int k) { return std::abs(p.t(i, k) - o(k) - a.row(i).dot(b.row(k))); };
  for (int round = 0; round < kMaxRejectionRounds; ++round) {
    std::vector<double> residuals;
    for (int i = 0; i < p.n; ++i) {
      for (int k = 0; k < p.m; ++k) {
        if (Active(p, i, k)) residuals.push_back(residual(i, k));
      }
    }
    // never below rounding: an exact fit rejects nothing
    const double sigma = std::max(1.4826 * Median(residuals), 1e-9 * typical);
    if (!(sigma > 0.0)) break;
    int rejected = 0;
    for (int i = 0; i < p.n; ++i) {
      for (int k = 0; k < p.m; ++k) {
        if (Active(p, i, k) && residual(i, k) > outlier_sigmas * sigma) {
          p.keep(i, k) = false;
          ++rejected;
        }
      }
    }
    if (rejected == 0) break;
    result->cells_rejected += rejected;
    MarkUsable(p);
    sse = FitLowRank(p, a, b, o);
  }
  return sse;
}

int64_t KeptCells(const Problem& p) {
  int64_t kept = 0;
  for (int i = 0; i < p.n; ++i) for (int k = 0; k < p.m; ++k) kept += Active(p, i, k);
  return kept;
}

// Every factor must be in the data (dim 3 of events in one plane is not):
// a is known up to a shift the offsets absorb, so centred, a b^T is the data's.
bool FactorsSpanned(const Problem& p, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                    double sse, int used_events) {
  Eigen::MatrixXd a_used = a, b_used = b;
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(p.r);
  int sensors = 0;
  for (int i = 0; i < p.n; ++i) if (p.sensor_used[i]) mean += a.row(i), ++sensors;
  mean /= std::max(sensors, 1);
  for (int i = 0; i < p.n; ++i) {
    if (p.sensor_used[i]) {
      a_used.row(i) -= mean;
    } else {
      a_used.row(i).setZero();
    }
  }
  for (int k = 0; k < p.m; ++k) if (!p.event_used[k]) b_used.row(k).setZero();
  const int64_t kept = KeptCells(p);
  const double sigma = kept ? std::sqrt(sse / static_cast<double>(kept)) : 0.0;
  return WeakestFactorIsSupported(a_used, b_used, sigma, p.n, used_events);
}

// 4. The metric upgrade: G from the events' unit directions, then positions
// a L (centred on the used sensors) and directions c L^-1 b_k. False if G is
// not positive definite (the factors do not span r dimensions).
bool UpgradeToMetric(const Problem& p, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                     double speed, FarFieldResult* result) {
  const Eigen::MatrixXd g = FitMetric(b, p.event_used, speed);
  // LLT fails on a G that is not positive definite
  const Eigen::LLT<Eigen::MatrixXd> g_factor(g);
  if (!g.allFinite() || g_factor.info() != Eigen::Success ||
      !(g_factor.matrixLLT().diagonal().minCoeff() > 0.0)) {
    return false;
  }
  const Eigen::MatrixXd g_inverse = g_factor.solve(Eigen::MatrixXd::Identity(p.r, p.r));
  const Eigen::MatrixXd l = Eigen::LLT<Eigen::MatrixXd>(g_inverse).matrixL();
  Eigen::MatrixXd positions = a * l;
  for (int i = 0; i < p.n; ++i) {
    if (!p.sensor_used[i]) {
      positions.row(i).setZero();
      result->unmeasured_sensors.push_back(i);
    }
  }
  Eigen::RowVectorXd centroid = Eigen::RowVectorXd::Zero(p.r);
  const int used_sensors = p.n - static_cast<int>(result->unmeasured_sensors.size());
  for (int i = 0; i < p.n; ++i) if (p.sensor_used[i]) centroid += positions.row(i);
  centroid /= used_sensors;
  for (int i = 0; i < p.n; ++i) if (p.sensor_used[i]) positions.row(i) -= centroid;
  // u_k = c L^-1 b_k: a triangular solve
  const Eigen::MatrixXd directions =
      speed * l.triangularView<Eigen::Lower>().solve(b.transpose()).transpose();
  for (int i = 0; i < p.n; ++i) {
    for (int c = 0; c < p.r; ++c) result->positions(i, c) = positions(i, c);
  }
  result->event_used = p.event_used;
  for (int k = 0; k < p.m; ++k) {
    if (!p.event_used[k]) continue;
    const double norm = directions.row(k).norm();
    for (int c = 0; c < p.r; ++c) result->directions(k, c) = directions(k, c) / norm;
  }
  if (!positions.allFinite()) {
    result->status = MappingStatus::kFailed;
    result->message = "the far-field fit did not converge";
    result->positions = Matrix(p.n, p.r);
  }
  return true;
}

}  // namespace

FarFieldResult FitFarField(const Matrix& arrival_times, const FarFieldOptions& options) {
  if (options.dim < 1 || options.dim > 3) throw std::invalid_argument("dim must be 1, 2 or 3");
  if (!(options.speed > 0.0) || !std::isfinite(options.speed)) {
    throw std::invalid_argument("the wave speed must be a finite number > 0");
  }
  Problem p;
  p.n = arrival_times.rows;
  p.m = arrival_times.cols;
  p.r = options.dim;
  FarFieldResult result;
  result.positions = Matrix(p.n, p.r);
  result.directions = Matrix(p.m, p.r);
  auto fail = [&result](const std::string& message) {
    result.status = MappingStatus::kNotEnoughData;
    result.message = message;
    return result;
  };
  if (p.n < p.r + 2) {
    return fail("the far-field model in " + std::to_string(p.r) + "D needs at least " +
                std::to_string(p.r + 2) + " sensors");
  }
  p.t.resize(p.n, p.m);
  p.keep.resize(p.n, p.m);
  for (int i = 0; i < p.n; ++i) {
    for (int k = 0; k < p.m; ++k) {
      const double v = arrival_times(i, k);
      p.t(i, k) = v;
      p.keep(i, k) = !std::isnan(v);
      result.cells_observed += p.keep(i, k);
    }
  }
  const double typical = ScreenWildCells(p, &result);
  MarkUsable(p);
  const int used_events = static_cast<int>(std::count(p.event_used.begin(), p.event_used.end(), 1));
  const int constraints = p.r * (p.r + 1) / 2;
  if (used_events < constraints + 1) {
    return fail("the far-field model in " + std::to_string(p.r) + "D needs at least " +
                std::to_string(constraints + 1) + " events seen by " + std::to_string(p.r + 1) +
                " or more sensors; there are " + std::to_string(used_events));
  }
  Eigen::MatrixXd a, b;
  Eigen::VectorXd o;
  StartFactors(p, &a, &b, &o);
  const double sse = FitAndReject(p, typical, options.outlier_sigmas, a, b, o, &result);
  const std::string not_spanned = "the events' directions do not span " + std::to_string(p.r) +
                                  " dimensions (they lie in a plane or along a line); try a "
                                  "lower --dim";
  if (!FactorsSpanned(p, a, b, sse, used_events)) return fail(not_spanned);
  if (!UpgradeToMetric(p, a, b, options.speed, &result)) return fail(not_spanned);
  const int64_t kept = KeptCells(p);
  result.residual_rms = kept ? std::sqrt(sse / static_cast<double>(kept)) : 0.0;
  return result;
}

}  // namespace bodyschema
