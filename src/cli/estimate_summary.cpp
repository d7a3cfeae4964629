// The estimate's summary: what was read, the options, what the estimator
// found, the body parts, and the errors against a truth.
#include "cli/estimate_summary.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>
#include <ostream>
#include <stdexcept>

#include "bodyschema/body_parts.hpp"
#include "bodyschema/error.hpp"
#include "bodyschema/error_measures.hpp"
#include "bodyschema/format.hpp"
#include "cli/estimate_output.hpp"
#include "cli/estimator_flags.hpp"

namespace bodyschema::cli {
namespace {

// Below this mean share of the updates in which a pair was measured, most
// windows are flat: touch-like signals (measured: 0.96-1 on every built-in
// motion with either method, 0.09-0.11 on a sliding finger's taxels).
constexpr double kSparseMeasuredShare = 0.5;
// Above this share of the measured lags on the edge of [-T, T], the lag
// range is too short for the motion: the built-in motions at their presets
// give at most 0.081, khepera-rotate with a quarter of its T 0.16-0.19 and
// with a third 0.116-0.15 (docs/results.md, "Diagnostics").
constexpr double kEdgeShareWarning = 0.12;

// The pairs (i < j) never measured, row by row.
std::vector<std::pair<int, int>> UnknownPairs(const Dissimilarities& d) {
  std::vector<std::pair<int, int>> unknown;
  for (int i = 0; i < d.num_sensors; ++i) {
    for (int j = i + 1; j < d.num_sensors; ++j) {
      if (!d.is_known(i, j)) unknown.emplace_back(i, j);
    }
  }
  return unknown;
}

// The pairs a change restarted, and the sensor in most of them (the one that
// moved, when one did).
void PrintChangesFollowed(std::ostream& summary, const std::vector<std::string>& names,
                          const std::vector<int64_t>& restart_count, int nearest_pairs) {
  const size_t n = names.size();
  std::vector<int64_t> per_sensor(n, 0);
  int64_t pairs = 0, restarts = 0;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      const int64_t r = restart_count[i * n + j];
      if (r == 0) continue;
      ++pairs;
      restarts += r;
      ++per_sensor[i];
      ++per_sensor[j];
    }
  }
  summary << "changes followed: ";
  if (restarts == 0) {
    // the rule needs half of a sensor's 2 (n - 1) ordered pairs changed:
    // beyond the reach of a few dozen candidates (docs/method.md)
    summary << "none";
    if (nearest_pairs >= 1 && static_cast<size_t>(nearest_pairs) < n - 1) {
      summary << " (with candidate pairs a sensor that moved is caught only where most of its "
                 "pairs are candidates: docs/method.md, \"Following a changed body\")";
    }
    summary << "\n";
    return;
  }
  const size_t most = static_cast<size_t>(
      std::max_element(per_sensor.begin(), per_sensor.end()) - per_sensor.begin());
  summary << restarts << " restarts of " << pairs << " ordered pairs; the most on " << names[most]
          << "'s (" << per_sensor[most] << " of its " << 2 * (n - 1) << ")\n";
}
}  // namespace

// With a truth of several bodies: each body's sensors mapped on their own
// against their true positions (the bodies move relative to each other, so
// one frame for all is no truth).
void PrintErrorsPerBody(std::ostream& summary, const std::vector<std::string>& names,
                        const Matrix& truth, const std::vector<std::string>& bodies,
                        const Snapshot& snapshot, const EstimatorOptions& options) {
  const std::vector<int> body_of = NumberedLabels(bodies);
  std::vector<std::string> distinct;  // body k's name at k - 1
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (body_of[i] > static_cast<int>(distinct.size())) distinct.push_back(bodies[i]);
  }
  if (distinct.size() < 2) return;
  const MappingResult mapped =
      MapPartsSeparately(snapshot.dissimilarities, body_of, options.mapper, options.dim);
  summary << "procrustes error per body (each mapped alone):";
  for (size_t b = 0; b < distinct.size(); ++b) {
    std::vector<int> members;
    for (size_t i = 0; i < names.size(); ++i) {
      if (body_of[i] == static_cast<int>(b) + 1) members.push_back(static_cast<int>(i));
    }
    Matrix body_truth(static_cast<int>(members.size()), truth.cols);
    Matrix body_estimate(static_cast<int>(members.size()), options.dim);
    std::vector<int> unmeasured;
    for (size_t m = 0; m < members.size(); ++m) {
      for (int c = 0; c < truth.cols; ++c) {
        body_truth(static_cast<int>(m), c) = truth(members[m], c);
      }
      for (int c = 0; c < options.dim; ++c) {
        body_estimate(static_cast<int>(m), c) = mapped.positions(members[m], c);
      }
      if (std::count(mapped.unmeasured_sensors.begin(), mapped.unmeasured_sensors.end(), members[m])) {
        unmeasured.push_back(static_cast<int>(m));
      }
    }
    const SchemaErrors e = mapped.status == MappingStatus::kOk
                               ? EvaluateSchema(body_truth, body_estimate, unmeasured)
                               : SchemaErrors{};
    summary << (b ? "," : "") << ' ' << distinct[b] << ' '
            << (e.valid ? FormatNumber(e.procrustes, 6) : std::string("not defined")) << " ("
            << members.size() << " sensors)";
  }
  summary << "\n";
}

