// Arrival times in the Python module, as `estimate --format arrivals`: a
// reader of the arrivals CSV, and the pairwise statistics or the far-field
// fit (docs/cli.md), bound by BindArrivals.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "bodyschema/arrival_model_choice.hpp"
#include "bodyschema/arrivals.hpp"
#include "bodyschema/far_field.hpp"
#include "bodyschema/format.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/point_source.hpp"
#include "python/conversions.hpp"

namespace bodyschema::python {

namespace {

// events x sensors, NaN where a sensor did not see an event; every other
// value finite.
Matrix ToArrivalTimes(const Array& times) {
  if (times.ndim() != 2) throw py::value_error("times must be a 2-D array (events x sensors)");
  Matrix m(static_cast<int>(times.shape(0)), static_cast<int>(times.shape(1)));
  std::copy(times.data(), times.data() + times.size(), m.data.begin());
  for (double v : m.data) {
    if (std::isinf(v)) throw py::value_error("times holds an infinite value (NaN marks a miss)");
  }
  return m;
}

py::array_t<int> IndexArray(const std::vector<int>& values) {
  py::array_t<int> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::dict Pairwise(const Matrix& times, int dim, ArrivalStatistic statistic) {
  ArrivalEstimator estimator(times.cols, dim, statistic);
  std::vector<double> event(static_cast<size_t>(times.cols));
  for (int k = 0; k < times.rows; ++k) {
    for (int s = 0; s < times.cols; ++s) event[s] = times(k, s);
    estimator.AddEvent(event);
  }
  const ArrivalSnapshot snapshot = estimator.TakeSnapshot();
  if (snapshot.status != MappingStatus::kOk) {
    throw py::value_error("after " + std::to_string(times.rows) + " events: " + snapshot.message);
  }
  py::dict d;
  d["model"] = "pairwise";
  d["positions"] = ToNumpy(snapshot.positions);
  d["statistic"] = ArrivalStatisticName(snapshot.statistic);
  d["events_skipped"] = snapshot.events_skipped;
  d["unmeasured_sensors"] = IndexArray(snapshot.unmeasured_sensors);
  return d;
}

// Sensors x events, as the fits take them.
Matrix BySensor(const Matrix& times) {
  Matrix by_sensor(times.cols, times.rows);
  for (int k = 0; k < times.rows; ++k) {
    for (int s = 0; s < times.cols; ++s) by_sensor(s, k) = times(k, s);
  }
  return by_sensor;
}

// The fields both models' results share.
template <typename Result>
py::dict ModelFields(const Result& fit) {
  if (fit.status != MappingStatus::kOk) throw py::value_error(fit.message);
  py::dict d;
  d["positions"] = ToNumpy(fit.positions);
  d["events_used"] =
      static_cast<int64_t>(std::count(fit.event_used.begin(), fit.event_used.end(), 1));
  d["cells_observed"] = fit.cells_observed;
  d["cells_rejected"] = fit.cells_rejected;
  d["residual_rms"] = fit.residual_rms;
  d["position_uncertainty"] = fit.position_uncertainty;
  d["unmeasured_sensors"] = IndexArray(fit.unmeasured_sensors);
  return d;
}

py::dict FarFieldFields(const FarFieldResult& fit) {
  py::dict d = ModelFields(fit);
  d["model"] = "far-field";
  d["directions"] = ToNumpy(fit.directions);
  return d;
}

py::dict PointSourceFields(const PointSourceResult& fit) {
  py::dict d = ModelFields(fit);
  d["model"] = "point-source";
  d["sources"] = ToNumpy(fit.sources);
  d["source_directions"] = ToNumpy(fit.source_directions);
  py::array_t<bool> far(static_cast<int64_t>(fit.source_far.size()));
  std::copy(fit.source_far.begin(), fit.source_far.end(), far.mutable_data());
  d["source_far"] = far;
  py::array_t<double> emitted(static_cast<int64_t>(fit.emission_times.size()));
  std::copy(fit.emission_times.begin(), fit.emission_times.end(), emitted.mutable_data());
  d["emission_times"] = emitted;
  return d;
}

py::dict FarField(const Matrix& times, int dim, double speed) {
  FarFieldOptions options;
  options.dim = dim;
  options.speed = speed;
  return FarFieldFields(FitFarField(BySensor(times), options));
}

py::dict PointSource(const Matrix& times, int dim, double speed) {
  if (dim < 2) throw py::value_error("dim 1: model=\"point-source\" needs 2 or 3");
  PointSourceOptions options;
  options.dim = dim;
  options.speed = speed;
  return PointSourceFields(FitPointSources(BySensor(times), options));
}

// model="auto": the chosen model's dict, with "model_choice" (the reason).
py::dict Chosen(const Matrix& times, int dim, double speed, ArrivalStatistic statistic) {
  const ArrivalModelChoice choice = ChooseArrivalModel(BySensor(times), dim, speed);
  py::dict d = choice.model == ArrivalModelKind::kFarField ? FarFieldFields(choice.far_field_fit)
               : choice.model == ArrivalModelKind::kPointSource
                   ? PointSourceFields(choice.point_source_fit)
                   : Pairwise(times, dim, statistic);
  d["model_choice"] = choice.reason;
  return d;
}

}  // namespace

void BindArrivals(py::module_& m) {
  m.def(
      "read_arrivals",
      [](const std::string& path) {
        ArrivalReader reader(path);
        std::vector<double> all, times;
        while (reader.Next(&times)) all.insert(all.end(), times.begin(), times.end());
        const int n = reader.num_sensors();
        py::array_t<double> out({static_cast<int64_t>(all.size() / n), static_cast<int64_t>(n)});
        std::copy(all.begin(), all.end(), out.mutable_data());
        return py::make_tuple(out, reader.sensor_names());
      },
      py::arg("path"),
      "(times (events x n, NaN where a sensor did not see an event), names) of an arrival-time "
      "CSV, as `estimate --format arrivals` reads it.");
  m.def(
      "estimate_arrivals",
      [](const Array& times, const std::string& model, int dim, const std::string& statistic,
         const py::object& speed) {
        const Matrix events = ToArrivalTimes(times);
        if (dim < 1 || dim > 3)
          throw py::value_error("dim " + std::to_string(dim) + ": must be 1, 2 or 3");
        const std::optional<double> c = NumberKeyword<double>(speed, "speed");
        if (model == "pairwise") {
          if (c) {
            throw py::value_error(
                "speed: needs model=\"far-field\", \"point-source\" or \"auto\" (a pairwise "
                "statistic has "
                "no metric scale)");
          }
          return Pairwise(events, dim,
                          ParseKeyword(kArrivalStatisticNames, "statistic", statistic));
        }
        if (!ParseEnum(kArrivalModelKindNames, model) && model != "auto") {
          std::vector<std::string> models = EnumNames(kArrivalModelKindNames);
          models.push_back("auto");
          throw py::value_error("model " + model +
                                ": must be pairwise, far-field, point-source or auto" +
                                DidYouMean(model, models));
        }
        const ArrivalStatistic parsed =
            ParseKeyword(kArrivalStatisticNames, "statistic", statistic);
        if (model != "auto" && statistic != "auto") {
          throw py::value_error("statistic " + statistic + ": not with model=\"" + model +
                                "\" (the model uses every event)");
        }
        if (c && !(*c > 0.0 && std::isfinite(*c))) {
          throw py::value_error("speed " + FormatNumber(*c) +
                                ": must be a number > 0 (343 for "
                                "sound in air, in m/s)");
        }
        if (model == "auto") return Chosen(events, dim, c.value_or(1.0), parsed);
        if (model == "point-source") return PointSource(events, dim, c.value_or(1.0));
        return FarField(events, dim, c.value_or(1.0));
      },
      py::arg("times"), py::kw_only(), py::arg("model") = "pairwise", py::arg("dim") = 2,
      py::arg("statistic") = "auto", py::arg("speed") = py::none(),
      "Positions from arrival times (events x sensors, NaN where a sensor did not see an "
      "event), as `estimate --format arrivals`: model \"pairwise\" (each pair's fenced "
      "statistic of |t_j - t_i|, `statistic` auto, mean or upper, mapped; up to scale) or "
      "\"far-field\" (plane waves: sensors, directions and times fitted together; in speed x "
      "time units, metres for a speed in m/s) or \"point-source\" (sources at unknown places "
      "and times: sensors, sources and emission times fitted together, dim 2 or 3; the same "
      "units; `sources` and `emission_times` in the dict) or \"auto\" (the one of the three the "
      "table follows: both models fitted and scored, `model_choice` saying why; `statistic` "
      "applies if it falls back to pairwise). A dict of positions (n x dim), "
      "unmeasured_sensors, `model` (the one used) and the model's own fields. ValueError as the "
      "command's errors.");
}

}  // namespace bodyschema::python
