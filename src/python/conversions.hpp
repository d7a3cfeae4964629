// numpy arrays and Python keywords to the library's types, each bad value a
// ValueError with the command line's message; the module's parts that live in
// files of their own. Included by the Python module's sources only.
#ifndef BODYSCHEMA_SRC_PYTHON_CONVERSIONS_HPP_
#define BODYSCHEMA_SRC_PYTHON_CONVERSIONS_HPP_

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <type_traits>

#include "bodyschema/enum_table.hpp"
#include "bodyschema/matrix.hpp"
#include "bodyschema/nearest_name.hpp"

namespace bodyschema::python {

namespace py = pybind11;

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A Matrix as a new numpy array (rows x cols).
inline py::array_t<double> ToNumpy(const Matrix& m) {
  py::array_t<double> out({m.rows, m.cols});
  std::copy(m.data.begin(), m.data.end(), out.mutable_data());
  return out;
}

// A 2-D float64 array (rows x cols) as a Matrix; ValueError naming `what`.
inline Matrix ToMatrix(const Array& a, const std::string& what) {
  if (a.ndim() != 2) throw py::value_error(what + " must be a 2-D array (sensors x coordinates)");
  Matrix m(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)));
  std::copy(a.data(), a.data() + a.size(), m.data.begin());
  for (double v : m.data) {
    if (!std::isfinite(v)) throw py::value_error(what + " holds a NaN or infinite value");
  }
  return m;
}

// `text` as one of an enum's names, or ValueError "method fast: must be paper, robust or
// similarity".
template <typename Enum, size_t N>
Enum ParseKeyword(const EnumName<Enum> (&table)[N], const std::string& keyword,
                  const std::string& text) {
  const std::optional<Enum> parsed = ParseEnum(table, text);
  if (!parsed) {
    throw py::value_error(keyword + " " + text + ": must be " + EnumChoices(table) +
                          DidYouMean(text, EnumNames(table)));
  }
  return *parsed;
}

// A numeric keyword: None, or a number that is not a bool (True is no rate).
template <typename T>
std::optional<T> NumberKeyword(const py::object& value, const std::string& keyword) {
  if (value.is_none()) return std::nullopt;
  if (py::isinstance<py::bool_>(value)) {
    throw py::value_error(keyword + " " + py::str(value).cast<std::string>() +
                          ": must be a number, not a bool");
  }
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    throw py::value_error(keyword + " " + py::repr(value).cast<std::string>() + ": must be " +
                          (std::is_integral_v<T> ? "an integer" : "a number"));
  }
}

// pairs: None, "all" (0), "auto" (kAutoNearestPairs) or K >= 1, nearest K
// (large_array_bindings.cpp).
std::optional<int> PairsKeyword(const py::object& value);

// The error measures, frames, scale, exports and body parts (geometry_bindings.cpp).
void BindGeometry(py::module_& m);
// The arrival times (arrivals_bindings.cpp).
void BindArrivals(py::module_& m);
// Candidate pairs, the pair search and sparse SMACOF (large_array_bindings.cpp).
void BindLargeArrays(py::module_& m);

}  // namespace bodyschema::python

#endif  // BODYSCHEMA_SRC_PYTHON_CONVERSIONS_HPP_
