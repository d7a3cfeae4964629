// Levenberg-Marquardt for the plane-wave model with the events eliminated
// (far_field_refinement.hpp). Gauss-Newton on r_ik = t_ik - o_k - q_i . u_k:
// the model's derivatives are u_k for q_i, 1 for o_k and B_k^T q_i for u_k's
// tangent step (u_k <- normalise(u_k + B_k delta)).
#include "far_field_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace bodyschema::far_field {

SmallMatrix TangentBasis(const SmallVector& u) {
  const int d = static_cast<int>(u.size());
  SmallMatrix basis(d, std::max(d - 1, 0));
  if (d == 2) basis.col(0) << -u(1), u(0);
  if (d == 3) {
    int axis = 0;
    u.cwiseAbs().minCoeff(&axis);  // the axis least along u: a well-conditioned cross product
    const Eigen::Vector3d unit(u(0), u(1), u(2));
    const Eigen::Vector3d first = unit.cross(Eigen::Vector3d::Unit(axis)).normalized();
    basis.col(0) = first;
    basis.col(1) = unit.cross(first);
  }
  return basis;
}

double PlaneWaveCost(const PlaneWaveCells& cells, const PlaneWaveModel& model) {
  double cost = 0.0;
  for (int k = 0; k < cells.t->cols(); ++k) {
    for (int i = 0; i < cells.t->rows(); ++i) {
      if (!cells.Active(i, k)) continue;
      const double r = (*cells.t)(i, k) - model.o(k) - model.q.row(i).dot(model.u.row(k));
      cost += r * r;
    }
  }
  return cost;
}

