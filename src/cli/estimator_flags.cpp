// The estimator's flags: resolved into options, checked against a resumed
// state's. For `estimate` (series and arrivals alike).
#include "cli/estimator_flags.hpp"

#include <algorithm>
#include <sstream>
#include <thread>

#include "bodyschema/error.hpp"
#include "bodyschema/format.hpp"
#include "cli/choices.hpp"
#include "cli/commands.hpp"
#include "cli/whole_integer.hpp"

namespace bodyschema::cli {

std::string FlagForField(const std::string& field) {
  if (field == "num_sensors") return "the recording";
  if (field == "rate") return "--learning-rate";
  std::string flag = "--" + field;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

std::string PairsName(int nearest_pairs) {
  return nearest_pairs >= 1 ? "nearest " + std::to_string(nearest_pairs) : std::string("all");
}

std::optional<int> ParsePairsFlag(const std::vector<std::string>& pairs) {
  if (pairs.empty()) return std::nullopt;
  std::string shown;
  for (const std::string& p : pairs) shown += (shown.empty() ? "" : " ") + p;
  if (pairs.size() == 1 && pairs[0] == "all") return 0;
  if (pairs.size() == 1 && pairs[0] == "auto") return kAutoNearestPairs;
  const std::optional<int> k =
      pairs.size() == 2 && pairs[0] == "nearest" ? WholeInteger<int>(pairs[1]) : std::nullopt;
  if (pairs.size() == 2 && pairs[0] == "nearest" && (!k || *k < 1)) {
    throw UsageError("option --pairs " + shown + ": K must be a whole number >= 1");
  }
  if (!k) throw UsageError("option --pairs " + shown + ": must be all, auto or nearest K");
  return *k;
}

EstimatorOptions ResolveEstimatorOptions(const EstimatorFlags& flags) {
  EstimatorChoices choices;
  choices.preset = ParseChoice(kEstimatorPresetNames, "--preset", flags.preset)
                       .value_or(EstimatorPreset::kKhepera);
  choices.window = flags.window;
  choices.max_lag = flags.max_lag;
  choices.stride = flags.stride;
  choices.rate = flags.rate;
  choices.dim = flags.dim;
  choices.threads = flags.threads ? *flags.threads
                                  : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  choices.backend = ParseChoice(kLagSearchBackendNames, "--backend", flags.backend);
  choices.method = ParseChoice(kEstimatorMethodNames, "--method", flags.method);
  if (!flags.follow_changes.empty() && flags.follow_changes != "on" &&
      flags.follow_changes != "off") {
    throw UsageError("option --follow-changes " + flags.follow_changes + ": must be on or off");
  }
  choices.mapper = ParseChoice(kMapperKindNames, "--mapper", flags.mapper);
  choices.smoothing = flags.smoothing;
  choices.neighbours = flags.neighbours;
  choices.nearest_pairs = ParsePairsFlag(flags.pairs);
  try {
    EstimatorOptions options = bodyschema::ResolveEstimatorOptions(choices);
    // set here, not among the choices: CheckFollowChanges checks it against
    // the method, which for --resume is the state's
    if (!flags.follow_changes.empty()) options.follow_changes = flags.follow_changes == "on";
    return options;
  } catch (const OptionError& error) {
    throw UsageError("option " + FlagForField(error.field()) + ": " + error.what());
  }
}

void CheckFollowChanges(const EstimatorFlags& flags, const EstimatorOptions& options) {
  if (!flags.follow_changes.empty() && !options.robust_lags()) {
    throw UsageError("option --follow-changes " + flags.follow_changes +
                     ": needs --method robust or fused (the paper's method never adapts)");
  }
}

EstimatorOptions CheckResumedOptions(const EstimatorFlags& flags, const EstimatorOptions& saved,
                                     int saved_sensors, const std::string& file) {
  EstimatorOptions given = ResolveEstimatorOptions(flags);
  // auto pairs, and the mapper that depends on them, resolve by the sensors:
  // compared as the state resolved them
  given.nearest_pairs = ResolvedNearestPairs(given, saved_sensors);
  given.mapper = ResolvedMapper(given);
  auto check = [&](bool asked, const std::string& flag, const std::string& value,
                   const std::string& saved_value) {
    if (asked && value != saved_value) {
      throw UsageError("option " + flag + " " + value + ": the state in " + file + " has " +
                       saved_value);
    }
  };
  const bool preset = !flags.preset.empty();
  check(preset || flags.window.has_value(), "--window", std::to_string(given.window),
        std::to_string(saved.window));
  check(preset || flags.max_lag.has_value(), "--max-lag", std::to_string(given.max_lag),
        std::to_string(saved.max_lag));
  check(preset || flags.stride.has_value(), "--stride", std::to_string(given.stride),
        std::to_string(saved.stride));
  check(preset || flags.rate.has_value(), "--learning-rate", FormatNumber(given.rate, 17),
        FormatNumber(saved.rate, 17));
  check(preset || flags.dim.has_value(), "--dim", std::to_string(given.dim),
        std::to_string(saved.dim));
  check(!flags.backend.empty(), "--backend", LagSearchBackendName(given.backend),
        LagSearchBackendName(saved.backend));
  check(!flags.method.empty(), "--method", EstimatorMethodName(given.method),
        EstimatorMethodName(saved.method));
  check(!flags.mapper.empty(), "--mapper", MapperKindName(given.mapper),
        MapperKindName(saved.mapper));
  CheckFollowChanges(flags, saved);
  check(!flags.follow_changes.empty(), "--follow-changes", given.follow_changes ? "on" : "off",
        saved.follow_changes ? "on" : "off");
  check(flags.smoothing.has_value(), "--smoothing", std::to_string(given.smoothing),
        std::to_string(saved.smoothing));
  check(flags.neighbours.has_value(), "--neighbours", std::to_string(given.neighbours),
        std::to_string(saved.neighbours));
  check(!flags.pairs.empty(), "--pairs", PairsName(given.nearest_pairs),
        PairsName(saved.nearest_pairs));
  EstimatorOptions resumed = saved;
  resumed.threads = given.threads;  // a speed, not part of the state
  return resumed;
}

std::string EstimatorOptionsLine(const EstimatorOptions& options,
                                 const std::optional<NeighbourGraph>& graph) {
  std::ostringstream line;
  line << "options: window " << options.window << ", max-lag " << options.max_lag << ", stride "
       << options.stride << ", rate " << FormatNumber(options.rate) << ", dim " << options.dim;
  if (options.method != EstimatorMethod::kPaper) {
    line << ", method " << EstimatorMethodName(options.method) << ", mapper "
         << MapperKindName(options.mapper);
  }
  if (options.nearest_pairs >= 1) {
    line << ", pairs " << PairsName(options.nearest_pairs);
    if (options.method == EstimatorMethod::kPaper) {
      line << ", mapper " << MapperKindName(options.mapper);
    }
  }
  if (options.similarity_sums()) {
    line << ", smoothing " << options.smoothing;
    if (options.activity_window > 0 && options.activity_window != options.smoothing)
      line << " (activity " << options.activity_window << ")";
  }
  if (graph) {
    line << ", neighbours " << graph->neighbours << (graph->mutual ? " mutual" : "");
  }
  if (options.ego_turn) line << ", lags as the robot's turns";
  if (options.robust_lags() && !options.follow_changes) {
    line << ", not following changes";
  }
  return line.str();
}

TdoaEstimator ResumeEstimator(const SavedState& saved, const std::vector<std::string>& names,
                              const std::string& file) {
  if (saved.sensor_names != names) {
    auto list = [](const std::vector<std::string>& v) {
      std::string text;
      for (size_t k = 0; k < v.size() && k < 8; ++k) text += (k ? ", " : "") + v[k];
      return text + (v.size() > 8 ? ", ..." : "");
    };
    throw InputError(file, 0, 0,
                     "the state is of " + std::to_string(saved.sensor_names.size()) +
                         " sensors (" + list(saved.sensor_names) + ") but the recording has " +
                         std::to_string(names.size()) + " (" + list(names) + ")");
  }
  try {
    return TdoaEstimator(saved.state);
  } catch (const std::invalid_argument& e) {  // OptionError too
    throw InputError(file, 0, 0, e.what());
  }
}

}  // namespace bodyschema::cli
