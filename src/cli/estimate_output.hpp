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
// extension), before any work. Throws UsageError.
void CheckSharedEstimateFlags(const EstimateArgs& args);

// --truth in the input's sensor order and `dim` dimensions; 0 x 0 without
// --truth. With `bodies`, its `body` column in the same order (empty without
// one). Throws InputError naming the truth file.
Matrix ReadTruth(const EstimateArgs& args, const std::vector<std::string>& names, int dim,
                 std::vector<std::string>* bodies = nullptr);

// The summary's error lines for an estimate of `sensors` sensors.
void PrintErrors(std::ostream& summary, const SchemaErrors& errors, int sensors);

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
// units is a UsageError saying how to give a scale. Checked before the work.
PositionsFormat ResolveOutputFormat(const EstimateArgs& args, const PositionsUnits& units);

// A history CSV's header: `first_columns` (e.g. "step,update"), the two
// error columns when `with_errors`, then <name>_x[,<name>_y[,<name>_z]] per sensor.
void WriteHistoryHeader(std::ostream& out, const std::string& first_columns, bool with_errors,
                        const std::vector<std::string>& names, int dim);
// The rest of a history row after its first columns: the errors (when
// `errors` is given; empty cells when not defined) and every coordinate.
void WriteHistoryCells(std::ostream& out, const SchemaErrors* errors, const Matrix& positions);

// --plot and --report of `data`, each announced in the summary.
void WriteEstimatePictures(const EstimateArgs& args, const report::EstimateReportData& data,
                           std::optional<OutputFolder>& report_folder, std::ostream& summary);

// The end of an estimate: the positions to -o in `format` (or into the
// summary without -o), the history committed with them. Returns 0.
// With `parts` (one label per sensor), CSV gets a last column `part`.
int WriteEstimateResult(const EstimateArgs& args, std::ostream& summary, PositionsFormat format,
                        const std::vector<std::string>& names, const Matrix& positions,
                        const PositionsUnits& units, std::optional<OutputFile>& history,
                        const std::vector<std::string>& parts = {});

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_ESTIMATE_OUTPUT_HPP_
