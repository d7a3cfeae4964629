// The Python module `bodyschema._core`: the estimator, the error measures
// and (when built) the simulator, with numpy arrays in and out. Errors become
// ValueError with the same one-line message as the command line's.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "bodyschema/body_parts.hpp"
#include "bodyschema/error.hpp"
#include "bodyschema/error_measures.hpp"
#include "bodyschema/estimator.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/nearest_name.hpp"
#include "bodyschema/sensor_names.hpp"
#include "bodyschema/state_file.hpp"
#include "python/conversions.hpp"
#include "report/estimate_report.hpp"
#if BODYSCHEMA_WITH_SIM
#include "bodyschema/sim.hpp"
#endif

namespace py = pybind11;
using namespace bodyschema;
using bodyschema::python::Array;
using bodyschema::python::NumberKeyword;
using bodyschema::python::PairsKeyword;
using bodyschema::python::ParseKeyword;
using bodyschema::python::ToMatrix;
using bodyschema::python::ToNumpy;

namespace {

// The preset and the keywords given, resolved as the CLI resolves its flags.
EstimatorOptions ResolveKeywords(const EstimatorChoices& choices) {
  try {
    return ResolveEstimatorOptions(choices);
  } catch (const OptionError& error) {
    if (error.field() == "follow_changes") {
      throw py::value_error(
          "follow_changes: needs method=\"robust\" or \"fused\" (the paper's method never "
          "adapts)");
    }
    throw py::value_error(error.what());
  }
}

std::vector<std::string> DefaultNames(int n) {
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back("s" + std::to_string(i + 1));
  return names;
}

// The estimator with its sensors' names (kept for saved state).
class PyEstimator {
 public:
  PyEstimator(int num_sensors, const EstimatorOptions& options, std::vector<std::string> names)
      : estimator_(Make(num_sensors, options)), names_(std::move(names)) {
    if (names_.empty()) names_ = DefaultNames(num_sensors);
    if (static_cast<int>(names_.size()) != num_sensors) {
      throw py::value_error("names: " + std::to_string(names_.size()) + " names for " +
                            std::to_string(num_sensors) + " sensors");
    }
    // the CLI's rules, so that every state it saves the CLI can resume
    if (auto problem = SensorNamesProblem(names_)) throw py::value_error("names: " + *problem);
  }
  explicit PyEstimator(SavedState saved)
      : estimator_(saved.state), names_(std::move(saved.sensor_names)) {}

  // One call at a time on one estimator, from any number of Python threads:
  // every method takes this lock, and waits for it with the GIL released (a
  // thread that holds the lock may need the GIL, never the other way round).
  std::unique_lock<std::mutex> Lock() const {
    py::gil_scoped_release release;
    return std::unique_lock<std::mutex>(*mutex_);
  }

  // One row (n,) or a block (rows, n), float64, row-major; no copy when the
  // array is already C-contiguous float64. Returns the updates that ran.
  int64_t AddSamples(const Array& samples) {
    const auto lock = Lock();
    const int n = estimator_.num_sensors();
    if (samples.ndim() == 1 && samples.shape(0) == n) {
      return estimator_.AddSample(std::span<const double>(samples.data(), n)) ? 1 : 0;
    }
    if (samples.ndim() != 2 || samples.shape(1) != n) {
      throw py::value_error("samples must have shape (" + std::to_string(n) + ",) or (rows, " +
                            std::to_string(n) + ")");
    }
    py::gil_scoped_release release;
    return estimator_.AddBlock(std::span<const double>(samples.data(), samples.size()));
  }

