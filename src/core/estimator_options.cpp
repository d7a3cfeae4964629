// Table 1's presets and the options' constraints.
#include <algorithm>
#include <sstream>

#include "bodyschema/estimator.hpp"

namespace bodyschema {

bool ParseEstimatorMethod(const std::string& name, EstimatorMethod* method) {
  const auto parsed = ParseEnum(kEstimatorMethodNames, name);
  if (parsed) *method = *parsed;
  return parsed.has_value();
}

std::string EstimatorMethodName(EstimatorMethod method) {
  return EnumNameOf(kEstimatorMethodNames, method);
}

MapperKind DefaultMapper(EstimatorMethod method) {
  switch (method) {
    case EstimatorMethod::kRobust: return MapperKind::kWeightedSmacof;
    case EstimatorMethod::kSimilarity: return MapperKind::kIsomap;
    case EstimatorMethod::kFused: return MapperKind::kNonmetricSmacof;
    case EstimatorMethod::kPaper: break;
  }
  return MapperKind::kClassicalMds;
}

int DefaultSmoothing(EstimatorMethod method) { return method == EstimatorMethod::kFused ? 3 : 5; }

namespace {

// The method's own mapper, not a given one, and a metric fit of the known
// pairs (the paper's and the robust method's): sparse SMACOF with nearest
// pairs, as classical MDS would fill the pairs never searched with the mean.
bool PairsChooseTheMapper(const EstimatorOptions& options) {
  const MapperKind own = DefaultMapper(options.method);
  return options.mapper == MapperKind::kMethodDefault &&
         (own == MapperKind::kClassicalMds || own == MapperKind::kWeightedSmacof);
}

}  // namespace

EstimatorOptions PresetOptions(EstimatorPreset preset) {
  return preset == EstimatorPreset::kQuadruped ? EstimatorOptions::Quadruped()
                                               : EstimatorOptions::Khepera();
}

EstimatorOptions ResolveEstimatorOptions(const EstimatorChoices& choices) {
  EstimatorOptions options = PresetOptions(choices.preset);
  options.window = choices.window.value_or(options.window);
  options.max_lag = choices.max_lag.value_or(options.max_lag);
  options.stride = choices.stride.value_or(options.stride);
  options.rate = choices.rate.value_or(options.rate);
  options.dim = choices.dim.value_or(options.dim);
  options.threads = choices.threads.value_or(options.threads);
  options.backend = choices.backend.value_or(options.backend);
  options.method = choices.method.value_or(options.method);
  if (choices.follow_changes) {
    if (!options.robust_lags()) {
      throw OptionError("follow_changes",
                        "follow_changes needs the robust or the fused method "
                        "(the paper's method never adapts)");
    }
    options.follow_changes = *choices.follow_changes;
  }
  if (choices.smoothing) {
    if (!options.similarity_sums()) {
      throw OptionError("smoothing",
                        "smoothing needs the similarity or the fused method (the "
                        "others correlate windows of the raw signals)");
    }
    options.smoothing = *choices.smoothing;
  }
  // smoothing and activity_window stay as given (0: not): the estimator
  // resolves them, the window from whether the smoothing was given
  options.neighbours = choices.neighbours.value_or(options.neighbours);
  options.nearest_pairs = choices.nearest_pairs.value_or(options.nearest_pairs);
  options.mapper = choices.mapper.value_or(MapperKind::kMethodDefault);
  // with auto pairs such a mapper depends on the sensors: the estimator
  // resolves it when it knows them
  if (options.nearest_pairs != kAutoNearestPairs || !PairsChooseTheMapper(options)) {
    options.mapper = ResolvedMapper(options);
  }
  if (choices.neighbours && ResolvedMapper(options) != MapperKind::kIsomap &&
      options.method != EstimatorMethod::kFused) {
    throw OptionError("neighbours", "neighbours needs the isomap mapper (mapper " +
                                        MapperKindName(ResolvedMapper(options)) +
                                        " links every pair)");
  }
  if (auto error = options.Problem()) throw *error;
  return options;
}

namespace {

// The n x n arrays a state of these options does not keep (StateArray::kept),
// in units of n^2 values.
double UnkeptPairArrays(int num_sensors, const EstimatorOptions& options) {
  EstimatorState probe;
  probe.options = options;
  probe.num_sensors = num_sensors;
  const double nn = static_cast<double>(num_sensors) * num_sensors;
  double unkept = 0.0;
  for (const StateGroup& group : StateGroups()) {
    for (const StateArray& array : group.arrays) {
      if (array.kept && !array.kept(probe)) unkept += static_cast<double>(group.length(probe)) / nn;
    }
  }
  return unkept;
}

}  // namespace

double EstimatorMemoryBytes(int num_sensors, const EstimatorOptions& options) {
  const double n = num_sensors, nn = n * n;
  const bool robust = options.robust_lags();
  // the state's n x n arrays (9, and 9 more for the robust method), a
  // snapshot's, the lag search's and a mapping's working copies: 20 and 33 in
  // all, fitted to the peaks /usr/bin/time measured on 1,024 sensors (143 MB
  // and 252 MB before the parts' three correlation arrays, 164 MB the paper's
  // after: docs/cli.md, --max-memory)
  // (less those a method does not keep, since state file version 11: the
  // eq. (7) averages but for the paper's method, the counts and the parts'
  // lag statistics for the similarity method, which searches no lags)
  const double matrices = (robust ? 33.0 : 20.0) - UnkeptPairArrays(num_sensors, options);
  const double ring = static_cast<double>(options.buffer_length()) * n;
  const double autocorrelation = robust ? AutocorrelationLags(options) * n : 0.0;
  // the similarity method: its products, and Isomap's graph and geodesics
  // (1,024 sensors: 167 MB measured, 178 MB estimated, before the parts')
  const double similarity = options.similarity_sums() ? 4.0 : 0.0;
  return 8.0 * ((matrices + similarity) * nn + ring + autocorrelation);
}

MapperKind ResolvedMapper(const EstimatorOptions& options) {
  if (options.nearest_pairs >= 1 && PairsChooseTheMapper(options)) return MapperKind::kSparseSmacof;
  return options.mapper == MapperKind::kMethodDefault ? DefaultMapper(options.method)
                                                      : options.mapper;
}

int ResolvedSmoothing(const EstimatorOptions& options) {
  return options.smoothing == 0 ? DefaultSmoothing(options.method) : options.smoothing;
}

int ResolvedActivityWindow(const EstimatorOptions& options) {
  return options.activity_window != 0 ? options.activity_window : options.smoothing;
}

int ResolvedNearestPairs(const EstimatorOptions& options, int num_sensors) {
  if (options.nearest_pairs != kAutoNearestPairs) return options.nearest_pairs;
  return num_sensors >= kNearestPairsFromSensors ? kAutoNearestPartners : 0;
}

EstimatorOptions EstimatorOptions::Khepera() {
  EstimatorOptions options;
  options.window = 60;
  options.max_lag = 90;
  options.stride = 10;
  options.rate = 0.001;
  options.dim = 2;
  return options;
}

EstimatorOptions EstimatorOptions::Quadruped() {
  EstimatorOptions options;
  options.window = 80;
  options.max_lag = 200;
  options.stride = 10;
  options.rate = 0.001;
  options.dim = 3;
  return options;
}

std::optional<OptionError> EstimatorOptions::Problem() const {
  auto fail = [](const char* field, const std::string& message) {
    return std::optional<OptionError>(OptionError(field, message));
  };
  if (window < 2) return fail("window", "window " + std::to_string(window) + " must be >= 2");
  if (max_lag < 0) {
    return fail("max_lag", "max_lag " + std::to_string(max_lag) + " must be >= 0");
  }
  if (stride < 1) return fail("stride", "stride " + std::to_string(stride) + " must be >= 1");
  // written so that NaN fails too
  if (!(rate > 0.0 && rate <= 1.0)) {
    std::ostringstream value;
    value << rate;
    return fail("rate", "rate " + value.str() + " must satisfy 0 < rate <= 1");
  }
  if (dim < 1 || dim > 3) return fail("dim", "dim " + std::to_string(dim) + " must be 1, 2 or 3");
  if (ego_turn && method != EstimatorMethod::kRobust) {
    return fail("ego_turn", "ego_turn (the robot's turns as angles) needs the robust method");
  }
  if (method == EstimatorMethod::kFused && mapper != MapperKind::kMethodDefault &&
      mapper != MapperKind::kNonmetricSmacof) {
    return fail("mapper", "mapper " + MapperKindName(mapper) +
                              ": the fused method maps its cues together with nonmetric-smacof");
  }
  if (threads < 1 || threads > 1024) {
    return fail("threads", "threads " + std::to_string(threads) + " must be 1..1024");
  }
  // the ring holds the samples a smoothed value averages (unused by the others)
  // 0 stands for a default, named as the number it stands for
  const auto value = [](int given, int resolved) {
    return given == 0 ? std::to_string(resolved) + " (the default)" : std::to_string(given);
  };
  if (smoothing < 0 || (similarity_sums() && ResolvedSmoothing(*this) > buffer_length())) {
    return fail("smoothing", "smoothing " + value(smoothing, ResolvedSmoothing(*this)) +
                                 " must be 1.." + std::to_string(buffer_length()) +
                                 " (the buffer's length; 0: the method's own)");
  }
  if (activity_window < 0 ||
      (similarity_sums() && ResolvedActivityWindow(*this) > buffer_length())) {
    return fail("activity_window", "activity window " +
                                       value(activity_window, ResolvedActivityWindow(*this)) +
                                       " must be 1.." + std::to_string(buffer_length()) +
                                       " (the buffer's length; 0: the default)");
  }
  if (neighbours < 0 || neighbours > 1 << 20) {
    return fail("neighbours", "neighbours " + std::to_string(neighbours) +
                                  " must be >= 1 (0: the default)");
  }
  if (nearest_pairs < kAutoNearestPairs || nearest_pairs > 1 << 20) {
    return fail("pairs", "nearest pairs " + std::to_string(nearest_pairs) +
                             " must be >= 1 (0: all pairs, -1: auto)");
  }
  // a buffer of more than 2^26 samples is surely a mistake (and near int's range)
  constexpr int64_t kMaxBuffer = int64_t{1} << 26;
  const bool robust = robust_lags();
  const int64_t window_factor = robust ? 3 : 1, lag_factor = robust ? 6 : 2;
  if (window_factor * window + lag_factor * static_cast<int64_t>(max_lag) > kMaxBuffer) {
    return fail(window > kMaxBuffer / (2 * window_factor) ? "window" : "max_lag",
                robust ? "3 * window + 6 * max_lag (the robust method's buffer) must be at most "
                         "67108864 samples"
                       : "window + 2 * max_lag must be at most 67108864 samples");
  }
  return std::nullopt;
}

std::optional<OptionError> EstimatorOptions::ProblemFor(int num_sensors) const {
  if (num_sensors < dim + 1) {
    return OptionError("num_sensors", std::to_string(num_sensors) +
                                          " sensors are too few for dim " + std::to_string(dim) +
                                          " (need at least " + std::to_string(dim + 1) + ")");
  }
  if (neighbours >= num_sensors) {
    return OptionError("neighbours", "neighbours " + std::to_string(neighbours) + " must be below " +
                                         "the " + std::to_string(num_sensors) + " sensors");
  }
  if (nearest_pairs >= num_sensors) {
    return OptionError("pairs", "nearest pairs " + std::to_string(nearest_pairs) +
                                    ": K must be 1 to " + std::to_string(num_sensors - 1) +
                                    " (below the " + std::to_string(num_sensors) + " sensors)");
  }
  return std::nullopt;
}

std::optional<std::string> EstimatorOptions::RecordingLengthProblem(int64_t num_samples) const {
  if (num_samples >= buffer_length()) return std::nullopt;
  if (robust_lags()) {
    return std::to_string(num_samples) + " samples, but the " + EstimatorMethodName(method) +
           " method's 3 x window " + std::to_string(window) + " + 6 x max-lag " +
           std::to_string(max_lag) + " needs at least " + std::to_string(buffer_length());
  }
  return std::to_string(num_samples) + " samples, but window " + std::to_string(window) +
         " + 2 x max-lag " + std::to_string(max_lag) + " needs at least " +
         std::to_string(buffer_length());
}

int AutocorrelationStep(const EstimatorOptions& options) { return std::max(1, options.max_lag / 45); }

int AutocorrelationLags(const EstimatorOptions& options) {
  return (options.buffer_length() - options.window) / AutocorrelationStep(options) + 1;
}

}  // namespace bodyschema
