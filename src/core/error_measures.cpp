// e_r (eq. 8) and the Procrustes error.
#include "bodyschema/error_measures.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/scaling.hpp"

namespace bodyschema {
namespace {

Eigen::MatrixXd ToEigen(const Matrix& m) {
  Eigen::MatrixXd out(m.rows, m.cols);
  for (int r = 0; r < m.rows; ++r) {
    for (int c = 0; c < m.cols; ++c) out(r, c) = m(r, c);
  }
  return out;
}

Matrix FromEigen(const Eigen::MatrixXd& m) {
  Matrix out(static_cast<int>(m.rows()), static_cast<int>(m.cols()));
  for (int r = 0; r < out.rows; ++r) {
    for (int c = 0; c < out.cols; ++c) out(r, c) = m(r, c);
  }
  return out;
}

// `m` times 2^shift, exactly (ldexp), where the shift brings the largest
// |entry| into [0.5, 1) (NormalisingShift); `*shift` returns it. Finite data of
// any scale then neither overflows nor underflows. All-zero or non-finite data
// is left as it is.
Matrix Normalised(const Matrix& m, int* shift) {
  double largest = 0.0;
  for (double v : m.data) largest = std::max(largest, std::abs(v));
  *shift = internal::NormalisingShift(largest);
  Matrix out = m;
  for (double& v : out.data) v = std::ldexp(v, *shift);
  return out;
}

Matrix Normalised(const Matrix& m) {
  int shift = 0;
  return Normalised(m, &shift);
}

Eigen::MatrixXd Centred(const Matrix& m) {
  Eigen::MatrixXd x = ToEigen(m);
  x.rowwise() -= x.colwise().mean();
  return x;
}

void CheckShapes(const Matrix& truth, const Matrix& estimate) {
  if (truth.rows != estimate.rows || truth.cols != estimate.cols || truth.rows < 2 ||
      truth.cols < 1 || truth.cols > 3) {
    throw std::invalid_argument("error measures need truth and estimate of the same n x d shape, "
                                "n >= 2, d in 1..3");
  }
}

// Reference rows picked on the truth: the first row off the centroid, and in
// 3D the first row off the line through it.
struct References {
  int first = 0;
  int second = 1;
};

References PickReferences(const Eigen::MatrixXd& truth) {
  const double scale = truth.rowwise().norm().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw std::invalid_argument("truth positions all coincide");
  }
  const double tiny = 1e-9 * scale;
  References refs;
  // stops at the row of largest norm at the latest
  while (refs.first + 1 < truth.rows() && truth.row(refs.first).norm() <= tiny) ++refs.first;
  if (truth.cols() == 3) {
    const Eigen::Vector3d e1 = truth.row(refs.first).transpose().normalized();
    refs.second = -1;
    for (int i = 0; i < truth.rows(); ++i) {
      const Eigen::Vector3d p = truth.row(i).transpose();
      if ((p - p.dot(e1) * e1).norm() > tiny) {
        refs.second = i;
        break;
      }
    }
    if (refs.second < 0) refs.second = refs.first;  // collinear truth: any roll will do
  }
  return refs;
}

// The frame of eq. (8): centred (already), divided by |x_ref| and rotated so
// that x_ref lies on +x (and, in 3D, x_ref2 in the x-y plane, y >= 0).
Eigen::MatrixXd CanonicalFrame(const Eigen::MatrixXd& x, const References& refs) {
  const int d = static_cast<int>(x.cols());
  const double scale = x.rowwise().norm().maxCoeff();
  const Eigen::VectorXd r = x.row(refs.first).transpose();
  const double length = r.norm();
  if (!(scale > 0.0) || length <= 1e-12 * scale) {
    return Eigen::MatrixXd::Zero(x.rows(), d);  // collapsed estimate
  }
  Eigen::MatrixXd basis(d, d);  // columns: the new axes
  if (d == 1) {
    basis(0, 0) = r(0) > 0 ? 1.0 : -1.0;
  } else if (d == 2) {
    const Eigen::Vector2d e1 = r / length;
    basis.col(0) = e1;
    basis.col(1) = Eigen::Vector2d(-e1(1), e1(0));
  } else {
    const Eigen::Vector3d e1 = r / length;
    Eigen::Vector3d u = x.row(refs.second).transpose();
    u -= u.dot(e1) * e1;
    if (u.norm() <= 1e-12 * scale) {
      // second reference on the x axis: any perpendicular, chosen deterministically
      u = std::abs(e1(0)) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      u -= u.dot(e1) * e1;
    }
    const Eigen::Vector3d e2 = u.normalized();
    basis.col(0) = e1;
    basis.col(1) = e2;
    basis.col(2) = e1.cross(e2);
  }
  return x * basis / length;
}

double MeanDistance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).rowwise().norm().mean();
}

}  // namespace