  py::dict Snapshot() const {
    const auto lock = Lock();
    const bodyschema::Snapshot s = [&] {
      py::gil_scoped_release release;
      return estimator_.TakeSnapshot();
    }();
    const int n = s.num_sensors;
    py::dict d;
    d["positions"] = ToNumpy(s.positions);
    const bodyschema::LagDiagnostics& lags = s.lag_diagnostics;
    py::dict diagnostics;
    diagnostics["updates"] = lags.updates;
    diagnostics["pair_updates"] = lags.pair_updates;
    diagnostics["measured"] = lags.measured;
    diagnostics["on_edge"] = lags.on_edge;
    diagnostics["weak"] = lags.weak;
    d["lag_diagnostics"] = diagnostics;
    // n x n for every method: zeros for the similarity method, which searches no lags
    d["lag_statistic"] = ToNumpy(s.lag_statistic.data.empty() ? Matrix(n, n) : s.lag_statistic);
    d["correlation_statistic"] = ToNumpy(s.correlation_statistic);
    // their earlier names, kept for the scripts that use them
    d["tdoa_average"] = d["lag_statistic"];
    d["correlation_average"] = d["correlation_statistic"];
    // n x n for every method: zeros for the similarity method, which keeps none
    py::array_t<int64_t> counts({n, n});
    std::fill_n(counts.mutable_data(), static_cast<size_t>(n) * static_cast<size_t>(n), 0);
    std::copy(s.valid_count.begin(), s.valid_count.end(), counts.mutable_data());
    d["counts"] = counts;
    d["dissimilarities"] = ToNumpy(s.dissimilarities.values);
    py::array_t<bool> known({n, n});
    for (size_t k = 0; k < s.dissimilarities.known.size(); ++k) {
      known.mutable_data()[k] = s.dissimilarities.known[k] != 0;
    }
    d["known"] = known;
    py::array_t<double> weights({n, n});
    std::copy(s.dissimilarities.weights.begin(), s.dissimilarities.weights.end(),
              weights.mutable_data());
    d["weights"] = weights;
    d["unmeasured_sensors"] = s.unmeasured_sensors;
    d["event_like_sensors"] = s.event_like_sensors;
    d["neighbour_graph"] = py::none();
    if (s.neighbour_graph) {
      py::dict graph;
      graph["neighbours"] = s.neighbour_graph->neighbours;
      graph["mutual"] = s.neighbour_graph->mutual;
      d["neighbour_graph"] = graph;
    }
    d["samples_seen"] = s.samples_seen;
    d["updates"] = s.updates;
    d["window_used"] = s.window_used;
    d["max_lag_used"] = s.max_lag_used;
    d["period"] = s.period;
    d["lag_spread"] = ToNumpy(estimator_.LagSpread());
    const PartEvidence parts = estimator_.PartSpread();
    d["part_spread"] = ToNumpy(parts.spread);
    d["part_silhouette_needed"] = parts.silhouette_needed;
    d["part_signal_correlation"] = parts.signal_correlation.data.empty()
                                       ? py::object(py::none())
                                       : py::object(ToNumpy(parts.signal_correlation));
    d["status"] = MappingStatusName(s.status);
    d["message"] = s.message;
    if (!s.restart_count.empty()) {
      py::array_t<int64_t> restarts({n, n});
      std::copy(s.restart_count.begin(), s.restart_count.end(), restarts.mutable_data());
      d["restart_count"] = restarts;
    }
    return d;
  }

  py::bytes State() const {
    const auto lock = Lock();
    return py::bytes(SerializeState(estimator_.state(), names_, 0.0));
  }
  static PyEstimator FromState(const py::bytes& bytes) {
    return PyEstimator(ParseState(std::string(bytes), "<state>"));
  }

  // a value read under the lock
  template <typename Reader>
  auto Read(Reader read) const {
    const auto lock = Lock();
    return read(estimator_);
  }
  const std::vector<std::string>& names() const { return names_; }  // never changes

