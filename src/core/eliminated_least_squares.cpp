// The Schur complement of the event blocks (eliminated_least_squares.hpp).
#include "eliminated_least_squares.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bodyschema::least_squares {

EliminationBlocks::EliminationBlocks(int num_sensors, int num_events, int sensor_size,
                                     int event_size)
    : d_(sensor_size),
      e_(event_size),
      a_(num_sensors, SmallMatrix::Zero(sensor_size, sensor_size)),
      c_(num_events, SmallMatrix::Zero(event_size, event_size)),
      gq_(num_sensors, SmallVector::Zero(sensor_size)),
      ge_(num_events, SmallVector::Zero(event_size)),
      sensors_(num_events),
      w_(num_events) {}

void EliminationBlocks::AddCell(int sensor, int event, const SmallVector& g, const SmallVector& h,
                                double r) {
  a_[sensor] += g * g.transpose();
  gq_[sensor] += g * r;
  c_[event] += h * h.transpose();
  ge_[event] += h * r;
  sensors_[event].push_back(sensor);
  std::vector<double>& w = w_[event];
  for (int t = 0; t < e_; ++t) {
    for (int row = 0; row < d_; ++row) w.push_back(g(row) * h(t));
  }
}

namespace {

SmallMatrix DampedBlock(const SmallMatrix& block, double lambda) {
  SmallMatrix damped = block;
  damped.diagonal() *= 1.0 + lambda;
  return damped;
}

// An event's couplings V_a W_b^T (V = W C^-1), D x E each, subtracted from the
// reduced system at its sensors' places. Plain loops over column-major
// blocks: Eigen's small-block expressions cost 50x more than these in an
// unoptimised (sanitizer) build, and the whole (n_k D)^2 product would be
// an allocation per event.
template <int D, int E>
void SubtractCouplings(const std::vector<double>& v, const std::vector<double>& w,
                       const std::vector<int>& sensors, Eigen::MatrixXd* reduced) {
  const Eigen::Index r_rows = reduced->rows();
  double* r_data = reduced->data();
  for (size_t a = 0; a < sensors.size(); ++a) {
    const double* va = v.data() + a * D * E;  // va[row + t D]
    const Eigen::Index row0 = static_cast<Eigen::Index>(sensors[a]) * D;
    for (size_t b = 0; b < sensors.size(); ++b) {
      const double* wb = w.data() + b * D * E;
      const Eigen::Index col0 = static_cast<Eigen::Index>(sensors[b]) * D;
      for (int col = 0; col < D; ++col) {
        double* column = r_data + (col0 + col) * r_rows + row0;
        for (int row = 0; row < D; ++row) {
          double sum = 0.0;
          for (int t = 0; t < E; ++t) sum += va[row + t * D] * wb[col + t * D];
          column[row] -= sum;
        }
      }
    }
  }
}

using SubtractFunction = void (*)(const std::vector<double>&, const std::vector<double>&,
                                  const std::vector<int>&, Eigen::MatrixXd*);

template <int D>
SubtractFunction SubtractFor(int e) {
  if (e == D) return &SubtractCouplings<D, D>;
  return &SubtractCouplings<D, D + 1>;
}

SubtractFunction SubtractFor(int d, int e) {
  switch (d) {
    case 1:
      return SubtractFor<1>(e);
    case 2:
      return SubtractFor<2>(e);
    default:
      return SubtractFor<3>(e);
  }
}

}  // namespace

