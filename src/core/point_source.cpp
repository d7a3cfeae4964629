// The point-source fit (point_source.hpp; docs/method.md, "Point-source
// events"): 1. the coarse screen of wild cells, 2. two starts for the
// sensors (the pairwise statistic's layout, the far-field fit's), each
// through 3. every event located with the sensors fixed and Huber's fit, and
// 4. rejection by standardised residuals with the sensors relocated and
// Levenberg-Marquardt over every unknown, until the kept cells settle; the
// start that fits best kept; 5. the checks.
#include "bodyschema/point_source.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bodyschema/arrivals.hpp"
#include "bodyschema/far_field.hpp"
#include "far_field_problem.hpp"
#include "point_source_model.hpp"

namespace bodyschema {
namespace point_source {
namespace {

using far_field::Problem;
using least_squares::SmallVector;

// A model with the sensors at `layout` (n x d, time units) and every event
// a plane wave along the first axis until it is located.
PointSourceModel ModelAt(const Eigen::MatrixXd& layout, int m) {
  PointSourceModel model;
  model.q = layout;
  model.u = Eigen::MatrixXd::Zero(m, layout.cols());
  model.u.col(0).setOnes();
  model.rho = Eigen::VectorXd::Zero(m);
  model.o = Eigen::VectorXd::Zero(m);
  return model;
}

// 2. The sensors' starts, in time units: the pairwise statistic's layout
// (each pair's upper |t_j - t_i|, near |p_i - p_j| / c for sources all
// around, as on a skin), and the far-field fit's (sources far from the
// array, as in a room). A start that fails is left out; with none, the
// pairwise one's message.
std::vector<Eigen::MatrixXd> StartLayouts(const Problem& p, const Matrix& arrival_times,
                                          std::string* message) {
  std::vector<Eigen::MatrixXd> layouts;
  ArrivalEstimator pairs(p.n, p.r, ArrivalStatistic::kUpper);
  std::vector<double> times(p.n);
  for (int k = 0; k < p.m; ++k) {
    if (!p.event_used[k]) continue;
    for (int i = 0; i < p.n; ++i) times[i] = p.keep(i, k) ? p.t(i, k) : std::nan("");
    pairs.AddEvent(times);
  }
  const ArrivalSnapshot start = pairs.TakeSnapshot();
  if (start.status == MappingStatus::kOk) {
    layouts.emplace_back(p.n, p.r);
    for (int i = 0; i < p.n; ++i) {
      for (int c = 0; c < p.r; ++c) layouts.back()(i, c) = start.positions(i, c);
    }
  } else {
    *message = start.message;
  }
  FarFieldOptions far;
  far.dim = p.r;  // speed 1: positions in time units
  const FarFieldResult plane_waves = FitFarField(arrival_times, far);
  if (plane_waves.status == MappingStatus::kOk) {
    layouts.emplace_back(p.n, p.r);
    for (int i = 0; i < p.n; ++i) {
      for (int c = 0; c < p.r; ++c) layouts.back()(i, c) = plane_waves.positions(i, c);
    }
  }
  return layouts;
}

// Each cell's leverage in its event's fit (o_k, u_k, rho_k) plus its sensor's.
Eigen::MatrixXd PointSourceLeverage(const Problem& p, const PointSourceModel& model) {
  SmallVector g(p.r), h(p.r + 1);
  return far_field::CellLeverage(
      p, p.r + 1,
      [&](int i, int k) {
        CellDerivatives(model, i, k, &g, &h);
        return h;
      },
      [&](int i, int k) {
        CellDerivatives(model, i, k, &g, &h);
        return g;
      });
}

// Huber's fit (weights 1 within kHuber robust sigmas, kHuber sigma / |r|
// beyond) until sigma settles: the wild cells the screen let through pull a
// least-squares fit, and a rejection judged on that fit drops good cells
// that the next fits take many rounds to give back.
constexpr double kHuber = 2.0;
constexpr int kHuberPasses = 10;

double FitHuber(Problem& p, double typical, PointSourceModel& model) {
  const ActiveCells weighted{&p.t, &p.keep, &p.sensor_used, &p.event_used, &p.weight};
  double previous = 0.0;
  for (int pass = 0; pass <= kHuberPasses; ++pass) {
    // the weights from the fit so far, the start's first: an unweighted fit
    // of few events bends the whole layout towards its wild cells
    const Eigen::MatrixXd residual = PointSourceResiduals(p.t, model);
    std::vector<double> magnitudes;
    for (int i = 0; i < p.n; ++i) {
      for (int k = 0; k < p.m; ++k) {
        if (far_field::Active(p, i, k)) magnitudes.push_back(std::abs(residual(i, k)));
      }
    }
    const double sigma = far_field::RobustSigma(magnitudes, 1e-9 * typical);
    if (pass > 0 && std::abs(sigma - previous) < 0.01 * sigma) break;
    previous = sigma;
    for (int i = 0; i < p.n; ++i) {
      for (int k = 0; k < p.m; ++k) {
        const double r = std::abs(residual(i, k));
        p.weight(i, k) = r <= kHuber * sigma ? 1.0 : kHuber * sigma / r;
      }
    }
    if (pass < kHuberPasses) RefinePointSources(weighted, model);
  }
  p.weight.setOnes();
  return previous;
}

// 3. Each event located from the start, and Huber's fit; returns its
// robust sigma (time units).
double LocateAndFitHuber(Problem& p, double typical, PointSourceModel& model) {
  const ActiveCells cells{&p.t, &p.keep, &p.sensor_used, &p.event_used};
  for (int k = 0; k < p.m; ++k) {
    if (p.event_used[k]) LocateSource(cells, k, model);
  }
  const double sigma = FitHuber(p, typical, model);
  return sigma;
}

// 4. Every screened cell judged by its standardised residual in the fit so
// far (Huber's first: an unweighted fit with the wild cells in would bend
// and hide them), as the far-field fit does; then the events not yet
// located are, the sensors relocated, and all refined, until the kept
// cells stay the same. Returns the sum of squares.
double RefineAndReject(Problem& p, double typical, double outlier_sigmas, PointSourceModel& model) {
  const ActiveCells cells{&p.t, &p.keep, &p.sensor_used, &p.event_used};
  const ActiveCells screened{&p.t, &p.screened_in, &p.sensor_used, &p.event_used};
  std::vector<uint8_t> located = p.event_used;  // by LocateAndFitHuber
  Eigen::Matrix<bool, -1, -1> before = p.keep;  // the cells kept two rounds ago
  double cost = PointSourceCost(cells, model);
  for (int round = 0; round < far_field::kMaxRejectionRounds; ++round) {
    Eigen::MatrixXd standardised;
    const double sigma = far_field::StandardiseResiduals(p, PointSourceResiduals(p.t, model),
                                                         PointSourceLeverage(p, model),
                                                         1e-9 * typical, &standardised);
    Eigen::Matrix<bool, -1, -1> keep = p.screened_in;
    for (int i = 0; i < p.n; ++i) {
      for (int k = 0; k < p.m; ++k) {
        // an event or sensor out of the fit has no model to judge its cells by
        const bool judged = located[k] && p.sensor_used[i];
        if (keep(i, k) && (judged ? standardised(i, k) > outlier_sigmas * sigma : !p.keep(i, k))) {
          keep(i, k) = false;
        }
      }
    }
    // settled, or swapping a few cells in and out for ever
    if (round > 0 && (keep == p.keep || keep == before)) break;
    before = p.keep;
    p.keep = keep;
    // beyond the share the fit may reject it is refused anyway: no more rounds
    if (keep.count() < (1.0 - far_field::kMostRejected) * p.screened_in.count()) break;
    far_field::MarkUsable(p);
    for (int k = 0; k < p.m; ++k) {
      if (p.event_used[k] && !located[k]) LocateSource(cells, k, model), located[k] = 1;
    }
    for (int i = 0; i < p.n; ++i) {
      if (p.sensor_used[i]) LocateSensor(screened, i, model);
    }
    cost = RefinePointSources(cells, model);
  }
  return cost;
}

// The RMS distance of the sensors in use from their centroid.
double RmsRadius(const Problem& p, const Eigen::MatrixXd& layout) {
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(layout.cols());
  int used = 0;
  for (int i = 0; i < p.n; ++i) {
    if (p.sensor_used[i]) mean += layout.row(i), ++used;
  }
  if (used == 0) return 0.0;
  mean /= used;
  double sum = 0.0;
  for (int i = 0; i < p.n; ++i) {
    if (p.sensor_used[i]) sum += (layout.row(i) - mean).squaredNorm();
  }
  return std::sqrt(sum / used);
}

// The most a fit may grow the layout from the smaller of its starts (the
// pairwise statistic's shrinks it, by at most about 1.5 on skins and rooms).
constexpr double kMostGrowth = 3.0;

// The robust sigma of the residuals over every screened cell of the events
// and sensors in use: how well a fit explains the table, whatever it rejected.
double ScreenedSigma(const Problem& p, const PointSourceModel& model, double typical) {
  const Eigen::MatrixXd residual = PointSourceResiduals(p.t, model);
  std::vector<double> magnitudes;
  for (int i = 0; i < p.n; ++i) {
    for (int k = 0; k < p.m; ++k) {
      if (p.screened_in(i, k) && p.event_used[k] && p.sensor_used[i]) {
        magnitudes.push_back(std::abs(residual(i, k)));
      }
    }
  }
  return far_field::RobustSigma(magnitudes, 1e-9 * typical);
}

// Marks the sensors the events do not place as unused (as in the far-field
// fit); returns their share and stores the RMS uncertainty of the others in
// speed x time units.
double DropUnplacedSensors(Problem& p, const PointSourceModel& model, double noise, double speed,
                           PointSourceResult* result) {
  const ActiveCells cells{&p.t, &p.keep, &p.sensor_used, &p.event_used};
  double kept_rms = 0.0;
  const double share = far_field::DropUnplacedSensors(
      p, PointSourceUncertainties(cells, model, noise), model.q, &kept_rms);
  result->position_uncertainty = speed * kept_rms;
  return share;
}

// A source beyond this many RMS radii of the array is a plane wave to it:
// its direction is known, its place is not.
constexpr double kFarthestPlaced = 1000.0;

void StoreModel(const Problem& p, const PointSourceModel& model, double speed,
                PointSourceResult* result) {
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(p.r);
  int placed = 0;
  for (int i = 0; i < p.n; ++i) {
    if (p.sensor_used[i]) mean += model.q.row(i), ++placed;
  }
  if (placed > 0) mean /= placed;  // centred on the sensors placed
  double radius = 0.0;
  for (int i = 0; i < p.n; ++i) {
    if (!p.sensor_used[i]) {
      result->unmeasured_sensors.push_back(i);
      continue;
    }
    radius += (model.q.row(i) - mean).squaredNorm() / placed;
    for (int c = 0; c < p.r; ++c) result->positions(i, c) = speed * (model.q(i, c) - mean(c));
  }
  radius = std::sqrt(radius);
  result->event_used = p.event_used;
  result->source_far.assign(p.m, 0);
  for (int k = 0; k < p.m; ++k) {
    if (!p.event_used[k]) continue;
    const Eigen::RowVectorXd u = model.u.row(k);
    if (model.rho(k) * radius * kFarthestPlaced <= 1.0) {
      result->source_far[k] = 1;
      // the time its wave front crossed the sensors' centroid
      result->emission_times[k] = model.o(k) - u.dot(mean);
      for (int c = 0; c < p.r; ++c) result->source_directions(k, c) = u(c);
      continue;
    }
    const Eigen::RowVectorXd place = u / model.rho(k) - mean;
    result->emission_times[k] = model.o(k) - 1.0 / model.rho(k);
    const Eigen::RowVectorXd direction = place.normalized();
    for (int c = 0; c < p.r; ++c) {
      result->sources(k, c) = speed * place(c);
      result->source_directions(k, c) = direction(c);
    }
  }
}

// Each start through the whole fit (steps 3-4); the one whose residuals over
// every screened cell are smallest (robustly: whatever each rejected) is kept
// in p and *model. Returns its sum of squares.
double FitBestStart(Problem& p, const std::vector<Eigen::MatrixXd>& starts, double typical,
                    double outlier_sigmas, PointSourceModel* model) {
  Problem chosen;
  double cost = 0.0, best = std::numeric_limits<double>::infinity();
  for (const Eigen::MatrixXd& layout : starts) {
    Problem trial = p;
    PointSourceModel candidate = ModelAt(layout, p.m);
    LocateAndFitHuber(trial, typical, candidate);
    const double trial_cost = RefineAndReject(trial, typical, outlier_sigmas, candidate);
    const double sigma = ScreenedSigma(trial, candidate, typical);
    if (sigma < best) {
      best = sigma, cost = trial_cost;
      *model = std::move(candidate), chosen = std::move(trial);
    }
  }
  p = std::move(chosen);
  return cost;
}

// The timing noise behind residuals of RMS `residual_rms` over `kept` cells:
// larger by the fit's unknowns' share of the cells.
double NoiseBehindResiduals(const Problem& p, double residual_rms, int64_t kept) {
  int events = 0, sensors = 0;
  for (uint8_t used : p.event_used) events += used;
  for (uint8_t used : p.sensor_used) sensors += used;
  const double cells = static_cast<double>(kept);
  const double unknowns = sensors * p.r + events * (p.r + 1) - p.r * (p.r + 1) / 2;
  return cells > unknowns ? residual_rms * std::sqrt(cells / (cells - unknowns)) : residual_rms;
}

Problem LoadProblem(const Matrix& arrival_times, int dim, PointSourceResult* result) {
  Problem p;
  p.n = arrival_times.rows;
  p.m = arrival_times.cols;
  p.r = dim;
  p.event_unknowns = dim + 1;
  p.t.resize(p.n, p.m);
  p.keep.resize(p.n, p.m);
  p.weight = Eigen::MatrixXd::Ones(p.n, p.m);
  for (int i = 0; i < p.n; ++i) {
    for (int k = 0; k < p.m; ++k) {
      p.t(i, k) = arrival_times(i, k);
      p.keep(i, k) = !std::isnan(p.t(i, k));
      result->cells_observed += p.keep(i, k);
    }
  }
  return p;
}

PointSourceResult Fit(const Matrix& arrival_times, const PointSourceOptions& options) {
  PointSourceResult result;
  const int d = options.dim;
  result.positions = Matrix(arrival_times.rows, d);
  result.sources = Matrix(arrival_times.cols, d);
  result.source_directions = Matrix(arrival_times.cols, d);
  result.emission_times.assign(arrival_times.cols, 0.0);
  result.source_far.assign(arrival_times.cols, 0);
  auto fail = [&result](const std::string& message) {
    result.status = MappingStatus::kNotEnoughData;
    result.message = message;
    return result;
  };
  const std::string model_name = "the point-source model in " + std::to_string(d) + "D";
  if (arrival_times.rows < d + 2) {
    return fail(model_name + " needs at least " + std::to_string(d + 2) + " sensors");
  }
  Problem p = LoadProblem(arrival_times, d, &result);
  const double typical = far_field::ScreenWildCells(p);
  p.screened_in = p.keep;
  far_field::MarkUsable(p);
  const int used_events = static_cast<int>(std::count(p.event_used.begin(), p.event_used.end(), 1));
  if (used_events < d + 2) {
    return fail(model_name + " needs at least " + std::to_string(d + 2) + " events heard by " +
                std::to_string(d + 2) + " or more sensors; there are " +
                std::to_string(used_events));
  }
  std::string message;
  const std::vector<Eigen::MatrixXd> starts = StartLayouts(p, arrival_times, &message);
  if (starts.empty()) return fail(message);
  PointSourceModel model;
  const double cost = FitBestStart(p, starts, typical, options.outlier_sigmas, &model);
  for (int i = 0; i < p.n; ++i) {  // screened out or rejected, once and for all
    for (int k = 0; k < p.m; ++k) result.cells_rejected += !std::isnan(p.t(i, k)) && !p.keep(i, k);
  }
  if (result.cells_rejected > far_field::kMostRejected * result.cells_observed) {
    return fail("the point-source model fits only " +
                std::to_string(100 - (100 * result.cells_rejected) / result.cells_observed) +
                "% of the cells (the rest lie off any point source): wild values, plane waves "
                "(try --model far-field), or too few sensors heard each event");
  }
  const int64_t kept = far_field::KeptCells(p);
  result.residual_rms = kept ? std::sqrt(cost / static_cast<double>(kept)) : 0.0;
  const double noise = NoiseBehindResiduals(p, result.residual_rms, kept);
  if (DropUnplacedSensors(p, model, noise, options.speed, &result) >= 0.5) {
    return fail(
        "the events do not place the sensors well enough (their expected position "
        "errors exceed " +
        std::to_string(std::lround(100 * far_field::kMostUncertainty)) +
        "% of the array's size): events from more places, or a lower --dim");
  }
  // a fit that ran away (on few events with many wild cells) grows the
  // layout far beyond its starts (the smaller: a start can run away too)
  double start_radius = std::numeric_limits<double>::infinity();
  for (const Eigen::MatrixXd& layout : starts) {
    start_radius = std::min(start_radius, RmsRadius(p, layout));
  }
  const double growth = RmsRadius(p, model.q) / start_radius;
  if (!model.q.allFinite() || !model.u.allFinite() || !model.rho.allFinite() ||
      !std::isfinite(cost) || !(growth <= kMostGrowth)) {
    result.status = MappingStatus::kFailed;
    result.message =
        "the point-source fit did not converge (the layout ran away from its start): too few "
        "events for the sensors, or too many wild cells";
    return result;
  }
  StoreModel(p, model, options.speed, &result);
  return result;
}

}  // namespace
}  // namespace point_source

PointSourceResult FitPointSources(const Matrix& arrival_times, const PointSourceOptions& options) {
  if (options.dim < 2 || options.dim > 3) {
    throw std::invalid_argument("the point-source model needs dim 2 or 3");
  }
  if (!(options.speed > 0.0) || !std::isfinite(options.speed)) {
    throw std::invalid_argument("the wave speed must be a finite number > 0");
  }
  return point_source::Fit(arrival_times, options);
}

}  // namespace bodyschema