 private:
  static TdoaEstimator Make(int num_sensors, const EstimatorOptions& options) {
    return TdoaEstimator(num_sensors, options);
  }
  TdoaEstimator estimator_;
  std::vector<std::string> names_;
  std::unique_ptr<std::mutex> mutex_ = std::make_unique<std::mutex>();
};

// Estimator(num_sensors, preset, **keywords): a misspelt keyword is a
// one-line TypeError naming the nearest one (pybind11's own is many lines).
PyEstimator MakeEstimator(int num_sensors, const std::string& preset, const py::kwargs& kwargs) {
  static const std::vector<std::string> kKeywords = {
      "window", "max_lag", "stride", "rate", "dim", "backend", "method",
      "mapper", "follow_changes", "smoothing", "neighbours", "pairs", "names"};
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    if (std::find(kKeywords.begin(), kKeywords.end(), key) == kKeywords.end()) {
      throw py::type_error("Estimator: unknown keyword '" + key + "'" + DidYouMean(key, kKeywords));
    }
  }
  auto get = [&](const char* key) {
    return kwargs.contains(key) ? py::reinterpret_borrow<py::object>(kwargs[key]) : py::none();
  };
  auto text = [&](const char* key, const char* fallback) {
    const py::object value = get(key);
    if (value.is_none()) return std::string(fallback);
    if (!py::isinstance<py::str>(value)) {
      throw py::value_error(std::string(key) + " " + py::repr(value).cast<std::string>() +
                            ": must be a string");
    }
    return value.cast<std::string>();
  };
  std::optional<bool> follow_changes;
  if (const py::object value = get("follow_changes"); !value.is_none()) {
    if (!py::isinstance<py::bool_>(value)) {
      throw py::value_error("follow_changes " + py::repr(value).cast<std::string>() +
                            ": must be True or False");
    }
    follow_changes = value.cast<bool>();
  }
  std::vector<std::string> names;
  if (const py::object value = get("names"); !value.is_none()) {
    try {
      names = value.cast<std::vector<std::string>>();
    } catch (const py::cast_error&) {
      throw py::value_error("names: must be a list of strings, one per sensor");
    }
  }
  EstimatorChoices choices;
  choices.preset = ParseKeyword(kEstimatorPresetNames, "preset", preset);
  choices.window = NumberKeyword<int>(get("window"), "window");
  choices.max_lag = NumberKeyword<int>(get("max_lag"), "max_lag");
  choices.stride = NumberKeyword<int>(get("stride"), "stride");
  choices.rate = NumberKeyword<double>(get("rate"), "rate");
  choices.dim = NumberKeyword<int>(get("dim"), "dim");
  choices.smoothing = NumberKeyword<int>(get("smoothing"), "smoothing");
  choices.neighbours = NumberKeyword<int>(get("neighbours"), "neighbours");
  choices.backend = ParseKeyword(kLagSearchBackendNames, "backend", text("backend", "auto"));
  choices.method = ParseKeyword(kEstimatorMethodNames, "method", text("method", "paper"));
  choices.mapper = ParseKeyword(kMapperKindNames, "mapper", text("mapper", "default"));
  choices.follow_changes = follow_changes;
  choices.nearest_pairs = PairsKeyword(get("pairs"));
  return PyEstimator(num_sensors, ResolveKeywords(choices), names);
}

