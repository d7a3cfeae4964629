// Anchored and aligned frames for sensor positions (frames.hpp).
#include "bodyschema/frames.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace bodyschema {

namespace {

using Vector3 = std::array<double, 3>;

Vector3 Row(const Matrix& m, int row) {
  Vector3 v{0.0, 0.0, 0.0};
  for (int c = 0; c < m.cols; ++c) v[c] = m(row, c);
  return v;
}

Vector3 Minus(const Vector3& a, const Vector3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

double Dot(const Vector3& a, const Vector3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vector3 Scaled(const Vector3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }

Vector3 Cross(const Vector3& a, const Vector3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

double RmsRadius(const Matrix& positions) {
  Vector3 centroid{0.0, 0.0, 0.0};
  for (int r = 0; r < positions.rows; ++r) {
    for (int c = 0; c < positions.cols; ++c) centroid[c] += positions(r, c) / positions.rows;
  }
  double sum = 0.0;
  for (int r = 0; r < positions.rows; ++r) {
    const Vector3 d = Minus(Row(positions, r), centroid);
    sum += Dot(d, d);
  }
  return std::sqrt(sum / positions.rows);
}

void CheckAnchors(const Matrix& positions, const FrameAnchors& a) {
  const int dim = positions.cols;
  if (dim < 1 || dim > 3) throw std::invalid_argument("positions must have 1 to 3 columns");
  const std::array<std::pair<const char*, int>, 4> anchors{
      {{"origin", a.origin}, {"axis", a.axis}, {"plane", a.plane}, {"up", a.up}}};
  for (size_t k = 0; k < anchors.size(); ++k) {
    const auto& [name, row] = anchors[k];
    const bool required = k < 2 || (k == 2 && dim == 3);
    const bool allowed = k < 2 || (k == 2 && dim >= 2) || (k == 3 && dim == 3);
    if (row == -1 && !required) continue;
    if (row == -1) throw std::invalid_argument(std::string("the ") + name + " sensor is required");
    if (!allowed) {
      throw std::invalid_argument(std::string("a ") + name + " sensor has no meaning in " +
                                  std::to_string(dim) + "D");
    }
    if (row < 0 || row >= positions.rows) {
      throw std::invalid_argument(std::string("the ") + name + " sensor is out of range");
    }
    for (size_t j = 0; j < k; ++j) {
      if (anchors[j].second == row) {
        throw std::invalid_argument(std::string("the ") + name + " sensor is also the " +
                                    anchors[j].first + " sensor");
      }
    }
  }
}

// The determinant of a 1 x 1 to 3 x 3 matrix (Eigen's general one instantiates an LU).
double SmallDeterminant(const Eigen::MatrixXd& a) {
  if (a.rows() == 1) return a(0, 0);
  if (a.rows() == 2) return a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
  return a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
         a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
         a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
}

}  // namespace

Matrix AnchorPositions(const Matrix& positions, const FrameAnchors& anchors) {
  CheckAnchors(positions, anchors);
  const int dim = positions.cols;
  const double tolerance = 1e-9 * RmsRadius(positions);
  const Vector3 origin = Row(positions, anchors.origin);
  Vector3 x = Minus(Row(positions, anchors.axis), origin);
  const double length = std::sqrt(Dot(x, x));
  if (!(length > tolerance)) {
    throw std::invalid_argument("the axis sensor sits on the origin sensor");
  }
  x = Scaled(x, 1.0 / length);
  Vector3 y{-x[1], x[0], 0.0};  // 2D: x turned by +90 degrees
  if (dim >= 2 && anchors.plane >= 0) {
    const Vector3 v = Minus(Row(positions, anchors.plane), origin);
    Vector3 u = dim == 2 ? Scaled(y, Dot(v, y)) : Minus(v, Scaled(x, Dot(v, x)));
    const double off_axis = std::sqrt(Dot(u, u));
    if (!(off_axis > tolerance)) {
      throw std::invalid_argument(
          "the plane sensor lies on the line of the origin and axis sensors");
    }
    y = Scaled(u, 1.0 / off_axis);
  }
  Vector3 z = Cross(x, y);
  if (dim == 3 && anchors.up >= 0) {
    const double height = Dot(Minus(Row(positions, anchors.up), origin), z);
    if (!(std::abs(height) > tolerance)) {
      throw std::invalid_argument(
          "the up sensor lies in the plane of the origin, axis and plane sensors");
    }
    if (height < 0.0) z = Scaled(z, -1.0);  // the mirror image through the xy plane
  }
  const std::array<Vector3, 3> axes{x, y, z};
  Matrix out(positions.rows, dim);
  for (int r = 0; r < positions.rows; ++r) {
    const Vector3 d = Minus(Row(positions, r), origin);
    for (int c = 0; c < dim; ++c) out(r, c) = Dot(d, axes[c]);
  }
  return out;
}

FrameAlignment AlignToReference(const Matrix& positions, const Matrix& reference,
                                const std::vector<int>& rows, bool fit_scale) {
  const int dim = positions.cols, out_dim = reference.cols;
  if (positions.rows != reference.rows || dim > out_dim) {
    throw std::invalid_argument("the reference must have the positions' rows, and as many columns");
  }
  if (dim < 1 || out_dim > 3) throw std::invalid_argument("positions must have 1 to 3 columns");
  const int m = static_cast<int>(rows.size());
  if (m < dim + 1) {
    throw std::invalid_argument("aligning in " + std::to_string(dim) + "D needs " +
                                std::to_string(dim + 1) + " sensors in the reference, not " +
                                std::to_string(m));
  }
  std::vector<bool> seen(static_cast<size_t>(positions.rows), false);
  // the positions padded with zero columns to the reference's dimensions
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(m, out_dim), q(m, out_dim);
  for (int k = 0; k < m; ++k) {
    const int r = rows[k];
    if (r < 0 || r >= positions.rows)
      throw std::invalid_argument("a reference row is out of range");
    if (seen[r]) throw std::invalid_argument("a reference row is given twice");
    seen[r] = true;
    for (int c = 0; c < dim; ++c) p(k, c) = positions(r, c);
    for (int c = 0; c < out_dim; ++c) q(k, c) = reference(r, c);
  }
  const Eigen::RowVectorXd p_centroid = p.colwise().mean(), q_centroid = q.colwise().mean();
  p.rowwise() -= p_centroid;
  q.rowwise() -= q_centroid;
  // the reference must span the positions' dimensions; beyond them the
  // rotation is not unique, but the padded positions' image is
  const Eigen::JacobiSVD<Eigen::MatrixXd> spread(q);
  const Eigen::VectorXd spreads = spread.singularValues();
  if (!(spreads(dim - 1) > 1e-6 * spreads(0))) {
    throw std::invalid_argument(std::string("the reference positions lie ") +
                                (dim == 3 ? "in a plane or on a line" : "on a line or a point") +
                                ": they fix no " + std::to_string(dim) + "D frame");
  }
  // min over R orthogonal, s of ||s p R - q||: p^T q = U S V^T, R = U V^T,
  // s = trace(S) / ||p||^2
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(p.transpose() * q,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::MatrixXd rotation = svd.matrixU() * svd.matrixV().transpose();
  FrameAlignment result;
  if (fit_scale) {
    const double p_norm2 = p.squaredNorm();
    if (!(p_norm2 > 0.0)) throw std::invalid_argument("the positions to scale all coincide");
    result.scale = svd.singularValues().sum() / p_norm2;
  }
  // a mirror image only where the positions span every dimension (else a
  // mirror through them changes nothing)
  result.mirrored = dim == out_dim && SmallDeterminant(rotation) < 0.0;
  result.rms_residual = std::sqrt((result.scale * p * rotation - q).squaredNorm() / m);
  result.positions = Matrix(positions.rows, out_dim);
  for (int r = 0; r < positions.rows; ++r) {
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(out_dim);
    for (int c = 0; c < dim; ++c) row(c) = positions(r, c) - p_centroid(c);
    const Eigen::RowVectorXd moved = result.scale * row * rotation + q_centroid;
    for (int c = 0; c < out_dim; ++c) result.positions(r, c) = moved(c);
  }
  return result;
}

}  // namespace bodyschema
