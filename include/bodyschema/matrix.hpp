// Plain row-major matrix of doubles used across the public API.
//
// Kept deliberately small so that public headers do not pull in Eigen; the
// numerical routines convert internally.
#ifndef BODYSCHEMA_MATRIX_HPP_
#define BODYSCHEMA_MATRIX_HPP_

#include <cassert>
#include <cstddef>
#include <vector>

namespace bodyschema {

// A rows x cols matrix, row-major: element (r, c) is data[r * cols + c].
// Sensor positions are a Matrix with one row per sensor and one column per
// spatial dimension (x, y[, z]).
struct Matrix {
  int rows = 0;
  int cols = 0;
  std::vector<double> data;

  Matrix() = default;
  Matrix(int num_rows, int num_cols, double fill = 0.0)
      : rows(num_rows), cols(num_cols),
        data(static_cast<std::size_t>(num_rows) * num_cols, fill) {}

  double& operator()(int r, int c) {
    assert(r >= 0 && r < rows && c >= 0 && c < cols);
    return data[static_cast<std::size_t>(r) * cols + c];
  }
  double operator()(int r, int c) const {
    assert(r >= 0 && r < rows && c >= 0 && c < cols);
    return data[static_cast<std::size_t>(r) * cols + c];
  }
  bool operator==(const Matrix&) const = default;
};

}  // namespace bodyschema

#endif  // BODYSCHEMA_MATRIX_HPP_
