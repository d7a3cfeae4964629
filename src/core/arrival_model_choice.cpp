// `--model auto`: both metric fits, scored on the same cells
// (arrival_model_choice.hpp; docs/method.md, "Choosing the model").
#include "bodyschema/arrival_model_choice.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "bodyschema/format.hpp"
#include "far_field_problem.hpp"

namespace bodyschema {

// a named namespace: the core builds as one translation unit
namespace model_choice {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTrimSigmas = 4.0;  // cells beyond it are wild, not the model's misfit

// Each cell's travel time under a fit (sensors x events): the part of its
// arrival time that the sensor's place explains.
Matrix FarFieldTravel(const FarFieldResult& fit, double speed) {
  const int n = fit.positions.rows, m = fit.directions.rows, dim = fit.positions.cols;
  Matrix travel(n, m);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < m; ++k) {
      double along = 0.0;
      for (int c = 0; c < dim; ++c) along += fit.positions(i, c) * fit.directions(k, c);
      travel(i, k) = along / speed;
    }
  }
  return travel;
}

Matrix PointSourceTravel(const PointSourceResult& fit, double speed) {
  const int n = fit.positions.rows, m = fit.sources.rows, dim = fit.positions.cols;
  Matrix travel(n, m);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < m; ++k) {
      double squared = 0.0, along = 0.0;
      for (int c = 0; c < dim; ++c) {
        const double d = fit.positions(i, c) - fit.sources(k, c);
        squared += d * d;
        along += fit.positions(i, c) * fit.source_directions(k, c);
      }
      // a far source is a plane wave travelling towards -direction
      travel(i, k) = fit.source_far[k] ? -along / speed : std::sqrt(squared) / speed;
    }
  }
  return travel;
}

// arrival time - travel time - the event's median of those, for the events
// in `events` and the sensors placed; NaN elsewhere.
Matrix Residuals(const Matrix& times, const Matrix* travel, const std::vector<uint8_t>& events,
                 const std::vector<int>& unplaced) {
  const int n = times.rows, m = times.cols;
  std::vector<uint8_t> placed(n, 1);
  for (int i : unplaced) placed[i] = 0;
  Matrix residuals(n, m, kNaN);
  std::vector<double> column;
  for (int k = 0; k < m; ++k) {
    if (!events[k]) continue;
    column.clear();
    for (int i = 0; i < n; ++i) {
      const double t = times(i, k);
      if (std::isnan(t) || !placed[i]) continue;
      residuals(i, k) = t - (travel ? (*travel)(i, k) : 0.0);
      column.push_back(residuals(i, k));
    }
    const double median = far_field::Median(column);
    for (int i = 0; i < n; ++i) residuals(i, k) -= median;  // NaN stays NaN
  }
  return residuals;
}

// 1.4826 x the median |r| over the present cells of the events in `events`,
// and how many there are.
double RobustScale(const Matrix& residuals, const std::vector<uint8_t>& events, int64_t* cells) {
  std::vector<double> absolute;
  for (int i = 0; i < residuals.rows; ++i) {
    for (int k = 0; k < residuals.cols; ++k) {
      if (events[k] && !std::isnan(residuals(i, k))) absolute.push_back(std::abs(residuals(i, k)));
    }
  }
  if (cells) *cells = static_cast<int64_t>(absolute.size());
  return 1.4826 * far_field::Median(absolute);
}

// The correlation of each placed sensor's residuals with its nearest placed
// neighbour's, over the events both heard, cells within kTrimSigmas.
double NeighbourCorrelation(const Matrix& residuals, const Matrix& positions, double sigma) {
  const int n = residuals.rows, m = residuals.cols, dim = positions.cols;
  auto usable = [&](int i, int k) {
    return !std::isnan(residuals(i, k)) && std::abs(residuals(i, k)) <= kTrimSigmas * sigma;
  };
  double cross = 0.0, own = 0.0, theirs = 0.0;
  for (int i = 0; i < n; ++i) {
    int nearest = -1;
    double nearest_squared = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j) {
      double squared = 0.0;
      for (int c = 0; c < dim; ++c) squared += std::pow(positions(i, c) - positions(j, c), 2);
      if (j != i && squared < nearest_squared) nearest = j, nearest_squared = squared;
    }
    for (int k = 0; nearest >= 0 && k < m; ++k) {
      if (!usable(i, k) || !usable(nearest, k)) continue;
      cross += residuals(i, k) * residuals(nearest, k);
      own += residuals(i, k) * residuals(i, k);
      theirs += residuals(nearest, k) * residuals(nearest, k);
    }
  }
  return own > 0.0 && theirs > 0.0 ? cross / std::sqrt(own * theirs) : 0.0;
}

