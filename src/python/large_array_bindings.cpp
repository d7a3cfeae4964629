// Large arrays in the Python module: candidate pairs, the lag search over a
// list of pairs and sparse weighted SMACOF (candidate_pairs.hpp,
// lag_search.hpp, smacof.hpp), bound by BindLargeArrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "bodyschema/candidate_pairs.hpp"
#include "bodyschema/estimator_options.hpp"
#include "bodyschema/lag_search.hpp"
#include "bodyschema/smacof.hpp"
#include "python/conversions.hpp"

namespace bodyschema::python {

namespace {

using IntArray = py::array_t<int, py::array::c_style | py::array::forcecast>;

// samples: rows of time, one column per sensor, as a recording holds them.
SensorWindows WindowsOf(const Array& samples, int window, int max_lag) {
  if (samples.ndim() != 2 || samples.shape(1) < 2) {
    throw py::value_error("samples must be 2-D: one row per sample, one column per sensor (>= 2)");
  }
  SensorWindows windows;
  windows.num_sensors = static_cast<int>(samples.shape(1));
  windows.window = window;
  windows.max_lag = max_lag;
  const int rows = static_cast<int>(samples.shape(0)), n = windows.num_sensors;
  if (window < 2 || max_lag < 0 || rows != windows.length()) {
    throw py::value_error("samples must have window + 2 max_lag rows (" +
                          std::to_string(window + 2 * max_lag) +
                          "), window >= 2, max_lag >= 0; "
                          "got " +
                          std::to_string(rows) + " rows");
  }
  windows.samples.resize(static_cast<size_t>(rows) * n);
  const auto view = samples.unchecked<2>();
  for (int k = 0; k < rows; ++k) {
    for (int c = 0; c < n; ++c) {
      const double v = view(k, c);
      if (!std::isfinite(v)) {
        throw py::value_error("samples[" + std::to_string(k) + ", " + std::to_string(c) +
                              "] is not finite");
      }
      windows.samples[static_cast<size_t>(c) * rows + k] = v;
    }
  }
  return windows;
}

std::vector<SensorPair> PairsOf(const IntArray& pairs) {
  if (pairs.ndim() != 2 || pairs.shape(1) != 2) throw py::value_error("pairs must be P x 2");
  std::vector<SensorPair> out(pairs.shape(0));
  const auto view = pairs.unchecked<2>();
  for (size_t k = 0; k < out.size(); ++k) out[k] = {view(k, 0), view(k, 1)};
  return out;
}

IntArray PairsArray(const std::vector<SensorPair>& pairs) {
  IntArray out({static_cast<py::ssize_t>(pairs.size()), py::ssize_t{2}});
  auto view = out.mutable_unchecked<2>();
  for (size_t k = 0; k < pairs.size(); ++k) view(k, 0) = pairs[k].i, view(k, 1) = pairs[k].j;
  return out;
}

}  // namespace

std::optional<int> PairsKeyword(const py::object& value) {
  if (value.is_none()) return std::nullopt;
  if (py::isinstance<py::str>(value)) {
    const std::string name = value.cast<std::string>();
    if (name == "all") return 0;
    if (name == "auto") return kAutoNearestPairs;
  } else if (py::isinstance<py::int_>(value) && !py::isinstance<py::bool_>(value)) {
    // compared as Python ints: a K past C's range is refused, not overflowed
    if (py::int_(1) <= value && value <= py::int_(1 << 20)) return value.cast<int>();
  }
  throw py::value_error("pairs " + py::repr(value).cast<std::string>() +
                        ": must be 'all', 'auto' or a whole number K >= 1 (nearest K)");
}

void BindLargeArrays(py::module_& m) {
  m.def(
      "candidate_pairs",
      [](const Array& samples, int nearest, int far, uint64_t seed) {
        if (samples.ndim() != 2) throw py::value_error("samples must be 2-D");
        const int rows = static_cast<int>(samples.shape(0));
        const SensorWindows windows = WindowsOf(samples, rows, 0);  // the whole buffer
        return PairsArray(CandidatePairs(windows, {nearest, far, seed}));
      },
      py::arg("samples"), py::arg("nearest") = 16, py::arg("far") = 2, py::arg("seed") = 1,
      "The pairs worth a lag search in a large array: samples (L x n, one column per sensor); "
      "each sensor's `nearest` partners of largest zero-lag correlation over the L samples and "
      "`far` random ones; P x 2 int array of pairs i < j, each once, sorted. ValueError for "
      "nearest outside 1 .. n - 1.");
  m.def(
      "search_pairs",
      [](const Array& samples, int window, int max_lag, const IntArray& pairs,
         const std::string& backend, int threads) {
        const SensorWindows windows = WindowsOf(samples, window, max_lag);
        const std::vector<SensorPair> list = PairsOf(pairs);
        PairLagResult result;
        CreateLagSearch(ParseKeyword(kLagSearchBackendNames, "backend", backend), threads,
                        windows.num_sensors)
            ->SearchPairs(windows, list, &result);
        py::dict out;
        out["tdoa"] = py::array_t<int>(result.tdoa.size(), result.tdoa.data());
        out["peak_correlation"] =
            py::array_t<double>(result.peak_correlation.size(), result.peak_correlation.data());
        std::vector<bool> valid(result.valid.begin(), result.valid.end());
        out["valid"] = py::array_t<bool>(py::cast(valid));
        return out;
      },
      py::arg("samples"), py::arg("window"), py::arg("max_lag"), py::arg("pairs"),
      py::arg("backend") = "auto", py::arg("threads") = 1,
      "One lag search (eqs. 1-3) over a list of ordered pairs: samples ((window + 2 max_lag) x "
      "n, oldest first), pairs (P x 2: (i, j) is tdoa[i][j]); a dict of tdoa (samples; positive: "
      "j sees a change before i), peak_correlation and valid, one entry per pair: the all-pairs "
      "search's at those entries, bit for bit.");
  m.def(
      "sparse_smacof",
      [](int num_sensors, const IntArray& pairs, const Array& dissimilarities, const Array& weights,
         int dim, std::optional<Array> start) {
        const std::vector<SensorPair> list = PairsOf(pairs);
        if (dissimilarities.ndim() != 1 || weights.ndim() != 1 ||
            dissimilarities.shape(0) != static_cast<py::ssize_t>(list.size()) ||
            weights.shape(0) != static_cast<py::ssize_t>(list.size())) {
          throw py::value_error("dissimilarities and weights must have one entry per pair");
        }
        SparseDissimilarities d;
        d.num_sensors = num_sensors;
        for (size_t k = 0; k < list.size(); ++k) {
          d.pairs.push_back({list[k].i, list[k].j, dissimilarities.at(k), weights.at(k)});
        }
        SparseSmacofOptions options;
        Matrix start_positions;
        if (start) {
          start_positions = ToMatrix(*start, "start");
          options.start = &start_positions;
        }
        SmacofReport report;
        const MappingResult map = SparseWeightedSmacof(d, dim, options, &report);
        py::dict out;
        out["positions"] = ToNumpy(map.positions);
        out["status"] = EnumNameOf(kMappingStatusNames, map.status);
        out["message"] = map.message;
        out["unmeasured_sensors"] = map.unmeasured_sensors;
        out["iterations"] = report.iterations;
        out["stress"] = report.stress.empty() ? 0.0 : report.stress.back();
        return out;
      },
      py::arg("num_sensors"), py::arg("pairs"), py::arg("dissimilarities"), py::arg("weights"),
      py::arg("dim") = 2, py::arg("start") = py::none(),
      "Sparse weighted SMACOF: positions (num_sensors x dim) fitting the listed pairs (P x 2, "
      "i < j, each once) to their dissimilarities with their weights (pairs of weight <= 0 left "
      "out), in O(n + P) memory; `start` (n x dim) the previous map for an online update. A "
      "dict of positions, status ('ok', 'not enough data', 'failed'), message, "
      "unmeasured_sensors, iterations and the final stress.");
}

}  // namespace bodyschema::python