// The summary names this many sensors never measured; --diagnostics this many pairs.
constexpr size_t kListedUnmeasured = 20;
constexpr size_t kListedUnknownPairs = 1000;

void PrintSummary(std::ostream& summary, const RecordingReader& recording,
                  std::optional<double> sample_rate, const std::vector<std::string>& names,
                  const EstimatorOptions& options, const Snapshot& snapshot, const Matrix* truth) {
  const int n = static_cast<int>(names.size());
  summary << "recording: " << recording.name() << " (" << n << " sensors, "
          << recording.samples_read() << " samples)\n";
  if (recording.time_steps().nominal > 0.0) {
    summary << "sample period: " << FormatNumber(recording.time_steps().nominal)
            << " (the median step of the time column '" << recording.time_name() << "')\n";
  } else if (sample_rate) {
    summary << "sample period: " << FormatNumber(1.0 / *sample_rate) << " (1 / --sample-rate "
            << FormatNumber(*sample_rate) << ")\n";
  }
  summary << EstimatorOptionsLine(options, snapshot.neighbour_graph) << "\n";
  if (options.robust_lags() && snapshot.updates > 0) {
    summary << "time scale: window " << snapshot.window_used << ", max-lag " << snapshot.max_lag_used;
    if (snapshot.period > 0.0) {
      summary << " (the motion's period: " << FormatNumber(snapshot.period) << " samples)\n";
    } else {
      summary << " (no period found: the options' max-lag)\n";
    }
  }
  summary << "updates: " << snapshot.updates << "\n";
  const LagDiagnostics& lags = snapshot.lag_diagnostics;
  if (options.method != EstimatorMethod::kSimilarity && lags.updates > 0) {
    summary << "lags: measured in " << FormatNumber(100.0 * lags.measured_share(), 3)
            << "% of the pair updates; of those " << FormatNumber(100.0 * lags.on_edge_share(), 3)
            << "% on the edge of the lag range, " << FormatNumber(100.0 * lags.weak_share(), 3)
            << "% weak";
    if (lags.updates != snapshot.updates) {
      summary << " (the " << lags.updates << " updates of this run)";
    }
    summary << "\n";
  }
  if (!snapshot.event_like_sensors.empty()) {
    summary << "event-like sensors: " << snapshot.event_like_sensors.size() << " of " << n
            << " (at rest until touched: their activity is the similarity cue)\n";
  }
  // the first kListedUnmeasured: thousands of untouched taxels are no summary
  const std::vector<int>& unmeasured = snapshot.unmeasured_sensors;
  summary << "sensors never measured: ";
  if (unmeasured.empty()) summary << "none";
  for (size_t k = 0; k < unmeasured.size() && k < kListedUnmeasured; ++k) {
    summary << (k ? ", " : "") << names[unmeasured[k]];
  }
  if (unmeasured.size() > kListedUnmeasured) {
    summary << ", and " << unmeasured.size() - kListedUnmeasured
            << " more (--diagnostics lists them all)";
  }
  summary << "\n";
  if (!snapshot.restart_count.empty()) {
    PrintChangesFollowed(summary, names, snapshot.restart_count, options.nearest_pairs);
  }
  if (!truth) return;
  PrintErrors(summary, EvaluateSchema(*truth, snapshot.positions, snapshot.unmeasured_sensors),
              names);
}

