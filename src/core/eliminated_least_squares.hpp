// Gauss-Newton steps for the arrival-time models with every event's unknowns
// eliminated first (a Schur complement): sensor i has d unknowns (q_i), event
// k has e (its time and its direction or source), and each cell couples one
// sensor to one event. A damped step costs O(cells (d e)^2 + (n d)^3) instead
// of a dense ((n + m) e)^3. Used by the plane-wave and the point-source fits.
#ifndef BODYSCHEMA_SRC_CORE_ELIMINATED_LEAST_SQUARES_HPP_
#define BODYSCHEMA_SRC_CORE_ELIMINATED_LEAST_SQUARES_HPP_

#include <Eigen/Dense>
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace bodyschema::least_squares {

// Matrices and vectors of at most 6 rows and columns (an event's or a
// sensor's block): on the stack, no allocation in the inner loops (which the
// sanitizers' allocator makes 30x slower).
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

// The cells a fit uses: t (n x m), keep(i, k), and which sensors and events
// take part (a cell counts only where all three hold); each cell's weight in
// the sum of squares (1 without `weight`; Huber's while they settle).
struct ActiveCells {
  const Eigen::MatrixXd* t = nullptr;
  const Eigen::Matrix<bool, -1, -1>* keep = nullptr;
  const std::vector<uint8_t>* sensor_used = nullptr;
  const std::vector<uint8_t>* event_used = nullptr;
  const Eigen::MatrixXd* weight = nullptr;
  bool Active(int i, int k) const { return (*keep)(i, k) && (*sensor_used)[i] && (*event_used)[k]; }
  double Weight(int i, int k) const { return weight ? (*weight)(i, k) : 1.0; }
};

// The undamped normal equations at one point, by blocks. A cell (i, k) with
// residual r, derivative rows g (d, for q_i) and h (e, for event k) adds
// g g^T to a[i], g r to gq[i], h h^T to c[k], h r to ge[k] and g h^T to
// event k's coupling with sensor i.
class EliminationBlocks {
 public:
  EliminationBlocks(int num_sensors, int num_events, int sensor_size, int event_size);
  void AddCell(int sensor, int event, const SmallVector& g, const SmallVector& h, double r);

  int sensor_size() const { return d_; }
  int event_size() const { return e_; }
  int num_sensors() const { return static_cast<int>(a_.size()); }
  int num_events() const { return static_cast<int>(c_.size()); }
  bool event_empty(int k) const { return sensors_[k].empty(); }
  bool sensor_has_cells(int i) const { return a_[i].trace() > 0.0; }

  // The damped step (Marquardt: each diagonal raised by lambda of itself):
  // dq n x d, de m x e; a sensor or event with no cell gets no step.
  void SolveStep(double lambda, Eigen::MatrixXd* dq, Eigen::MatrixXd* de) const;
  // The reduced system over the sensors at damping lambda (n d x n d), with
  // a sensor with no cell given an identity block.
  Eigen::MatrixXd ReducedSystem(double lambda, Eigen::VectorXd* rhs,
                                std::vector<SmallMatrix>* c_inverse) const;

 private:
  int d_, e_;
  std::vector<SmallMatrix> a_, c_;
  std::vector<SmallVector> gq_, ge_;
  std::vector<std::vector<int>> sensors_;  // per event: its sensors
  std::vector<std::vector<double>> w_;     // per event: its couplings, d x e each, column-major
};

// One accepted step of Levenberg-Marquardt: trial(lambda) is the model moved
// by the step damped by lambda; lambda grows 4x until a trial lowers the cost,
// then shrinks 3x. Returns the relative decrease, 0 when no damping up to 1e12
// lowered it (the model and cost unchanged then).
template <typename Model, typename Trial, typename Cost>
double DampedStep(Model& model, double& cost, double& lambda, Trial trial, Cost cost_of) {
  while (lambda < 1e12) {
    Model moved = trial(lambda);
    const double moved_cost = cost_of(moved);
    if (moved_cost < cost) {
      const double decrease = (cost - moved_cost) / cost;
      model = std::move(moved);
      cost = moved_cost;
      lambda = std::max(lambda / 3.0, 1e-12);
      return decrease;
    }
    lambda *= 4.0;
  }
  return 0.0;
}

// A small system's damped step: the diagonal raised by lambda of itself (and
// 1e-300, so that a zero row, an unknown held, gets a zero step).
inline SmallVector DampedSolve(const SmallMatrix& normal, const SmallVector& rhs, double lambda) {
  SmallMatrix damped = normal;
  damped.diagonal() *= 1.0 + lambda;
  damped.diagonal().array() += 1e-300;
  return damped.ldlt().solve(rhs);
}

// Levenberg-Marquardt from `model`: build(model) gives a type holding its
// EliminationBlocks as `equations` (with what apply needs), apply(blocks,
// model, dq, de) the model moved by a step, cost(model) its sum of squares.
// Stops at a relative decrease below 1e-12, at no decrease, or after
// max_steps; returns the final cost.
template <typename Model, typename Build, typename Apply, typename Cost>
double LevenbergMarquardt(Model& model, Build build, Apply apply, Cost cost_of,
                          int max_steps = 200) {
  double cost = cost_of(model), lambda = 1e-4;
  Eigen::MatrixXd dq, de;
  for (int step = 0; step < max_steps && cost > 0.0; ++step) {
    const auto blocks = build(model);
    const auto trial = [&](double damping) {
      blocks.equations.SolveStep(damping, &dq, &de);
      return apply(blocks, model, dq, de);
    };
    if (DampedStep(model, cost, lambda, trial, cost_of) < 1e-12) break;
  }
  return cost;
}

// Each sensor's position uncertainty (RMS, in q's units) for noise sigma:
// sigma sqrt(tr) of its block of I^+, I the reduced system (the Fisher
// information of the sensors with the events eliminated), its pseudo-inverse
// leaving out `gauge` directions (the shifts and rotations that leave the
// cost unchanged); 0 for a sensor with no cell.
std::vector<double> PositionUncertainties(const EliminationBlocks& blocks, int gauge, double sigma);

}  // namespace bodyschema::least_squares

#endif  // BODYSCHEMA_SRC_CORE_ELIMINATED_LEAST_SQUARES_HPP_