py::dict OptionsDict(const EstimatorOptions& o) {
  py::dict d;
  d["window"] = o.window;
  d["max_lag"] = o.max_lag;
  d["stride"] = o.stride;
  d["rate"] = o.rate;
  d["dim"] = o.dim;
  d["backend"] = LagSearchBackendName(o.backend);
  d["method"] = EstimatorMethodName(o.method);
  d["mapper"] = MapperKindName(o.mapper);
  d["follow_changes"] = o.robust_lags() && o.follow_changes;
  d["smoothing"] = o.smoothing;
  d["activity_window"] = o.activity_window;
  d["neighbours"] = o.neighbours;
  d["pairs"] = o.nearest_pairs >= 1 ? py::object(py::int_(o.nearest_pairs)) : py::str("all");
  return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "bodyschema: sensor positions from the time differences of arrival of the changes "
            "they see (Sugiura et al.). See docs/python.md.";
  // the library's errors carry the CLI's one-line messages
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {  // OptionError, AddSample's NaN, bad state
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.attr("HAS_SIM") = static_cast<bool>(BODYSCHEMA_WITH_SIM);
  m.attr("__version__") = BODYSCHEMA_VERSION;

  py::class_<PyEstimator>(m, "Estimator", R"doc(
The streaming estimator (paper eqs. 1-7, then classical MDS), with method="robust" ours
(docs/method.md, "The robust method"), or with method="similarity" the signal-similarity
sensor map (no lags; "The similarity map").

Estimator(num_sensors, preset="khepera", *, window=None, max_lag=None, stride=None,
          rate=None, dim=None, backend="auto", method="paper", mapper="default",
          follow_changes=None, smoothing=None, neighbours=None, pairs=None, names=None)

Lengths are in samples. `preset` is Table 1's khepera (w 60, T 90, stride 10, lambda 0.001,
dim 2) or quadruped (w 80, T 200, dim 3); keywords override it. Raises ValueError on a bad
option, with the command line's message.)doc")
      .def(py::init(&MakeEstimator), py::arg("num_sensors"), py::arg("preset") = "khepera")
      .def("__repr__",
           [](const PyEstimator& e) {
             return e.Read([](const TdoaEstimator& t) {
               return "<bodyschema.Estimator: " + std::to_string(t.num_sensors()) + " sensors, " +
                      EstimatorMethodName(t.options().method) + " method, w " +
                      std::to_string(t.options().window) + ", T " +
                      std::to_string(t.options().max_lag) + ", " +
                      std::to_string(t.samples_seen()) + " samples seen, " +
                      std::to_string(t.updates()) + " updates>";
             });
           })
      .def("add_samples", &PyEstimator::AddSamples, py::arg("samples"),
           "Add one sample (shape (n,)) or a block (shape (rows, n)), float64. Returns the number "
           "of updates that ran. A NaN or infinite value raises ValueError naming the sensor and "
           "the sample, and nothing of that sample is kept.")
      .def("snapshot", &PyEstimator::Snapshot,
           "What the estimator knows now, as a dict of numpy arrays: positions (n x dim, TDOA "
           "samples, centred), lag_statistic and correlation_statistic (n x n: eq. 7's "
           "averages for the paper's method; tdoa_average and correlation_average are their "
           "old names), lag_diagnostics (how this run's lag searches went: updates, "
           "pair_updates, measured, on_edge, weak), counts "
           "(measured updates per ordered pair; zeros for the similarity method), "
           "dissimilarities, weights and known (what the mapper got), "
           "unmeasured_sensors, event_like_sensors (the similarity and fused methods: sensors "
           "at rest until touched), neighbour_graph (Isomap's graph, the similarity and fused "
           "methods: a dict of neighbours and mutual; else None), samples_seen, updates, "
           "status ('ok', 'not enough data', "
           "'failed') and message; the robust method following changes adds restart_count "
           "(n x n: how often a change restarted each ordered pair).")
      .def_property_readonly("num_sensors", [](const PyEstimator& e) {
        return e.Read([](const TdoaEstimator& t) { return t.num_sensors(); });
      })
      .def_property_readonly("samples_seen", [](const PyEstimator& e) {
        return e.Read([](const TdoaEstimator& t) { return t.samples_seen(); });
      })
      .def_property_readonly("updates", [](const PyEstimator& e) {
        return e.Read([](const TdoaEstimator& t) { return t.updates(); });
      })
      .def_property_readonly("names", &PyEstimator::names)
      .def_property_readonly("options", [](const PyEstimator& e) {
        return OptionsDict(e.Read([](const TdoaEstimator& t) { return t.options(); }));
      })
      .def_property_readonly("state", &PyEstimator::State,
                             "The whole state as bytes (the format of `estimate --save-state`).")
      .def("recording_too_short",
           [](const PyEstimator& e, int64_t num_samples) {
             return e.Read([](const TdoaEstimator& t) { return t.options(); })
                 .RecordingLengthProblem(num_samples);
           },
           py::arg("num_samples"),
           "Why `num_samples` samples are too few for one update (w + 2T), or None.")
      .def_static("from_state", &PyEstimator::FromState, py::arg("state"),
                  "An estimator resumed from `state` bytes (or a --save-state file's contents).")
      .def(py::pickle([](const PyEstimator& e) { return e.State(); },
                      [](const py::bytes& bytes) { return PyEstimator::FromState(bytes); }));

  bodyschema::python::BindGeometry(m);
  bodyschema::python::BindArrivals(m);
  bodyschema::python::BindLargeArrays(m);
  m.def("plot",
        [](const Array& positions, const std::string& path,
           std::optional<std::vector<std::string>> names, std::optional<Array> truth) {
          report::EstimateReportData data;
          data.positions = ToMatrix(positions, "positions");
          const int n = data.positions.rows;
          if (n < 2 || data.positions.cols < 1 || data.positions.cols > 3) {
            throw py::value_error("positions must be n x 1..3 with n >= 2");
          }
          data.names = names.value_or(DefaultNames(n));
          if (static_cast<int>(data.names.size()) != n) {
            throw py::value_error("names: one per sensor");
          }
          data.recording = "the estimate";
          if (truth) {
            data.truth = TruthForEstimate(ToMatrix(*truth, "truth"), data.positions.cols);
            if (data.truth.rows != n) throw py::value_error("truth: one row per sensor");
            data.errors = EvaluateSchema(data.truth, data.positions, {});
          }
          if (!report::IsPlotPath(path)) throw py::value_error(path + ": must end in .png or .svg");
          report::WriteLayoutPlot(path, data);
        },
        py::arg("positions"), py::arg("path"), py::arg("names") = py::none(),
        py::arg("truth") = py::none(),
        "Draw a layout into PATH.png or PATH.svg (gnuplot), as `estimate --plot` does: with "
        "`truth`, the estimate aligned onto it and both errors in the title; 3D as three views.");
  m.def("read_recording",
        [](const std::string& path) {
          const Recording r = ReadRecordingCsv(path);
          py::array_t<double> samples({r.num_samples(), static_cast<int64_t>(r.num_sensors())});
          std::copy(r.samples.begin(), r.samples.end(), samples.mutable_data());
          return py::make_tuple(samples, r.sensor_names);
        },
        py::arg("path"), "(samples (rows x n), names) of a recording CSV.");
  m.def("read_positions",
        [](const std::string& path, const std::vector<std::string>& names) {
          const SensorPositions table = ReadPositionsCsv(path);
          return ToNumpy(MatchPositions(table, names, path));
        },
        py::arg("path"), py::arg("names"),
        "A positions CSV (sensor,x,y[,z]) in the order of `names`.");
#if BODYSCHEMA_WITH_SIM
  m.def("_simulate",
        [](const std::string& scenario_name, std::optional<int64_t> steps,
           std::optional<uint64_t> seed, std::optional<double> noise) {
          Scenario scenario = LoadScenario(scenario_name);
          if (steps) {
            if (*steps < 1) throw py::value_error("steps must be >= 1");
            scenario.steps = *steps;
          }
          if (seed) scenario.seed = *seed;
          if (noise) {
            if (!(*noise >= 0.0 && *noise <= kMaxScenarioNoise)) {
              throw py::value_error("noise must be in 0..1000");
            }
            scenario.noise = *noise;
          }
          Simulation simulation(scenario);
          const int n = static_cast<int>(simulation.sensor_names().size());
          py::array_t<double> readings({scenario.steps, static_cast<int64_t>(n)});
          double* out = readings.mutable_data();
          {
            py::gil_scoped_release release;
            for (int64_t k = 0; k < scenario.steps; ++k) {
              if (k > 0) simulation.Step();
              const auto values = simulation.readings();
              for (int i = 0; i < n; ++i) out[k * n + i] = RecordingWriter::QuantiseReading(values[i]);
            }
          }
          return py::make_tuple(readings, simulation.sensor_names(),
                                ToNumpy(simulation.SensorPositionsInBody()));
        },
        py::arg("scenario"), py::arg("steps") = py::none(), py::arg("seed") = py::none(),
        py::arg("noise") = py::none());
#endif
}