void WarnAboutUnmeasured(const std::vector<std::string>& names,
                         const std::vector<int>& unmeasured) {
  // one line for all beyond a few: a skin of hundreds of taxels, most never
  // touched, would scroll away
  constexpr size_t kNamedUnmeasured = 5;
  if (unmeasured.size() <= kNamedUnmeasured) {
    for (int s : unmeasured) {
      std::cerr << "warning: sensor '" << names[s]
                << "' never got a measurement (its signal is flat); it is placed at the "
                   "centroid and left out of the errors\n";
    }
    return;
  }
  std::cerr << "warning: " << unmeasured.size()
            << " sensors never got a measurement (their signals are flat): ";
  for (size_t k = 0; k < kNamedUnmeasured; ++k) std::cerr << names[unmeasured[k]] << ", ";
  std::cerr << "and " << unmeasured.size() - kNamedUnmeasured << " more ("
            << (unmeasured.size() > kListedUnmeasured ? "--diagnostics" : "the summary")
            << " lists them); they are placed at the centroid and left out of the errors\n";
}

namespace {

// The motion's period against the paper's fixed lag range: lags reach about
// 0.43 x the period (docs/method.md, "The robust method"); beyond 1.5x the
// range they are cut off, below 1 / 1.5 of it the search can take a peak a
// period away.
constexpr double kLagRangeMismatch = 1.5;

std::optional<std::string> MotionScaleWarning(const MotionTimeScale& motion, int max_lag) {
  const int needed = motion.lag_range();
  if (needed == 0 ||
      (needed <= kLagRangeMismatch * max_lag && kLagRangeMismatch * needed >= max_lag)) {
    return std::nullopt;
  }
  const bool longer = needed > max_lag;
  return "the motion repeats every " + FormatNumber(motion.period(), 3) +
         " samples (the signals' autocorrelation), so its lags reach about " +
         std::to_string(needed) + (longer ? ", beyond" : ", well inside") +
         " the lag range (max-lag " + std::to_string(max_lag) + ")" +
         (longer ? ": far pairs' lags are cut off" : ": the search can take a peak a period away") +
         " and the map cannot be trusted; --method robust finds the time scale itself, or give "
         "--max-lag " +
         std::to_string(needed) + " (and a --window to suit)";
}

}  // namespace

std::vector<std::string> TrustWarnings(const Snapshot& snapshot, const EstimatorOptions& options,
                                       const MotionTimeScale* motion) {
  std::vector<std::string> warnings;
  if (options.method == EstimatorMethod::kSimilarity || snapshot.updates == 0) return warnings;
  // the lag methods measure a pair only in updates where neither window is
  // flat; signals that are flat most of the time want the similarity map,
  // which the fused method carries where its lags are unknown
  const bool sparse_is_expected = options.method == EstimatorMethod::kFused;
  const size_t n = snapshot.num_sensors;
  double share = 0.0;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      share += static_cast<double>(snapshot.valid_count[i * n + j] + snapshot.valid_count[j * n + i]) /
               (2.0 * static_cast<double>(snapshot.updates));
    }
  }
  share /= static_cast<double>(n * (n - 1) / 2);
  if (share < kSparseMeasuredShare && !sparse_is_expected) {
    warnings.push_back("a pair was measured in " + FormatNumber(100.0 * share, 2) +
                       "% of the updates on average (in the others one of its windows was flat, "
                       "as a tactile skin's taxels are between touches); --method similarity "
                       "or fused suits signals that are flat most of the time");
  }
  // a lag on the edge of [-T, T] is at least T: its size is unknown
  const LagDiagnostics& lags = snapshot.lag_diagnostics;
  if (lags.measured > 0 && lags.on_edge_share() > kEdgeShareWarning) {
    std::string remedy =
        options.method == EstimatorMethod::kPaper
            ? "give a larger --max-lag (and --window), or --method robust, which finds the "
              "motion's time scale itself"
            : "give a larger --max-lag";
    warnings.push_back(FormatNumber(100.0 * lags.on_edge_share(), 2) +
                       "% of the measured lags sat on the edge of the lag range (max-lag " +
                       std::to_string(snapshot.max_lag_used) +
                       "): the lag range is short for this motion, so many pairs' lags are longer "
                       "than it and the map cannot be trusted; " +
                       remedy);
  }
  if (motion) {
    if (auto warning = MotionScaleWarning(*motion, options.max_lag)) warnings.push_back(*warning);
  }
  return warnings;
}