namespace {

// The undamped normal equations at one point, by blocks: sensors (A, gq),
// events (C, ge: o_k then the tangent step) and their coupling W_ik.
struct PlaneWaveBlocks {
  std::vector<SmallMatrix> a, c;
  std::vector<SmallVector> gq, ge;
  // per event: its sensors, and their W_ik stacked (sensors d x d)
  std::vector<std::vector<int>> sensors;
  std::vector<Eigen::MatrixXd> w;
  std::vector<SmallMatrix> tangent;  // per event: B_k
};

PlaneWaveBlocks BuildPlaneWaveBlocks(const PlaneWaveCells& cells, const PlaneWaveModel& model) {
  const int n = static_cast<int>(cells.t->rows()), m = static_cast<int>(cells.t->cols());
  const int d = static_cast<int>(model.q.cols());
  PlaneWaveBlocks blocks;
  blocks.a.assign(n, SmallMatrix::Zero(d, d));
  blocks.gq.assign(n, SmallVector::Zero(d));
  blocks.c.assign(m, SmallMatrix::Zero(d, d));
  blocks.ge.assign(m, SmallVector::Zero(d));
  blocks.sensors.resize(m);
  blocks.w.resize(m);
  blocks.tangent.resize(m);
  std::vector<SmallMatrix> coupling;
  SmallVector e(d);
  for (int k = 0; k < m; ++k) {
    if (!(*cells.event_used)[k]) continue;
    const SmallVector u = model.u.row(k).transpose();
    blocks.tangent[k] = TangentBasis(u);
    coupling.clear();
    for (int i = 0; i < n; ++i) {
      if (!cells.Active(i, k)) continue;
      const double r = (*cells.t)(i, k) - model.o(k) - model.q.row(i).dot(u);
      e(0) = 1.0;
      e.tail(d - 1) = blocks.tangent[k].transpose() * model.q.row(i).transpose();
      blocks.a[i] += u * u.transpose();
      blocks.gq[i] += u * r;
      blocks.c[k] += e * e.transpose();
      blocks.ge[k] += e * r;
      blocks.sensors[k].push_back(i);
      coupling.push_back(u * e.transpose());
    }
    blocks.w[k].resize(static_cast<int>(coupling.size()) * d, d);
    for (size_t s = 0; s < coupling.size(); ++s) {
      blocks.w[k].middleRows(static_cast<int>(s) * d, d) = coupling[s];
    }
  }
  return blocks;
}

// Marquardt's damping: the diagonal raised by lambda of itself.
SmallMatrix Damped(const SmallMatrix& block, double lambda) {
  SmallMatrix damped = block;
  damped.diagonal() *= 1.0 + lambda;
  return damped;
}

// An event's coupling, V W^T, subtracted from the reduced system at its
// sensors' places, D x D block by block. Plain loops over the column-major
// storage: the whole product would allocate (n_k D)^2 doubles per event, and
// Eigen's small-block expressions cost 50x more than these loops in an
// unoptimised (sanitizer) build.
template <int D>
void SubtractCoupling(const Eigen::MatrixXd& v, const Eigen::MatrixXd& w,
                      const std::vector<int>& sensors, Eigen::MatrixXd* reduced) {
  const Eigen::Index v_rows = v.rows(), w_rows = w.rows(), r_rows = reduced->rows();
  const double* v_data = v.data();
  const double* w_data = w.data();
  double* r_data = reduced->data();
  for (size_t a = 0; a < sensors.size(); ++a) {
    double va[D][D];  // va[r][t] = V(a D + r, t)
    for (int r = 0; r < D; ++r) {
      for (int t = 0; t < D; ++t)
        va[r][t] = v_data[static_cast<Eigen::Index>(a) * D + r + t * v_rows];
    }
    const Eigen::Index row0 = static_cast<Eigen::Index>(sensors[a]) * D;
    for (size_t b = 0; b < sensors.size(); ++b) {
      const Eigen::Index col0 = static_cast<Eigen::Index>(sensors[b]) * D;
      for (int c = 0; c < D; ++c) {
        double wc[D];  // W(b D + c, t)
        for (int t = 0; t < D; ++t)
          wc[t] = w_data[static_cast<Eigen::Index>(b) * D + c + t * w_rows];
        double* column = r_data + (col0 + c) * r_rows + row0;
        for (int r = 0; r < D; ++r) {
          double sum = 0.0;
          for (int t = 0; t < D; ++t) sum += va[r][t] * wc[t];
          column[r] -= sum;
        }
      }
    }
  }
}

// The reduced system over the sensors (the Schur complement of the event
// blocks) at damping lambda, its right-hand side, and each event block's inverse.
Eigen::MatrixXd ReducedSystem(const PlaneWaveBlocks& blocks, double lambda, int d,
                              Eigen::VectorXd* rhs, std::vector<SmallMatrix>* c_inverse) {
  const int n = static_cast<int>(blocks.a.size()), m = static_cast<int>(blocks.c.size());
  Eigen::MatrixXd reduced = Eigen::MatrixXd::Zero(n * d, n * d);
  rhs->resize(n * d);
  for (int i = 0; i < n; ++i) {
    // a sensor out of the fit gets an identity block and no step
    reduced.block(i * d, i * d, d, d) =
        blocks.a[i].trace() > 0.0 ? Damped(blocks.a[i], lambda) : SmallMatrix::Identity(d, d);
    rhs->segment(i * d, d) = blocks.gq[i];
  }
  c_inverse->assign(m, SmallMatrix());
  for (int k = 0; k < m; ++k) {
    const std::vector<int>& sensors = blocks.sensors[k];
    if (sensors.empty()) continue;
    (*c_inverse)[k] = Damped(blocks.c[k], lambda).ldlt().solve(SmallMatrix::Identity(d, d));
    const Eigen::MatrixXd v = blocks.w[k] * (*c_inverse)[k];
    const Eigen::VectorXd v_ge = v * blocks.ge[k];
    for (size_t a = 0; a < sensors.size(); ++a) {
      rhs->segment(sensors[a] * d, d) -= v_ge.segment(static_cast<int>(a) * d, d);
    }
    switch (d) {  // fixed-size blocks: the inner loop of the whole fit
      case 1:
        SubtractCoupling<1>(v, blocks.w[k], sensors, &reduced);
        break;
      case 2:
        SubtractCoupling<2>(v, blocks.w[k], sensors, &reduced);
        break;
      default:
        SubtractCoupling<3>(v, blocks.w[k], sensors, &reduced);
        break;
    }
  }
  return reduced;
}

// The damped step: the reduced system, then each event's step from it.
void SolvePlaneWaveStep(const PlaneWaveBlocks& blocks, double lambda, Eigen::MatrixXd* dq,
                        Eigen::MatrixXd* de) {
  const int n = static_cast<int>(blocks.a.size()), m = static_cast<int>(blocks.c.size());
  const int d = static_cast<int>(dq->cols());
  Eigen::VectorXd rhs;
  std::vector<SmallMatrix> c_inverse;
  const Eigen::MatrixXd reduced = ReducedSystem(blocks, lambda, d, &rhs, &c_inverse);
  const Eigen::VectorXd step = reduced.ldlt().solve(rhs);
  for (int i = 0; i < n; ++i) dq->row(i) = step.segment(i * d, d).transpose();
  de->setZero();
  for (int k = 0; k < m; ++k) {
    const std::vector<int>& sensors = blocks.sensors[k];
    if (sensors.empty()) continue;
    Eigen::VectorXd stacked(static_cast<int>(sensors.size()) * d);
    for (size_t a = 0; a < sensors.size(); ++a) {
      stacked.segment(static_cast<int>(a) * d, d) = dq->row(sensors[a]).transpose();
    }
    de->row(k) = (c_inverse[k] * (blocks.ge[k] - blocks.w[k].transpose() * stacked)).transpose();
  }
}

PlaneWaveModel ApplyPlaneWaveStep(const PlaneWaveBlocks& blocks, const PlaneWaveModel& model,
                                  const Eigen::MatrixXd& dq, const Eigen::MatrixXd& de) {
  PlaneWaveModel next = model;
  const int d = static_cast<int>(model.q.cols());
  next.q += dq;
  for (int k = 0; k < model.u.rows(); ++k) {
    if (blocks.sensors[k].empty()) continue;
    next.o(k) += de(k, 0);
    const SmallVector moved =
        model.u.row(k).transpose() + blocks.tangent[k] * de.row(k).tail(d - 1).transpose();
    next.u.row(k) = moved.normalized().transpose();
  }
  return next;
}

// The gauge: a shift of every q_i that the offsets absorb.
void CentreSensors(const PlaneWaveCells& cells, PlaneWaveModel& model) {
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(model.q.cols());
  int used = 0;
  for (int i = 0; i < model.q.rows(); ++i) {
    if ((*cells.sensor_used)[i]) mean += model.q.row(i), ++used;
  }
  if (used == 0) return;
  mean /= used;
  for (int i = 0; i < model.q.rows(); ++i) {
    if ((*cells.sensor_used)[i]) model.q.row(i) -= mean;
  }
  for (int k = 0; k < model.u.rows(); ++k) model.o(k) += mean.dot(model.u.row(k));
}

}  // namespace

