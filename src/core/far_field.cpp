// Far-field (plane-wave) fit of an arrival-time matrix with missing and wild
// cells (docs/method.md, "Far-field events"). far_field_factors.cpp: 1. the
// coarse screen; 2. the robust factorisation t_ik = o_k + a_i . b_k (a start
// from the safe cells, Huber's weights); 3. rejection by standardised
// residuals. Here: 4. the metric upgrade, p_i = L^T a_i, u_k = c L^-1 b_k
// with L L^T = G^-1, G the symmetric matrix that best fits b_k^T G b_k = 1 / c^2
// (errors in b_k corrected for); 5. the full model refined
// (far_field_refinement.hpp), every screened cell judged again by its
// residual until the kept cells settle; 6. the checks that refuse a fit.
#include "bodyschema/far_field.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "far_field_problem.hpp"
#include "far_field_refinement.hpp"

namespace bodyschema {

namespace far_field {
namespace {

// The covariance of each used event's b_k, sigma^2 times its block of the
// event's normal matrix inverse (b_k's least squares with the sensors' a_i).
std::vector<Eigen::MatrixXd> EventFactorCovariances(const Problem& p, const Eigen::MatrixXd& a,
                                                    double sigma) {
  std::vector<Eigen::MatrixXd> covariance(p.m);
  Eigen::VectorXd x(p.r + 1);
  for (int k = 0; k < p.m; ++k) {
    if (!p.event_used[k]) continue;
    Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(p.r + 1, p.r + 1);
    for (int i = 0; i < p.n; ++i) {
      if (!Active(p, i, k)) continue;
      x(0) = 1.0;
      x.tail(p.r) = a.row(i).transpose();
      normal += x * x.transpose();
    }
    const Eigen::MatrixXd inverse =
        normal.ldlt().solve(Eigen::MatrixXd::Identity(p.r + 1, p.r + 1));
    covariance[k] = sigma * sigma * inverse.bottomRightCorner(p.r, p.r);
    if (!covariance[k].allFinite()) covariance[k].setZero();
  }
  return covariance;
}

// G of the metric upgrade: the symmetric matrix with b_k^T G b_k = 1 / c^2
// for the used events, in weighted least squares. b_k is noisy: its outer
// product minus its covariance is what has b_k^T G b_k's expected value
// (without that, G comes out low, and a weakly observed axis, as heights
// under events near the horizon, below zero). Equations are weighted by
// the inverse of their variance, 4 c^4 (G b)^T cov (G b), once a G is there;
// those more than 6 robust sigmas off are dropped and G refitted until none is.
Eigen::MatrixXd FitMetric(const Problem& p, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                          double sigma, double speed) {
  const int r = p.r, m = p.m;
  const std::vector<Eigen::MatrixXd> covariance = EventFactorCovariances(p, a, sigma);
  std::vector<std::pair<int, int>> entries;
  for (int x = 0; x < r; ++x) for (int y = x; y < r; ++y) entries.emplace_back(x, y);
  const int unknowns = static_cast<int>(entries.size());
  std::vector<uint8_t> in_fit = p.event_used;
  std::vector<double> weight(m, 1.0);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(r, r);
  auto outer = [&](int k) {
    return Eigen::MatrixXd(b.row(k).transpose() * b.row(k) - covariance[k]);
  };
  for (int round = 0; round < kMaxRejectionRounds; ++round) {
    Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(unknowns, unknowns);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns), row(unknowns);
    int rows = 0;
    for (int k = 0; k < m; ++k) {
      if (!in_fit[k]) continue;
      const Eigen::MatrixXd product = outer(k);
      for (int e = 0; e < unknowns; ++e) {
        const auto [x, y] = entries[e];
        row(e) = (x == y ? 1.0 : 2.0) * product(x, y) * speed * speed;
      }
      normal += weight[k] * row * row.transpose();
      rhs += weight[k] * row;
      ++rows;
    }
    const Eigen::VectorXd solution = SolveSmall(normal, rhs);
    for (int e = 0; e < unknowns; ++e) {
      const auto [x, y] = entries[e];
      g(x, y) = g(y, x) = solution(e);
    }
    // each equation's misfit in its own standard deviations
    std::vector<double> misfit(m, 0.0), magnitudes;
    for (int k = 0; k < m; ++k) {
      if (!in_fit[k]) continue;
      const Eigen::VectorXd gb = g * b.row(k).transpose();
      const double variance = 4.0 * std::pow(speed, 4) * gb.dot(covariance[k] * gb);
      weight[k] = 1.0 / std::max(variance, 1e-24);
      misfit[k] =
          std::abs(speed * speed * (outer(k).cwiseProduct(g)).sum() - 1.0) * std::sqrt(weight[k]);
      magnitudes.push_back(misfit[k]);
    }
    const double spread = std::max(1.4826 * Median(magnitudes), 1e-12);
    int dropped = 0;
    for (int k = 0; k < m; ++k) {
      if (in_fit[k] && misfit[k] > 6.0 * spread && rows - dropped > unknowns + 1) {
        in_fit[k] = 0;
        ++dropped;
      }
    }
    if (dropped == 0 && round > 0) break;
  }
  return g;
}

// q_i = L^T a_i / c and u_k = c L^-1 b_k for a positive definite G = (L L^T)^-1.
far_field::PlaneWaveModel ModelFromMetric(const Problem& p, const Eigen::MatrixXd& a,
                                          const Eigen::MatrixXd& b, const Eigen::VectorXd& o,
                                          const Eigen::MatrixXd& g, double speed) {
  const Eigen::MatrixXd g_inverse = g.llt().solve(Eigen::MatrixXd::Identity(p.r, p.r));
  const Eigen::MatrixXd l = Eigen::LLT<Eigen::MatrixXd>(g_inverse).matrixL();
  far_field::PlaneWaveModel model;
  model.q = a * l / speed;
  // u_k = c L^-1 b_k: a triangular solve
  model.u = speed * l.triangularView<Eigen::Lower>().solve(b.transpose()).transpose();
  model.o = o;
  for (int k = 0; k < p.m; ++k) {
    if (!p.event_used[k]) model.u.row(k).setZero(), model.u(k, 0) = 1.0;
  }
  return model;
}

// 4. The metric upgrade: G from the events' unit directions, then the model
// it gives, refined. A G with eigenvalues at or below zero (noise tipped a
// weakly observed axis, as heights under events near the horizon) leaves
// that axis's scale open: each of a few scales for it is refined, and the
// lowest cost wins. False if G has no positive eigenvalue or is not finite.
bool UpgradeToMetric(const Problem& p, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                     const Eigen::VectorXd& o, double sigma, double speed,
                     far_field::PlaneWaveModel* model) {
  const Eigen::MatrixXd fitted = FitMetric(p, a, b, sigma, speed);
  if (!fitted.allFinite()) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> spectrum(fitted);
  const Eigen::VectorXd eigenvalues = spectrum.eigenvalues();
  const double largest = eigenvalues.maxCoeff();
  if (!(largest > 0.0)) return false;
  double weakest_positive = largest;
  for (int c = 0; c < p.r; ++c) {
    if (eigenvalues(c) > 0.0) weakest_positive = std::min(weakest_positive, eigenvalues(c));
  }
  std::vector<double> scales{1.0};
  if (eigenvalues.minCoeff() <= 1e-6 * largest) scales = {1e-6, 1e-3, 1e-2, 1e-1, 1.0};
  const far_field::ActiveCells cells{&p.t, &p.keep, &p.sensor_used, &p.event_used};
  double best = std::numeric_limits<double>::infinity();
  for (double scale : scales) {
    Eigen::VectorXd lifted = eigenvalues;
    for (int c = 0; c < p.r; ++c) {
      if (lifted(c) <= 1e-6 * largest) lifted(c) = scale * weakest_positive;
    }
    const Eigen::MatrixXd g =
        spectrum.eigenvectors() * lifted.asDiagonal() * spectrum.eigenvectors().transpose();
    far_field::PlaneWaveModel candidate = ModelFromMetric(p, a, b, o, g, speed);
    if (!candidate.q.allFinite() || !candidate.u.allFinite()) continue;
    const double cost = far_field::RefinePlaneWaves(cells, candidate);
    if (cost < best) best = cost, *model = std::move(candidate);
  }
  return std::isfinite(best);
}

// 5. The full model refined, then every cell the screen let in judged by
// its residuals: those within outlier_sigmas robust sigmas (standardised by
// their leverage) are kept, the others rejected, and the model refined
// again until the kept cells stay the same. A good cell an earlier, worse
// fit rejected comes back. Returns the sum of squares.
double RefineAndReject(Problem& p, double typical, double outlier_sigmas,
                       far_field::PlaneWaveModel& model) {
  const far_field::ActiveCells cells{&p.t, &p.keep, &p.sensor_used, &p.event_used};
  double cost = far_field::RefinePlaneWaves(cells, model);
  std::vector<SmallMatrix> tangent(p.m);
  SmallVector x(p.r);
  for (int round = 0; round < kMaxRejectionRounds; ++round) {
    const Eigen::MatrixXd residual =
        (p.t - model.q * model.u.transpose()).rowwise() - model.o.transpose();
    for (int k = 0; k < p.m; ++k) tangent[k] = far_field::TangentBasis(model.u.row(k).transpose());
    // the event's unknowns: its time and its direction's r - 1 tangent steps
    const Eigen::MatrixXd leverage = CellLeverage(
        p, p.r,
        [&](int i, int k) {
          x(0) = 1.0;
          x.tail(p.r - 1) = tangent[k].transpose() * model.q.row(i).transpose();
          return x;
        },
        [&](int, int k) { return SmallVector(model.u.row(k).transpose()); });
    Eigen::MatrixXd standardised;
    const double sigma = StandardiseResiduals(p, residual, leverage, 1e-9 * typical, &standardised);
    Eigen::Matrix<bool, -1, -1> keep = p.screened_in;
    for (int i = 0; i < p.n; ++i) {
      for (int k = 0; k < p.m; ++k) {
        // an event or sensor out of the fit has no model to judge its cells by
        const bool judged = p.event_used[k] && p.sensor_used[i];
        if (keep(i, k) && (judged ? standardised(i, k) > outlier_sigmas * sigma : !p.keep(i, k))) {
          keep(i, k) = false;
        }
      }
    }
    if (keep == p.keep) break;
    p.keep = keep;
    // beyond the share the fit may reject it is refused anyway: no more rounds
    if (keep.count() < (1.0 - kMostRejected) * p.screened_in.count()) break;
    MarkUsable(p);
    cost = far_field::RefinePlaneWaves(cells, model);
  }
  return cost;
}

// Whether the fitted directions span r dimensions: the weakest eigenvalue of
// their mean outer product above 1e-4 (an elevation spread of about 0.6
// degrees in 3D; a band of +-20 degrees gives about 0.04).
bool DirectionsSpan(const Problem& p, const far_field::PlaneWaveModel& model) {
  Eigen::MatrixXd spread = Eigen::MatrixXd::Zero(p.r, p.r);
  int used = 0;
  for (int k = 0; k < p.m; ++k) {
    if (p.event_used[k]) spread += model.u.row(k).transpose() * model.u.row(k), ++used;
  }
  if (used == 0) return false;
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(spread / used).eigenvalues()(0) > 1e-4;
}

// Marks the sensors the events do not place as unused (the fit's own
// position uncertainty, far_field::PositionUncertainties); returns their
// share of the used sensors and stores the RMS uncertainty of the others,
// in speed x time units.
double DropUnplacedSensors(Problem& p, const far_field::PlaneWaveModel& model, double noise,
                           double speed, FarFieldResult* result) {
  const far_field::ActiveCells cells{&p.t, &p.keep, &p.sensor_used, &p.event_used};
  double kept_rms = 0.0;
  const double share = far_field::DropUnplacedSensors(
      p, far_field::PositionUncertainties(cells, model, noise), model.q, &kept_rms);
  result->position_uncertainty = speed * kept_rms;
  return share;
}

void StoreModel(const Problem& p, const far_field::PlaneWaveModel& model, double speed,
                FarFieldResult* result) {
  for (int i = 0; i < p.n; ++i) {
    if (!p.sensor_used[i]) {
      result->unmeasured_sensors.push_back(i);
      continue;
    }
    for (int c = 0; c < p.r; ++c) result->positions(i, c) = speed * model.q(i, c);
  }
  // centred on the sensors placed
  const int placed = p.n - static_cast<int>(result->unmeasured_sensors.size());
  for (int c = 0; c < p.r && placed > 0; ++c) {
    double mean = 0.0;
    for (int i = 0; i < p.n; ++i)
      if (p.sensor_used[i]) mean += result->positions(i, c) / placed;
    for (int i = 0; i < p.n; ++i)
      if (p.sensor_used[i]) result->positions(i, c) -= mean;
  }
  result->event_used = p.event_used;
  for (int k = 0; k < p.m; ++k) {
    if (!p.event_used[k]) continue;
    for (int c = 0; c < p.r; ++c) result->directions(k, c) = model.u(k, c);
  }
}

// The cells of `arrival_times`, all present ones kept, weights 1.
Problem LoadProblem(const Matrix& arrival_times, int dim, FarFieldResult* result) {
  Problem p;
  p.n = arrival_times.rows;
  p.m = arrival_times.cols;
  p.r = dim;
  p.t.resize(p.n, p.m);
  p.keep.resize(p.n, p.m);
  p.weight = Eigen::MatrixXd::Ones(p.n, p.m);
  for (int i = 0; i < p.n; ++i) {
    for (int k = 0; k < p.m; ++k) {
      const double v = arrival_times(i, k);
      p.t(i, k) = v;
      p.keep(i, k) = !std::isnan(v);
      result->cells_observed += p.keep(i, k);
    }
  }
  return p;
}

FarFieldResult FitPlaneWaves(const Matrix& arrival_times, const FarFieldOptions& options) {
  FarFieldResult result;
  result.positions = Matrix(arrival_times.rows, options.dim);
  result.directions = Matrix(arrival_times.cols, options.dim);
  auto fail = [&result](const std::string& message) {
    result.status = MappingStatus::kNotEnoughData;
    result.message = message;
    return result;
  };
  if (arrival_times.rows < options.dim + 2) {
    return fail("the far-field model in " + std::to_string(options.dim) + "D needs at least " +
                std::to_string(options.dim + 2) + " sensors");
  }
  Problem p = LoadProblem(arrival_times, options.dim, &result);
  const double typical = ScreenWildCells(p);
  p.screened_in = p.keep;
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
  const double sse = FitAndReject(p, typical, options.outlier_sigmas, a, b, o);
  // in 1D every direction spans the line: what fails is the model itself
  const std::string not_spanned =
      p.r == 1 ? "the events do not fit plane waves along a line (the array is not 1D); try "
                 "--dim 2 or 3"
               : "the events' directions do not span " + std::to_string(p.r) +
                     " dimensions (they lie in a plane or along a line); try a lower --dim";
  if (!FactorsSpanned(p, a, b, sse, used_events)) return fail(not_spanned);
  far_field::PlaneWaveModel model;
  const double sigma = std::sqrt(sse / static_cast<double>(std::max<int64_t>(KeptCells(p), 1)));
  if (!UpgradeToMetric(p, a, b, o, sigma, options.speed, &model)) return fail(not_spanned);
  const double cost = RefineAndReject(p, typical, options.outlier_sigmas, model);
  for (int i = 0; i < p.n; ++i) {  // screened out or rejected, once and for all
    for (int k = 0; k < p.m; ++k) result.cells_rejected += !std::isnan(p.t(i, k)) && !p.keep(i, k);
  }
  // a model that holds for wild cells only is one that fits a few: refused
  if (result.cells_rejected > kMostRejected * result.cells_observed) {
    return fail("the far-field model fits only " +
                std::to_string(100 - (100 * result.cells_rejected) / result.cells_observed) +
                "% of the cells (the rest lie off any plane wave): wild values, sources near the "
                "array, or too few sensors heard each event");
  }
  if (!DirectionsSpan(p, model)) return fail(not_spanned);
  const int64_t kept = KeptCells(p);
  result.residual_rms = kept ? std::sqrt(cost / static_cast<double>(kept)) : 0.0;
  if (DropUnplacedSensors(p, model, result.residual_rms, options.speed, &result) >= 0.5) {
    return fail("the events' directions do not span " + std::to_string(p.r) +
                (p.r == 1 ? " dimension" : " dimensions") +
                " well enough to place the sensors (their expected position errors exceed " +
                std::to_string(std::lround(100 * kMostUncertainty)) + "% of the array's size); " +
                (p.r == 1 ? "try more events" : "try a lower --dim or more events"));
  }
  if (!model.q.allFinite() || !std::isfinite(cost)) {
    result.status = MappingStatus::kFailed;
    result.message = "the far-field fit did not converge";
    return result;
  }
  StoreModel(p, model, options.speed, &result);
  return result;
}

}  // namespace
}  // namespace far_field

FarFieldResult FitFarField(const Matrix& arrival_times, const FarFieldOptions& options) {
  if (options.dim < 1 || options.dim > 3) throw std::invalid_argument("dim must be 1, 2 or 3");
  if (!(options.speed > 0.0) || !std::isfinite(options.speed)) {
    throw std::invalid_argument("the wave speed must be a finite number > 0");
  }
  return far_field::FitPlaneWaves(arrival_times, options);
}

}  // namespace bodyschema