void PrintVerboseDiagnostics(std::ostream& summary, const std::vector<std::string>& names,
                             const Snapshot& snapshot, double map_stress) {
  constexpr size_t kPairsShown = 20, kSensorsShown = 10;
  const int n = snapshot.num_sensors;
  summary << "time scale used: window " << snapshot.window_used << ", max-lag "
          << snapshot.max_lag_used << "\n";
  summary << "map stress (Kruskal's stress-1): " << FormatNumber(map_stress, 3) << "\n";
  const std::vector<std::pair<int, int>> unknown = UnknownPairs(snapshot.dissimilarities);
  summary << "unknown pairs: " << unknown.size();
  for (size_t k = 0; k < std::min(unknown.size(), kPairsShown); ++k) {
    summary << (k ? ", " : " (") << names[unknown[k].first] << "-" << names[unknown[k].second];
  }
  if (unknown.size() > kPairsShown) summary << ", ...";
  summary << (unknown.empty() ? "\n" : ")\n");
  // (the similarity method counts no measured lags)
  if (snapshot.updates == 0 || snapshot.valid_count.empty()) return;
  // each sensor's share of its pair updates that were measured, over the state's updates
  std::vector<std::pair<double, int>> shares;
  for (int i = 0; i < n; ++i) {
    double measured = 0.0;
    for (int j = 0; j < n; ++j) {
      if (j != i) measured += static_cast<double>(snapshot.valid_count[static_cast<size_t>(i) * n + j]);
    }
    shares.emplace_back(measured / (static_cast<double>(n - 1) * snapshot.updates), i);
  }
  std::stable_sort(shares.begin(), shares.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  summary << "least measured sensors:";
  for (size_t k = 0; k < std::min(shares.size(), kSensorsShown); ++k) {
    summary << (k ? ", " : " ") << names[shares[k].second] << " "
            << FormatNumber(100.0 * shares[k].first, 3) << "%";
  }
  summary << "\n";
}

void WriteDiagnostics(std::ostream& out, const std::string& recording,
                      const std::vector<std::string>& names, const EstimatorOptions& options,
                      const Snapshot& snapshot, double map_stress,
                      const std::vector<std::string>& warnings) {
  const LagDiagnostics& lags = snapshot.lag_diagnostics;
  auto names_of = [&](const std::vector<int>& sensors) {
    std::string list;
    for (size_t k = 0; k < sensors.size(); ++k) {
      list += (k ? ", " : "") + JsonString(names[sensors[k]]);
    }
    return "[" + list + "]";
  };
  out << "{\n  \"recording\": " << JsonString(recording) << ",\n  \"sensors\": " << names.size()
      << ",\n  \"samples_seen\": " << snapshot.samples_seen << ",\n  \"updates\": "
      << snapshot.updates << ",\n  \"method\": " << JsonString(EstimatorMethodName(options.method))
      << ",\n  \"mapper\": " << JsonString(MapperKindName(options.mapper)) << ",\n  \"pairs\": "
      << JsonString(PairsName(options.nearest_pairs))
      << ",\n  \"time_scale\": {\"window\": " << snapshot.window_used
      << ", \"max_lag\": " << snapshot.max_lag_used << ", \"period\": "
      << FormatNumber(snapshot.period) << "},\n  \"lags\": {\"updates\": " << lags.updates
      << ", \"pair_updates\": " << lags.pair_updates << ", \"measured\": " << lags.measured
      << ", \"on_edge\": " << lags.on_edge << ", \"weak\": " << lags.weak
      << ", \"measured_share\": " << FormatNumber(lags.measured_share())
      << ", \"on_edge_share\": " << FormatNumber(lags.on_edge_share())
      << ", \"weak_share\": " << FormatNumber(lags.weak_share()) << "},\n  \"map_stress\": "
      << FormatNumber(map_stress) << ",\n  \"status\": "
      << JsonString(MappingStatusName(snapshot.status)) << ",\n  \"message\": "
      << JsonString(snapshot.message) << ",\n  \"unmeasured_sensors\": "
      << names_of(snapshot.unmeasured_sensors);
  // the first kListedUnknownPairs: with candidate pairs most are never searched
  const std::vector<std::pair<int, int>> unknown = UnknownPairs(snapshot.dissimilarities);
  out << ",\n  \"unknown_pair_count\": " << unknown.size() << ",\n  \"unknown_pairs\": [";
  for (size_t k = 0; k < unknown.size() && k < kListedUnknownPairs; ++k) {
    out << (k ? ", " : "") << names_of({unknown[k].first, unknown[k].second});
  }
  out << "],\n  \"warnings\": [";
  for (size_t k = 0; k < warnings.size(); ++k) {
    out << (k ? ",\n    " : "\n    ") << JsonString(warnings[k]);
  }
  out << (warnings.empty() ? "]\n}\n" : "\n  ]\n}\n");
}

bool WarnAboutTimeLikeNames(const RecordingReader& recording) {
  if (recording.has_time()) return false;
  bool warned = false;
  for (const std::string& name : recording.sensor_names()) {
    std::string lower = name;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.find("time") == std::string::npos && lower.find("stamp") == std::string::npos &&
        lower != "ts") {
      continue;
    }
    std::cerr << "warning: " << recording.name() << ": column '" << name
              << "' is named like a time but is read as a sensor: if it is the time, give "
                 "--time-column " << name << "\n";
    warned = true;
  }
  return warned;
}