Eigen::MatrixXd EliminationBlocks::ReducedSystem(double lambda, Eigen::VectorXd* rhs,
                                                 std::vector<SmallMatrix>* c_inverse) const {
  const int n = num_sensors(), m = num_events(), d = d_, e = e_;
  if (d < 1 || d > 3 || (e != d && e != d + 1)) {
    throw std::logic_error("EliminationBlocks: unsupported block sizes");
  }
  Eigen::MatrixXd reduced = Eigen::MatrixXd::Zero(n * d, n * d);
  rhs->resize(n * d);
  for (int i = 0; i < n; ++i) {
    reduced.block(i * d, i * d, d, d) =
        a_[i].trace() > 0.0 ? DampedBlock(a_[i], lambda) : SmallMatrix::Identity(d, d);
    rhs->segment(i * d, d) = gq_[i];
  }
  const SubtractFunction subtract = SubtractFor(d, e);
  c_inverse->assign(m, SmallMatrix());
  std::vector<double> v;
  for (int k = 0; k < m; ++k) {
    const std::vector<int>& sensors = sensors_[k];
    if (sensors.empty()) continue;
    const SmallMatrix inverse =
        DampedBlock(c_[k], lambda).ldlt().solve(SmallMatrix::Identity(e, e));
    (*c_inverse)[k] = inverse;
    const SmallVector inverse_ge = inverse * ge_[k];
    v.assign(w_[k].size(), 0.0);
    for (size_t a = 0; a < sensors.size(); ++a) {
      const double* wa = w_[k].data() + a * d * e;
      double* va = v.data() + a * d * e;
      for (int row = 0; row < d; ++row) {
        double r = 0.0;  // (V ge)_row = (W C^-1 ge)_row
        for (int t = 0; t < e; ++t) {
          double sum = 0.0;
          for (int s = 0; s < e; ++s) sum += wa[row + s * d] * inverse(s, t);
          va[row + t * d] = sum;
          r += wa[row + t * d] * inverse_ge(t);
        }
        (*rhs)(sensors[a] * d + row) -= r;
      }
    }
    subtract(v, w_[k], sensors, &reduced);
  }
  return reduced;
}

void EliminationBlocks::SolveStep(double lambda, Eigen::MatrixXd* dq, Eigen::MatrixXd* de) const {
  const int n = num_sensors(), m = num_events(), d = d_, e = e_;
  Eigen::VectorXd rhs;
  std::vector<SmallMatrix> c_inverse;
  const Eigen::MatrixXd reduced = ReducedSystem(lambda, &rhs, &c_inverse);
  const Eigen::VectorXd step = reduced.ldlt().solve(rhs);
  dq->resize(n, d);
  for (int i = 0; i < n; ++i) dq->row(i) = step.segment(i * d, d).transpose();
  de->setZero(m, e);
  SmallVector event_rhs(e);
  for (int k = 0; k < m; ++k) {
    const std::vector<int>& sensors = sensors_[k];
    if (sensors.empty()) continue;
    event_rhs = ge_[k];
    for (size_t a = 0; a < sensors.size(); ++a) {
      const double* wa = w_[k].data() + a * d * e;
      for (int t = 0; t < e; ++t) {
        for (int row = 0; row < d; ++row) event_rhs(t) -= wa[row + t * d] * (*dq)(sensors[a], row);
      }
    }
    de->row(k) = (c_inverse[k] * event_rhs).transpose();
  }
}

std::vector<double> PositionUncertainties(const EliminationBlocks& blocks, int gauge,
                                          double sigma) {
  const int d = blocks.sensor_size(), n = blocks.num_sensors();
  Eigen::VectorXd rhs;
  std::vector<SmallMatrix> c_inverse;
  Eigen::MatrixXd information = blocks.ReducedSystem(1e-9, &rhs, &c_inverse);
  for (int i = 0; i < n; ++i) {  // a sensor with no cell: decoupled, and left out below
    if (!blocks.sensor_has_cells(i)) information.block(i * d, i * d, d, d) *= 1e300;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> spectrum(information);
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(n * d);
  for (int c = gauge; c < n * d; ++c) {
    inverse(c) = 1.0 / std::max(spectrum.eigenvalues()(c), 1e-300);
  }
  const Eigen::MatrixXd& vectors = spectrum.eigenvectors();
  std::vector<double> uncertainty(n, 0.0);
  for (int i = 0; i < n; ++i) {
    if (!blocks.sensor_has_cells(i)) continue;
    double trace = 0.0;  // the trace of sensor i's block of the pseudo-inverse
    for (int c = 0; c < d; ++c) trace += vectors.row(i * d + c).cwiseAbs2().dot(inverse);
    uncertainty[i] = sigma * std::sqrt(trace);
  }
  return uncertainty;
}

}  // namespace bodyschema::least_squares