std::vector<double> PositionUncertainties(const PlaneWaveCells& cells, const PlaneWaveModel& model,
                                          double sigma) {
  const int d = static_cast<int>(model.q.cols()), n = static_cast<int>(model.q.rows());
  const PlaneWaveBlocks blocks = BuildPlaneWaveBlocks(cells, model);
  Eigen::VectorXd rhs;
  std::vector<SmallMatrix> c_inverse;
  Eigen::MatrixXd information = ReducedSystem(blocks, 1e-9, d, &rhs, &c_inverse);
  for (int i = 0; i < n; ++i) {  // a sensor out of the fit: decoupled, and left out below
    if (!(*cells.sensor_used)[i]) information.block(i * d, i * d, d, d) *= 1e300;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> spectrum(information);
  // the gauge: d shifts and d (d - 1) / 2 rotations leave the cost unchanged
  const int gauge = d * (d + 1) / 2;
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(n * d);
  for (int c = gauge; c < n * d; ++c)
    inverse(c) = 1.0 / std::max(spectrum.eigenvalues()(c), 1e-300);
  const Eigen::MatrixXd& vectors = spectrum.eigenvectors();
  std::vector<double> uncertainty(n, 0.0);
  for (int i = 0; i < n; ++i) {
    if (!(*cells.sensor_used)[i]) continue;
    double trace = 0.0;  // the trace of sensor i's block of the pseudo-inverse
    for (int c = 0; c < d; ++c) {
      trace += vectors.row(i * d + c).cwiseAbs2().dot(inverse);
    }
    uncertainty[i] = sigma * std::sqrt(trace);
  }
  return uncertainty;
}

double RefinePlaneWaves(const PlaneWaveCells& cells, PlaneWaveModel& model) {
  for (int k = 0; k < model.u.rows(); ++k) {
    const double norm = model.u.row(k).norm();
    if (norm > 0.0) model.u.row(k) /= norm;
  }
  CentreSensors(cells, model);
  double cost = PlaneWaveCost(cells, model), lambda = 1e-4;
  Eigen::MatrixXd dq(model.q.rows(), model.q.cols()), de(model.u.rows(), model.u.cols());
  for (int iteration = 0; iteration < 200 && cost > 0.0; ++iteration) {
    const PlaneWaveBlocks blocks = BuildPlaneWaveBlocks(cells, model);
    bool improved = false;
    double decrease = 0.0;
    while (lambda < 1e12) {
      SolvePlaneWaveStep(blocks, lambda, &dq, &de);
      PlaneWaveModel trial = ApplyPlaneWaveStep(blocks, model, dq, de);
      const double trial_cost = PlaneWaveCost(cells, trial);
      if (trial_cost < cost) {
        decrease = (cost - trial_cost) / cost;
        model = std::move(trial);
        cost = trial_cost;
        lambda = std::max(lambda / 3.0, 1e-12);
        improved = true;
        break;
      }
      lambda *= 4.0;
    }
    if (!improved || decrease < 1e-12) break;
  }
  CentreSensors(cells, model);
  return PlaneWaveCost(cells, model);
}

}  // namespace bodyschema::far_field