double RelativeError(const Matrix& truth, const Matrix& estimate) {
  CheckShapes(truth, estimate);
  // e_r divides each configuration by its own reference norm: each is normalised alone
  const Eigen::MatrixXd x = Centred(Normalised(truth));
  const References refs = PickReferences(x);
  const Eigen::MatrixXd a = CanonicalFrame(x, refs);
  Eigen::MatrixXd y = Centred(Normalised(estimate));
  const double direct = MeanDistance(a, CanonicalFrame(y, refs));
  // the mirror image: flip the last axis, then canonicalise again
  y.col(y.cols() - 1) *= -1.0;
  const double mirrored = MeanDistance(a, CanonicalFrame(y, refs));
  return std::min(direct, mirrored);
}

ProcrustesAlignment AlignProcrustes(const Matrix& truth, const Matrix& estimate) {
  CheckShapes(truth, estimate);
  // the truth is scaled to unit RMS radius and the estimate's scale is fitted,
  // so each is normalised alone; `aligned` is scaled back to the truth's units
  int truth_shift = 0;
  const Eigen::MatrixXd truth_raw = ToEigen(Normalised(truth, &truth_shift));
  const Eigen::RowVectorXd centroid = truth_raw.colwise().mean();
  Eigen::MatrixXd x = truth_raw.rowwise() - centroid;
  const double n = static_cast<double>(x.rows());
  const double radius = std::sqrt(x.squaredNorm() / n);
  if (!(radius > 0.0)) throw std::invalid_argument("truth positions all coincide");
  x /= radius;
  const Eigen::MatrixXd y = Centred(Normalised(estimate));

  ProcrustesAlignment result;
  const double y_norm2 = y.squaredNorm();
  Eigen::MatrixXd fitted = Eigen::MatrixXd::Zero(x.rows(), x.cols());
  if (y_norm2 > 1e-300) {
    // min over R orthogonal (reflection allowed), s > 0 of ||s y R - x||:
    // y^T x = U S V^T gives R = U V^T and s = trace(S) / ||y||^2
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(y.transpose() * x,
                                          Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::MatrixXd rotation = svd.matrixU() * svd.matrixV().transpose();
    const double scale = svd.singularValues().sum() / y_norm2;
    fitted = scale * y * rotation;
  }
  result.error = std::sqrt((x - fitted).squaredNorm() / n);
  result.aligned = FromEigen((fitted * radius).rowwise() + centroid);
  for (double& v : result.aligned.data) v = std::ldexp(v, -truth_shift);
  return result;
}

double ProcrustesError(const Matrix& truth, const Matrix& estimate) {
  return AlignProcrustes(truth, estimate).error;
}

SchemaErrors EvaluateSchema(const Matrix& truth, const Matrix& estimate,
                            const std::vector<int>& excluded) {
  if (truth.rows != estimate.rows || truth.cols != estimate.cols) {
    throw std::invalid_argument("EvaluateSchema: truth and estimate differ in shape");
  }
  std::vector<int> keep;
  for (int r = 0; r < truth.rows; ++r) {
    if (std::find(excluded.begin(), excluded.end(), r) == excluded.end()) keep.push_back(r);
  }
  SchemaErrors errors;
  const int m = static_cast<int>(keep.size());
  // any two points align exactly (a similarity transform moves, turns and
  // scales one pair onto another): their errors would be 0 for any estimate
  if (m < 3) return errors;
  Matrix t(m, truth.cols), e(m, truth.cols);
  for (int k = 0; k < m; ++k) {
    for (int c = 0; c < truth.cols; ++c) {
      t(k, c) = truth(keep[k], c);
      e(k, c) = estimate(keep[k], c);
    }
  }
  const Eigen::MatrixXd centred = Centred(Normalised(t));
  if (!(centred.norm() > 0.0)) return errors;
  errors.valid = true;
  errors.relative = RelativeError(t, e);
  errors.procrustes = ProcrustesError(t, e);
  errors.sensors_used = m;
  const int first = PickReferences(centred).first;
  errors.frame_sensor = keep[first];
  errors.frame_sensor_radius =
      centred.row(first).norm() / std::sqrt(centred.squaredNorm() / static_cast<double>(m));
  return errors;
}

Matrix ProjectToDimension(const Matrix& points, int dim) {
  if (points.cols == dim) return points;
  Matrix out(points.rows, dim);
  if (points.cols < dim) {
    for (int r = 0; r < points.rows; ++r) {
      for (int c = 0; c < points.cols; ++c) out(r, c) = points(r, c);
    }
    return out;
  }
  int shift = 0;
  const Eigen::MatrixXd x = Centred(Normalised(points, &shift));
  // the extra coordinates are constant (a flat ring given with its height):
  // drop them and keep the frame
  if (x.rightCols(points.cols - dim).norm() == 0.0) {
    for (int r = 0; r < points.rows; ++r) {
      for (int c = 0; c < dim; ++c) out(r, c) = points(r, c);
    }
    return out;
  }
  // principal axes: eigenvectors of the scatter matrix, largest first
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(x.transpose() * x);
  const int k = static_cast<int>(x.cols());
  Eigen::MatrixXd axes(k, dim);
  for (int c = 0; c < dim; ++c) axes.col(c) = solver.eigenvectors().col(k - 1 - c);
  Matrix projected = FromEigen(x * axes);
  for (double& v : projected.data) v = std::ldexp(v, -shift);
  return projected;
}

double KnownDistanceScale(const Matrix& positions, int a, int b, double distance) {
  if (a < 0 || b < 0 || a >= positions.rows || b >= positions.rows || a == b) {
    throw std::invalid_argument("a known distance needs two different sensors");
  }
  if (!(distance > 0.0) || !std::isfinite(distance)) {
    throw std::invalid_argument("the known distance must be finite and > 0");
  }
  // the difference normalised first, so huge or tiny coordinates cannot overflow
  Matrix difference(1, positions.cols);
  for (int c = 0; c < positions.cols; ++c) difference(0, c) = positions(a, c) - positions(b, c);
  int shift = 0;
  const Matrix normalised = Normalised(difference, &shift);
  double squared = 0.0;
  for (double v : normalised.data) squared += v * v;
  const double estimated = std::ldexp(std::sqrt(squared), -shift);
  if (!(estimated > 0.0) || !std::isfinite(estimated)) {
    throw std::invalid_argument("the two sensors are at the same estimated position");
  }
  return distance / estimated;
}

Matrix TruthForEstimate(const Matrix& truth, int dim) {
  Matrix projected = ProjectToDimension(truth, dim);
  bool spread = false;  // some sensor away from the first
  for (int r = 1; r < projected.rows && !spread; ++r) {
    for (int c = 0; c < projected.cols; ++c) spread = spread || projected(r, c) != projected(0, c);
  }
  if (!spread) throw std::invalid_argument("all sensors at the same position");
  return projected;
}

}  // namespace bodyschema
