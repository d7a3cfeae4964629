// What both estimate paths (recordings and arrival times) share: the known
// distance, the output format and its units, the positions file.
#ifndef BODYSCHEMA_SRC_CLI_ESTIMATE_OUTPUT_HPP_
#define BODYSCHEMA_SRC_CLI_ESTIMATE_OUTPUT_HPP_

#include <iosfwd>
#include <string>
#include <vector>

#include "bodyschema/matrix.hpp"
#include "bodyschema/positions_formats.hpp"
#include "cli/commands.hpp"

namespace bodyschema::cli {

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

// The -o format: --output-format, else -o's extension, else CSV. `units` is
// what the positions will be in; a metric format (URDF, ODAS) of non-metric
// units is a UsageError saying how to give a scale. Checked before the work.
PositionsFormat ResolveOutputFormat(const EstimateArgs& args, const PositionsUnits& units);

// Writes the positions in `format`.
void WriteEstimatePositions(std::ostream& out, PositionsFormat format, const EstimateArgs& args,
                            const std::vector<std::string>& names, const Matrix& positions,
                            const PositionsUnits& units);

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_ESTIMATE_OUTPUT_HPP_