// Each event's residuals regressed on [1, its sensors' fitted positions]
// (cells within kTrimSigmas; events with dim + 3 of them): the pooled F
// statistic, the variance per regressor over the variance per remaining
// degree of freedom. 0 where no event qualifies.
double PositionTrend(const Matrix& residuals, const Matrix& positions, double sigma) {
  const int n = residuals.rows, m = residuals.cols, dim = positions.cols;
  double explained = 0.0, remaining = 0.0, explained_dof = 0.0, remaining_dof = 0.0;
  Eigen::MatrixXd design(n, dim + 1);  // each event's rows on top
  Eigen::VectorXd y(n);
  for (int k = 0; k < m; ++k) {
    int rows = 0;
    for (int i = 0; i < n; ++i) {
      const double r = residuals(i, k);
      if (std::isnan(r) || std::abs(r) > kTrimSigmas * sigma) continue;
      design(rows, 0) = 1.0;
      for (int c = 0; c < dim; ++c) design(rows, c + 1) = positions(i, c);
      y(rows++) = r;
    }
    if (rows < dim + 3) continue;
    const auto a = design.topRows(rows);
    const auto b = y.head(rows);
    const Eigen::VectorXd coefficients = a.colPivHouseholderQr().solve(b);
    const double total = (b.array() - b.mean()).matrix().squaredNorm();
    const double left = (b - a * coefficients).squaredNorm();
    explained += std::max(total - left, 0.0);
    remaining += left;
    explained_dof += dim;
    remaining_dof += rows - dim - 1;
  }
  if (explained_dof == 0.0 || remaining <= 0.0) return 0.0;
  return (explained / explained_dof) / (remaining / remaining_dof);
}

struct Scored {
  ArrivalModelScore score;
  Matrix residuals;
  std::vector<uint8_t> events;
  double spread = 0.0;       // the times' robust spread about their events' medians
  int event_parameters = 0;  // each event's unknowns
};

template <typename Fit>
Scored Score(const Matrix& times, const Fit& fit, const Matrix& travel, int event_parameters) {
  Scored scored;  // of a fit whose status is kOk
  scored.event_parameters = event_parameters;
  scored.score.fitted = true;
  scored.events = fit.event_used;
  scored.residuals = Residuals(times, &travel, fit.event_used, fit.unmeasured_sensors);
  scored.spread = RobustScale(Residuals(times, nullptr, fit.event_used, fit.unmeasured_sensors),
                              fit.event_used, nullptr);
  const double sigma = RobustScale(scored.residuals, fit.event_used, nullptr);
  scored.score.residual_share = scored.spread > 0.0 ? sigma / scored.spread : 1.0;
  scored.score.neighbour_correlation = NeighbourCorrelation(scored.residuals, fit.positions, sigma);
  scored.score.position_trend = PositionTrend(scored.residuals, fit.positions, sigma);
  return scored;
}

// The information criterion over the events both fits used.
void Compare(Scored* a, Scored* b) {
  std::vector<uint8_t> common(a->events.size());
  for (size_t k = 0; k < common.size(); ++k) common[k] = a->events[k] && b->events[k];
  const double events = static_cast<double>(std::count(common.begin(), common.end(), 1));
  for (Scored* s : {a, b}) {
    int64_t cells = 0;
    const double sigma = RobustScale(s->residuals, common, &cells);
    const double n = std::max<double>(static_cast<double>(cells), 2.0);
    // a floor of the times' own precision, so exact tables compare by the
    // penalty (and of the smallest double, where most cells sit on their
    // event's median and even the spread is 0: the logarithm stays finite)
    const double floored = std::max({sigma, 1e-9 * s->spread, 1e-150});
    s->score.criterion =
        n * std::log(floored * floored) + events * s->event_parameters * std::log(n);
  }
}

