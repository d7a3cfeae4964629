// What both estimate paths (recordings and arrival times) share: the known
// distance, the output format and its units, the positions file.
#ifndef BODYSCHEMA_SRC_CLI_ESTIMATE_OUTPUT_HPP_
#define BODYSCHEMA_SRC_CLI_ESTIMATE_OUTPUT_HPP_

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/matrix.hpp"
#include "bodyschema/output_file.hpp"
#include "bodyschema/positions_formats.hpp"
#include "cli/commands.hpp"
#include "report/estimate_report.hpp"

namespace bodyschema::cli {

// The checks of options both paths share (--history-every, --plot's
// extension, --max-memory), before any work. Throws UsageError.
void CheckSharedEstimateFlags(const EstimateOutputArgs& outputs, std::optional<double> max_memory);

// --truth in the input's sensor order and `dim` dimensions; 0 x 0 without
// --truth. With `bodies`, its `body` column in the same order (empty without
// one). Throws InputError naming the truth file.
Matrix ReadTruth(const std::string& truth, const std::vector<std::string>& names, int dim,
                 std::vector<std::string>* bodies = nullptr);

// Throws InputError naming `input` when an estimator of `sensors` sensors
// would need `bytes`, more than --max-memory (GB) or, without it, more than
// this machine's memory or the address-space limit (ulimit -v).
// CheckSharedEstimateFlags has checked --max-memory itself.
void CheckMemoryNeed(double bytes, int sensors, const std::string& input,
                     std::optional<double> max_memory);

// The summary's error lines for an estimate of the sensors `names`; a note
// when e_r is more than 3x the Procrustes error (its frame sensor near the
// centroid, or badly placed).
void PrintErrors(std::ostream& summary, const SchemaErrors& errors,
                 const std::vector<std::string>& names);

// "A,B,D" of --known-distance: two sensors of the input and their distance.
struct KnownDistance {
  int a = -1, b = -1;
  double distance = 0.0;
};

// Throws UsageError naming the option ("no sensor 'x' in the `input`").
KnownDistance ParseKnownDistance(const std::string& text, const std::vector<std::string>& names,
                                 const std::string& input);

// Scales `positions` so that the known pair is the known distance apart and
// returns the factor. InputError (naming `input`) when a sensor of the pair
// was never measured or the two coincide.
double ApplyKnownDistance(const KnownDistance& known, const std::string& text,
                          const std::vector<std::string>& names, const std::vector<int>& unmeasured,
                          const std::string& input, Matrix* positions);
// The summary's line "scale: S per UNIT (A and B are D apart)".
void PrintScale(std::ostream& summary, const KnownDistance& known,
                const std::vector<std::string>& names, double scale, const std::string& unit);

// The -o format: --output-format, else -o's extension, else CSV. `units` is
// what the positions will be in; a metric format (URDF, ODAS) of non-metric
// units is a UsageError saying how to give a scale (for `arrivals`, the
// far-field model too). Checked before the work.
PositionsFormat ResolveOutputFormat(const EstimateOutputArgs& outputs, const PositionsUnits& units,
                                    bool arrivals);

// A history CSV's header: `first_columns` (e.g. "step,update"), the two
// error columns when `with_errors`, then <name>_x[,<name>_y[,<name>_z]] per sensor.
void WriteHistoryHeader(std::ostream& out, const std::string& first_columns, bool with_errors,
                        const std::vector<std::string>& names, int dim);
// The rest of a history row after its first columns: the errors (when
// `errors` is given; empty cells when not defined) and every coordinate.
void WriteHistoryCells(std::ostream& out, const SchemaErrors* errors, const Matrix& positions);

// The outputs of an estimate, opened before the work (so that a bad path fails
// first) and committed all or none at its end: the positions, the history,
// the state, the plot, the parts and the report. Null where not asked for.
struct EstimateOutputs {
  OutputSet set;
  OutputFile* positions = nullptr;  // -o ("-": standard output, written in place)
  OutputFile* history = nullptr;
  OutputFile* state = nullptr;      // --save-state
  OutputFile* plot = nullptr;
  OutputFile* parts = nullptr;
  OutputFile* diagnostics = nullptr;
  OutputFile* sources = nullptr;  // --sources
  OutputFolder* report = nullptr;
};
// Throws InputError for a path that cannot be written, or a report folder
// that holds files bodyschema did not write.
EstimateOutputs OpenEstimateOutputs(const EstimateOutputArgs& paths);

// The -o format's check of the names (PositionsNamesProblem) before the
// work; throws UsageError naming --parent-frame or the input.
void CheckOutputNames(const EstimateOutputArgs& paths, PositionsFormat format,
                      const std::vector<std::string>& names, const std::string& input);

// --plot and --report of `data`, into their staged outputs.
void WriteEstimatePictures(const report::EstimateReportData& data, EstimateOutputs& outputs);

// The positions to -o in `format` (nothing without -o: the summary shows
// them), `frame` the sentence of --frame ("": the estimate's own). With
// `parts` (one label per sensor), CSV gets a last column `part`.
void WriteEstimatePositions(const std::string& parent_frame, PositionsFormat format,
                            const std::vector<std::string>& names, const Matrix& positions,
                            const PositionsUnits& units, const std::string& frame,
                            EstimateOutputs& outputs, const std::vector<std::string>& parts = {});

// Commits every output (all or none), then says in the summary what was
// written, with `resumed` (a line or "") after the pictures; without -o the
// positions close the summary. Returns 0.
int CommitEstimateOutputs(const EstimateOutputArgs& paths, EstimateOutputs& outputs,
                          std::ostream& summary, const std::string& resumed,
                          const std::vector<std::string>& names, const Matrix& positions,
                          const std::vector<std::string>& parts = {});

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_ESTIMATE_OUTPUT_HPP_
