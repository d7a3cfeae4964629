// A square matrix times a thin one (m x m times m x k, k a few columns), for
// the fits' iterative solves. Internal.
#ifndef BODYSCHEMA_SRC_CORE_THIN_PRODUCT_HPP_
#define BODYSCHEMA_SRC_CORE_THIN_PRODUCT_HPP_

#include <Eigen/Core>

namespace bodyschema::internal {

// A Y, column by column of A: each column of A is read once, and the k
// columns of the result stay in cache. Eigen's product packs A first, which
// at thousands of sensors took three times the product itself
// (docs/results.md, "Memory at 4,096 sensors"). The sum over A's columns
// runs in their order.
inline Eigen::MatrixXd ThinProduct(const Eigen::MatrixXd& a, const Eigen::MatrixXd& y) {
  const Eigen::Index m = a.rows(), columns = y.cols();
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(m, columns);
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    const double* column = a.col(j).data();
    for (Eigen::Index c = 0; c < columns; ++c) {
      const double scale = y(j, c);
      double* target = out.col(c).data();
      for (Eigen::Index i = 0; i < m; ++i) target[i] += column[i] * scale;
    }
  }
  return out;
}

}  // namespace bodyschema::internal

#endif  // BODYSCHEMA_SRC_CORE_THIN_PRODUCT_HPP_