std::string Describe(const char* name, const ArrivalModelScore& score, const std::string& refusal) {
  if (!score.fitted) return std::string(name) + " refused (" + refusal + ")";
  return std::string(name) + ": residual " + FormatNumber(score.residual_share, 3) +
         " of the times' spread, neighbours' residuals correlated " +
         FormatNumber(score.neighbour_correlation, 2) + ", trend along the sensors F " +
         FormatNumber(score.position_trend, 3);
}

bool Keeps(const ArrivalModelScore& score) {
  return score.fitted && (score.residual_share <= kAnyResidualShare ||
                          (score.residual_share <= kNoiseResidualShare &&
                           score.neighbour_correlation <= kNoiseCorrelation &&
                           score.position_trend <= kNoiseTrend));
}

// Sets choice->model: the fit with the lower criterion (or the only one),
// if Keeps() it. Returns the clause that says why.
std::string Decide(bool both, ArrivalModelChoice* choice) {
  const ArrivalModelScore& far = choice->far_field;
  const ArrivalModelScore& point = choice->point_source;
  ArrivalModelKind best = ArrivalModelKind::kPairwise;
  if (both) {
    best = point.criterion < far.criterion ? ArrivalModelKind::kPointSource
                                           : ArrivalModelKind::kFarField;
  } else if (far.fitted) {
    best = ArrivalModelKind::kFarField;
  } else if (point.fitted) {
    best = ArrivalModelKind::kPointSource;
  }
  choice->model = ArrivalModelKind::kPairwise;
  if (best == ArrivalModelKind::kPairwise) return "neither model fits: both refused the table";
  const std::string name = EnumNameOf(kArrivalModelKindNames, best);
  const ArrivalModelScore& kept = best == ArrivalModelKind::kFarField ? far : point;
  if (!Keeps(kept)) {
    return "neither model fits: the better, " + name + ", leaves a residual " +
           (kept.residual_share > kNoiseResidualShare ? "of over half the times' spread"
                                                      : "that is systematic, not noise");
  }
  choice->model = best;
  if (!both) return name + " (the only model that fits)";
  return name + " (the lower information criterion, by " +
         FormatNumber(std::abs(far.criterion - point.criterion), 3) + ")";
}

}  // namespace model_choice

ArrivalModelChoice ChooseArrivalModel(const Matrix& arrival_times, int dim, double speed) {
  using namespace model_choice;  // NOLINT(build/namespaces): this file's helpers
  if (dim < 1 || dim > 3) throw std::invalid_argument("ChooseArrivalModel: dim must be 1, 2 or 3");
  ArrivalModelChoice choice;
  FarFieldOptions far_options;
  far_options.dim = dim;
  far_options.speed = speed;
  choice.far_field_fit = FitFarField(arrival_times, far_options);
  if (dim >= 2) {
    PointSourceOptions point_options;
    point_options.dim = dim;
    point_options.speed = speed;
    choice.point_source_fit = FitPointSources(arrival_times, point_options);
  } else {
    choice.point_source_fit.status = MappingStatus::kNotEnoughData;
    choice.point_source_fit.message = "point sources need dim 2 or 3";
  }
  const FarFieldResult& far = choice.far_field_fit;
  const PointSourceResult& point = choice.point_source_fit;
  Scored far_scored = far.status == MappingStatus::kOk
                          ? Score(arrival_times, far, FarFieldTravel(far, speed), dim)
                          : Scored{};
  Scored point_scored = point.status == MappingStatus::kOk
                            ? Score(arrival_times, point, PointSourceTravel(point, speed), dim + 1)
                            : Scored{};
  const bool both = far_scored.score.fitted && point_scored.score.fitted;
  if (both) Compare(&far_scored, &point_scored);
  choice.far_field = far_scored.score;
  choice.point_source = point_scored.score;

  const std::string verdict = Decide(both, &choice);
  choice.reason = verdict + "; " + Describe("far-field", choice.far_field, far.message) + "; " +
                  Describe("point-source", choice.point_source, point.message);
  return choice;
}

}  // namespace bodyschema
