// The estimate's summary lines and its warnings about the recording (estimate_summary.cpp).
#ifndef BODYSCHEMA_SRC_CLI_ESTIMATE_SUMMARY_HPP_
#define BODYSCHEMA_SRC_CLI_ESTIMATE_SUMMARY_HPP_

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "bodyschema/body_parts.hpp"
#include "bodyschema/estimator.hpp"
#include "bodyschema/io.hpp"
#include "bodyschema/matrix.hpp"
#include "bodyschema/motion_time_scale.hpp"

namespace bodyschema::cli {

// "body parts: 2 (...)" and a line per part; against the truth's bodies, the
// adjusted Rand index.
void PrintParts(std::ostream& summary, const std::vector<std::string>& names,
                const BodyParts& parts, bool fixed, const std::vector<std::string>& truth_bodies);
// With a truth of several bodies: each body mapped alone, and its errors.
void PrintErrorsPerBody(std::ostream& summary, const std::vector<std::string>& names,
                        const Matrix& truth, const std::vector<std::string>& bodies,
                        const Snapshot& snapshot, const EstimatorOptions& options);
// The recording and its sample period (the time column's, or 1 /
// --sample-rate), the options, the updates, the time scale, the sensors
// never measured, the changes followed, and with a truth both errors.
void PrintSummary(std::ostream& summary, const RecordingReader& recording,
                  std::optional<double> sample_rate, const std::vector<std::string>& names,
                  const EstimatorOptions& options, const Snapshot& snapshot, const Matrix* truth);

// A warning on stderr for each column named like a time ("timestamp",
// "Time (s)", "ts") that is read as a sensor: said before the work, as a
// truth without it may fail first. Returns whether it warned.
bool WarnAboutTimeLikeNames(const RecordingReader& recording);
// After the work, what the time column (or its absence) suggests went wrong:
// a sensor that only increases (a time by another name; none when
// `warned_by_name`, nor the turn rate's `ego_column`), or steps far from the
// usual one (dropped rows: the estimator takes rows as equally spaced).
void WarnAboutTime(const RecordingReader& recording, int ego_column, bool warned_by_name);
// Why the estimate may not be trusted, each a sentence with its remedy
// (none for the similarity method): the lag methods' pairs measured in under
// half of the updates (windows flat most of the time: touch-like signals,
// for the similarity method), most measured lags on the edge of the lag
// range, or (`motion`, the paper's method's) a motion whose period asks for
// a lag range unlike the options' (a motion slower or faster than they expect).
std::vector<std::string> TrustWarnings(const Snapshot& snapshot, const EstimatorOptions& options,
                                       const MotionTimeScale* motion);
// On stderr: each sensor that never got a measurement, one line each up to
// five, else one line naming the first five and the count.
void WarnAboutUnmeasured(const std::vector<std::string>& names, const std::vector<int>& unmeasured);
// --verbose: the summary's more lines: the time scale (every lag method),
// the map's stress, the unknown pairs (the first 20), and the sensors
// measured in the fewest updates (the 10 lowest shares).
void PrintVerboseDiagnostics(std::ostream& summary, const std::vector<std::string>& names,
                             const Snapshot& snapshot, double map_stress);

// --diagnostics: what the estimator did, as JSON for tools (docs/cli.md,
// "Diagnostics"): the time scale, the lag diagnostics, the mapping's status,
// the sensors never measured, the unknown pairs, the map's stress (MapStress
// of the positions before any scaling) and `warnings`.
void WriteDiagnostics(std::ostream& out, const std::string& recording,
                      const std::vector<std::string>& names, const EstimatorOptions& options,
                      const Snapshot& snapshot, double map_stress,
                      const std::vector<std::string>& warnings);

// A mapping that failed: a runtime_error with the estimator's message.
void ThrowIfMappingFailed(const Snapshot& snapshot);
// An update ran but no pair was measured (often enough, for the robust
// method): an InputError naming `name` that says which.
void ThrowIfNothingMeasured(const Snapshot& snapshot, EstimatorMethod method,
                            const std::string& name);

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_ESTIMATE_SUMMARY_HPP_
