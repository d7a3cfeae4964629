// Levenberg-Marquardt and source location for the point-source model
// (point_source_model.hpp). With s = |rho q - u|:
//   f = (rho |q|^2 - 2 u . q) / (s + 1)          (= (s - 1) / rho, stable)
//   df/dq = g = (rho q - u) / s                 (the source-to-sensor bearing)
//   df/d(tangent step of u) = -B^T q / s        (u <- normalise(u + B delta))
//   df/drho = (|q|^2 + (u . q) f) / (s (s + 1))  (|q|^2 - (u . q)^2) / 2 at rho = 0
#include "point_source_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "far_field_problem.hpp"

namespace bodyschema::point_source {

namespace {

// An event's cells beyond this many robust sigmas of its own residuals are
// left out of its location (4: a normal cell's chance is 6e-5).
constexpr double kTrim = 4.0;

// The cells of `heard` within kTrim robust sigmas of their residuals'
// magnitudes (the same order).
std::vector<int> Trimmed(const std::vector<int>& heard, const std::vector<double>& magnitudes) {
  const double sigma = far_field::RobustSigma(magnitudes, 0.0);
  std::vector<int> trimmed;
  for (size_t a = 0; a < heard.size(); ++a) {
    if (magnitudes[a] <= kTrim * sigma) trimmed.push_back(heard[a]);
  }
  return trimmed;
}

double Delay(const SmallVector& q, const SmallVector& u, double rho, double* s) {
  *s = (rho * q - u).norm();
  return (rho * q.squaredNorm() - 2.0 * u.dot(q)) / (*s + 1.0);
}

// g and h of one cell given its event's tangent basis; a sensor at the
// source (s = 0) has no derivative there, and its cell fixes only the time.
void Derivatives(const SmallVector& q, const SmallVector& u, double rho, const SmallMatrix& tangent,
                 SmallVector* g, SmallVector* h) {
  const int d = static_cast<int>(q.size());
  double s = 0.0;
  const double f = Delay(q, u, rho, &s);
  g->resize(d);
  h->resize(d + 1);
  (*h)(0) = 1.0;
  if (s <= 1e-12) {
    g->setZero();
    h->tail(d).setZero();
    return;
  }
  *g = (rho * q - u) / s;
  h->segment(1, d - 1) = -tangent.transpose() * q / s;
  (*h)(d) = (q.squaredNorm() + u.dot(q) * f) / (s * (s + 1.0));
}

struct EventUnknowns {
  double o = 0.0, rho = 0.0;
  SmallVector u;
};

// u moved by a tangent step, rho kept >= 0 (a negative one is a wave that
// converges on its source: not a source).
EventUnknowns Moved(const EventUnknowns& at, const SmallMatrix& tangent, const SmallVector& step) {
  const int d = static_cast<int>(at.u.size());
  EventUnknowns next = at;
  next.o += step(0);
  next.u = (at.u + tangent * step.segment(1, d - 1)).normalized();
  next.rho = std::max(at.rho + step(d), 0.0);
  return next;
}

}  // namespace

double ArrivalDelay(const SmallVector& q, const SmallVector& u, double rho) {
  double s = 0.0;
  return Delay(q, u, rho, &s);
}

Eigen::MatrixXd PointSourceResiduals(const Eigen::MatrixXd& t, const PointSourceModel& model) {
  Eigen::MatrixXd residual(t.rows(), t.cols());
  for (int k = 0; k < t.cols(); ++k) {
    const SmallVector u = model.u.row(k).transpose();
    for (int i = 0; i < t.rows(); ++i) {
      residual(i, k) = t(i, k) - model.o(k) -
                       ArrivalDelay(SmallVector(model.q.row(i).transpose()), u, model.rho(k));
    }
  }
  return residual;
}

double PointSourceCost(const ActiveCells& cells, const PointSourceModel& model) {
  double cost = 0.0;
  for (int k = 0; k < cells.t->cols(); ++k) {
    const SmallVector u = model.u.row(k).transpose();
    for (int i = 0; i < cells.t->rows(); ++i) {
      if (!cells.Active(i, k)) continue;
      const double r = (*cells.t)(i, k) - model.o(k) -
                       ArrivalDelay(SmallVector(model.q.row(i).transpose()), u, model.rho(k));
      cost += cells.Weight(i, k) * r * r;
    }
  }
  return cost;
}

void CellDerivatives(const PointSourceModel& model, int i, int k, SmallVector* g, SmallVector* h) {
  const SmallVector u = model.u.row(k).transpose();
  Derivatives(model.q.row(i).transpose(), u, model.rho(k), far_field::TangentBasis(u), g, h);
}

namespace {

struct PointSourceBlocks {
  least_squares::EliminationBlocks equations;
  std::vector<SmallMatrix> tangent;
};

PointSourceBlocks BuildPointSourceBlocks(const ActiveCells& cells, const PointSourceModel& model) {
  const int n = static_cast<int>(cells.t->rows()), m = static_cast<int>(cells.t->cols());
  const int d = static_cast<int>(model.q.cols());
  PointSourceBlocks blocks{least_squares::EliminationBlocks(n, m, d, d + 1),
                           std::vector<SmallMatrix>(m)};
  SmallVector g(d), h(d + 1);
  for (int k = 0; k < m; ++k) {
    if (!(*cells.event_used)[k]) continue;
    const SmallVector u = model.u.row(k).transpose();
    blocks.tangent[k] = far_field::TangentBasis(u);
    // a plane wave whose fit would go past rho = 0 keeps rho = 0 this step
    // (the bound held by the step, not by a clamp the step did not expect)
    double towards_rho = 0.0;
    for (int pass = 0; pass < 2; ++pass) {
      const bool bound = pass == 1 && model.rho(k) == 0.0 && towards_rho <= 0.0;
      for (int i = 0; i < n; ++i) {
        if (!cells.Active(i, k)) continue;
        const SmallVector q = model.q.row(i).transpose();
        Derivatives(q, u, model.rho(k), blocks.tangent[k], &g, &h);
        const double root = std::sqrt(cells.Weight(i, k));  // of the cell's weight
        const double r = (*cells.t)(i, k) - model.o(k) - ArrivalDelay(q, u, model.rho(k));
        if (pass == 0) {
          towards_rho += cells.Weight(i, k) * h(d) * r;
          continue;
        }
        if (bound) h(d) = 0.0;
        blocks.equations.AddCell(i, k, root * g, root * h, root * r);
      }
    }
  }
  return blocks;
}

PointSourceModel ApplyPointSourceStep(const PointSourceBlocks& blocks,
                                      const PointSourceModel& model, const Eigen::MatrixXd& dq,
                                      const Eigen::MatrixXd& de) {
  PointSourceModel next = model;
  next.q += dq;
  for (int k = 0; k < model.u.rows(); ++k) {
    if (blocks.equations.event_empty(k)) continue;
    const EventUnknowns moved = Moved({model.o(k), model.rho(k), model.u.row(k).transpose()},
                                      blocks.tangent[k], de.row(k).transpose());
    next.o(k) = moved.o;
    next.rho(k) = moved.rho;
    next.u.row(k) = moved.u.transpose();
  }
  return next;
}

// One event's cost over the sensors that heard it, and its Levenberg-
// Marquardt fit with the sensors fixed.
double EventCost(const ActiveCells& cells, const Eigen::MatrixXd& q, int k,
                 const std::vector<int>& heard, const EventUnknowns& x) {
  double cost = 0.0;
  for (int i : heard) {
    const double r =
        (*cells.t)(i, k) - x.o - ArrivalDelay(SmallVector(q.row(i).transpose()), x.u, x.rho);
    cost += r * r;
  }
  return cost;
}

double FitEvent(const ActiveCells& cells, const Eigen::MatrixXd& q, int k,
                const std::vector<int>& heard, EventUnknowns* x) {
  const int d = static_cast<int>(q.cols());
  double cost = EventCost(cells, q, k, heard, *x), lambda = 1e-4;
  SmallVector g(d), h(d + 1);
  for (int step = 0; step < 100 && cost > 0.0; ++step) {
    const SmallMatrix tangent = far_field::TangentBasis(x->u);
    SmallMatrix normal = SmallMatrix::Zero(d + 1, d + 1);
    SmallVector rhs = SmallVector::Zero(d + 1);
    for (int i : heard) {
      const SmallVector qi = q.row(i).transpose();
      Derivatives(qi, x->u, x->rho, tangent, &g, &h);
      normal += h * h.transpose();
      rhs += h * ((*cells.t)(i, k) - x->o - ArrivalDelay(qi, x->u, x->rho));
    }
    if (x->rho == 0.0 && rhs(d) <= 0.0) {  // held at the bound, as in the joint fit
      normal.row(d).setZero();
      normal.col(d).setZero();
      rhs(d) = 0.0;
    }
    const auto trial = [&](double damping) {
      return Moved(*x, tangent, least_squares::DampedSolve(normal, rhs, damping));
    };
    const auto cost_of = [&](const EventUnknowns& at) { return EventCost(cells, q, k, heard, at); };
    if (least_squares::DampedStep(*x, cost, lambda, trial, cost_of) < 1e-12) break;
  }
  return cost;
}

// A source at y emitting at `emitted` in the model's terms (y not at the origin).
EventUnknowns FromPlace(const SmallVector& y, double emitted) {
  const double range = y.norm();
  return {emitted + range, 1.0 / range, y / range};
}

// The best fit of event k over `heard` from three starts: a plane wave (the
// least squares t = o + a . q, u = -a / |a|), the first sensor to hear it (a
// touch is nearest its first taxel), and the linear solve of
// |q_i|^2 - 2 q_i . y + |y|^2 = (t_i - o)^2 in (y, o, |y|^2 - o^2), with
// times from the first one's (their squares stay small).
double FitEventFromStarts(const ActiveCells& cells, const Eigen::MatrixXd& q, int k,
                          const std::vector<int>& heard, EventUnknowns* best) {
  const int d = static_cast<int>(q.cols());
  int first = heard[0];
  for (int i : heard) first = (*cells.t)(i, k) < (*cells.t)(first, k) ? i : first;
  const double reference = (*cells.t)(first, k);
  std::vector<EventUnknowns> starts;
  SmallMatrix plane = SmallMatrix::Zero(d + 1, d + 1), linear = SmallMatrix::Zero(d + 2, d + 2);
  SmallVector plane_rhs = SmallVector::Zero(d + 1), linear_rhs = SmallVector::Zero(d + 2);
  SmallVector row(d + 2), plane_row(d + 1);
  for (int i : heard) {
    const double t = (*cells.t)(i, k) - reference;
    plane_row(0) = 1.0;
    plane_row.tail(d) = q.row(i).transpose();
    plane += plane_row * plane_row.transpose();
    plane_rhs += plane_row * t;
    row.head(d) = -2.0 * q.row(i).transpose();
    row(d) = 2.0 * t;
    row(d + 1) = 1.0;
    linear += row * row.transpose();
    linear_rhs += row * (t * t - q.row(i).squaredNorm());
  }
  if (static_cast<int>(heard.size()) >= d + 1) {
    const SmallVector a = far_field::SolveSmall(plane, plane_rhs);
    if (a.allFinite() && a.tail(d).norm() > 0.0) {
      starts.push_back({reference + a(0), 0.0, -a.tail(d) / a.tail(d).norm()});
    }
  }
  const SmallVector at_first = q.row(first).transpose();
  if (at_first.norm() > 0.0) starts.push_back(FromPlace(at_first, reference));
  if (static_cast<int>(heard.size()) >= d + 2) {
    const SmallVector solution = far_field::SolveSmall(linear, linear_rhs);
    if (solution.allFinite() && solution.head(d).norm() > 0.0) {
      starts.push_back(FromPlace(solution.head(d), reference + solution(d)));
    }
  }
  double best_cost = std::numeric_limits<double>::infinity();
  for (EventUnknowns& x : starts) {
    const double cost = FitEvent(cells, q, k, heard, &x);
    if (cost < best_cost) best_cost = cost, *best = x;
  }
  return best_cost;
}

}  // namespace

double RefinePointSources(const ActiveCells& cells, PointSourceModel& model) {
  return least_squares::LevenbergMarquardt(
      model, [&](const PointSourceModel& at) { return BuildPointSourceBlocks(cells, at); },
      ApplyPointSourceStep, [&](const PointSourceModel& at) { return PointSourceCost(cells, at); });
}

void LocateSource(const ActiveCells& cells, int k, PointSourceModel& model) {
  const int d = static_cast<int>(model.q.cols());
  std::vector<int> heard;
  for (int i = 0; i < model.q.rows(); ++i) {
    if ((*cells.keep)(i, k) && (*cells.sensor_used)[i]) heard.push_back(i);
  }
  if (static_cast<int>(heard.size()) < d + 1) return;
  EventUnknowns x{0.0, 0.0, SmallVector::Unit(d, 0)};
  if (!std::isfinite(FitEventFromStarts(cells, model.q, k, heard, &x))) return;
  // a wild cell bends a source located from few cells: the fit's rejection
  // judges the cells later, with every cell's evidence
  std::vector<double> magnitudes;
  for (int i : heard) {
    magnitudes.push_back(
        std::abs((*cells.t)(i, k) - x.o -
                 ArrivalDelay(SmallVector(model.q.row(i).transpose()), x.u, x.rho)));
  }
  const std::vector<int> trimmed = Trimmed(heard, magnitudes);
  if (trimmed.size() < heard.size() && static_cast<int>(trimmed.size()) >= d + 2) {
    FitEventFromStarts(cells, model.q, k, trimmed, &x);
  }
  model.o(k) = x.o;
  model.rho(k) = x.rho;
  model.u.row(k) = x.u.transpose();
}

namespace {

double SensorCost(const ActiveCells& cells, const PointSourceModel& model, int i,
                  const std::vector<int>& heard, const SmallVector& q) {
  double cost = 0.0;
  for (int k : heard) {
    const double r = (*cells.t)(i, k) - model.o(k) -
                     ArrivalDelay(q, SmallVector(model.u.row(k).transpose()), model.rho(k));
    cost += r * r;
  }
  return cost;
}

// Sensor i's Levenberg-Marquardt fit with the events fixed.
double FitSensor(const ActiveCells& cells, const PointSourceModel& model, int i,
                 const std::vector<int>& heard, SmallVector* q) {
  const int d = static_cast<int>(q->size());
  double cost = SensorCost(cells, model, i, heard, *q), lambda = 1e-4;
  SmallVector g(d), h(d + 1);
  for (int step = 0; step < 100 && cost > 0.0; ++step) {
    SmallMatrix normal = SmallMatrix::Zero(d, d);
    SmallVector rhs = SmallVector::Zero(d);
    for (int k : heard) {
      const SmallVector u = model.u.row(k).transpose();
      Derivatives(*q, u, model.rho(k), far_field::TangentBasis(u), &g, &h);
      normal += g * g.transpose();
      rhs += g * ((*cells.t)(i, k) - model.o(k) - ArrivalDelay(*q, u, model.rho(k)));
    }
    const auto trial = [&](double damping) {
      return SmallVector(*q + least_squares::DampedSolve(normal, rhs, damping));
    };
    const auto cost_of = [&](const SmallVector& at) {
      return SensorCost(cells, model, i, heard, at);
    };
    if (least_squares::DampedStep(*q, cost, lambda, trial, cost_of) < 1e-12) break;
  }
  return cost;
}

}  // namespace

void LocateSensor(const ActiveCells& cells, int i, PointSourceModel& model) {
  const int d = static_cast<int>(model.q.cols());
  std::vector<int> heard;
  for (int k = 0; k < model.u.rows(); ++k) {
    if ((*cells.keep)(i, k) && (*cells.event_used)[k]) heard.push_back(k);
  }
  if (static_cast<int>(heard.size()) < d + 1) return;
  // the linear start: |q - y_k|^2 = (t_ik - e_k)^2 for a near source (e_k
  // its emission time), scaled by 1 / (2 (t_ik - e_k)) to time units, and
  // -u_k . q = t_ik - o_k for a plane wave
  SmallMatrix normal = SmallMatrix::Zero(d + 1, d + 1);
  SmallVector rhs = SmallVector::Zero(d + 1), row(d + 1);
  for (int k : heard) {
    const SmallVector u = model.u.row(k).transpose();
    const double rho = model.rho(k), t = (*cells.t)(i, k);
    if (rho > 0.0) {
      const SmallVector y = u / rho;
      const double range = t - (model.o(k) - 1.0 / rho);
      if (!(range > 0.0)) continue;
      row.head(d) = -2.0 * y;
      row(d) = 1.0;
      row /= 2.0 * range;
      normal += row * row.transpose();
      rhs += row * (range * range - y.squaredNorm()) / (2.0 * range);
    } else {
      row.head(d) = -u;
      row(d) = 0.0;
      normal += row * row.transpose();
      rhs += row * (t - model.o(k));
    }
  }
  std::vector<SmallVector> starts{model.q.row(i).transpose()};
  const SmallVector solution = far_field::SolveSmall(normal, rhs);
  if (solution.allFinite()) starts.push_back(solution.head(d));
  // the best start over every cell, then over the cells within kTrim robust
  // sigmas of that fit (wild ones would pull it)
  SmallVector best_q = starts[0];
  double best = std::numeric_limits<double>::infinity();
  for (SmallVector& q : starts) {
    const double cost = FitSensor(cells, model, i, heard, &q);
    if (cost < best) best = cost, best_q = q;
  }
  std::vector<double> magnitudes;
  for (int k : heard) {
    magnitudes.push_back(
        std::abs((*cells.t)(i, k) - model.o(k) -
                 ArrivalDelay(best_q, SmallVector(model.u.row(k).transpose()), model.rho(k))));
  }
  const std::vector<int> trimmed = Trimmed(heard, magnitudes);
  if (static_cast<int>(trimmed.size()) >= d + 1) {
    best = std::numeric_limits<double>::infinity();
    for (SmallVector& q : starts) {
      const double cost = FitSensor(cells, model, i, trimmed, &q);
      if (cost < best) best = cost, best_q = q;
    }
  }
  model.q.row(i) = best_q.transpose();
}

std::vector<double> PointSourceUncertainties(const ActiveCells& cells,
                                             const PointSourceModel& model, double sigma) {
  const int d = static_cast<int>(model.q.cols());
  return least_squares::PositionUncertainties(BuildPointSourceBlocks(cells, model).equations,
                                              d * (d + 1) / 2, sigma);
}

}  // namespace bodyschema::point_source