void WarnAboutTime(const RecordingReader& recording, int ego_column, bool warned_by_name) {
  if (!recording.has_time()) {
    if (warned_by_name) return;
    for (int s : recording.IncreasingSensors()) {
      if (s == ego_column) continue;
      const std::string& name = recording.sensor_names()[s];
      std::cerr << "warning: " << recording.name() << ": column '" << name
                << "' only increases, as a time does; it is read as a sensor: if it is the "
                   "time, give --time-column " << name << "\n";
    }
    return;
  }
  const TimeSteps& steps = recording.time_steps();
  if (steps.irregular == 0) return;
  std::cerr << "warning: " << recording.name() << ": the time column's step is "
            << FormatNumber(steps.nominal) << " but is far from it at " << steps.irregular
            << (steps.irregular == 1 ? " row" : " rows") << " (";
  for (size_t k = 0; k < steps.lines.size(); ++k) {
    std::cerr << (k ? ", " : "") << "line " << steps.lines[k] << ": "
              << FormatNumber(steps.steps[k]);
  }
  std::cerr << (steps.irregular > static_cast<int64_t>(steps.lines.size()) ? ", ..." : "")
            << "): rows may be missing, and the estimator takes the rows as equally spaced\n";
}

void ThrowIfMappingFailed(const Snapshot& snapshot) {
  if (snapshot.status == MappingStatus::kFailed) {
    throw std::runtime_error("after " + std::to_string(snapshot.samples_seen) +
                             " samples: " + snapshot.message);
  }
}

// An update ran but no pair was measured (often enough): nothing to map.
void ThrowIfNothingMeasured(const Snapshot& snapshot, EstimatorMethod method,
                            const std::string& name) {
  if (snapshot.status == MappingStatus::kNotEnoughData && snapshot.updates > 0) {
    // the robust method drops the pairs measured in under a fifth of the
    // updates (docs/method.md): say so, not that the signals are flat
    const bool some_measured = std::any_of(snapshot.valid_count.begin(), snapshot.valid_count.end(),
                                           [](int64_t count) { return count > 0; });
    if (method == EstimatorMethod::kRobust && some_measured) {
      throw InputError(name, 0, 0,
                       "no pair of sensors was measured in a fifth of the updates, the robust "
                       "method's least (in the others a window was flat, as a tactile skin's "
                       "taxels are between touches): no positions; --method similarity or "
                       "fused suits signals that are flat most of the time");
    }
    throw InputError(name, 0, 0,
                     "no pair of sensors was ever measured (every signal is flat, or all but "
                     "one): no positions");
  }
}

}  // namespace bodyschema::cli
