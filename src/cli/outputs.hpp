// Checks on a command's output paths before anything is computed.
#ifndef BODYSCHEMA_SRC_CLI_OUTPUTS_HPP_
#define BODYSCHEMA_SRC_CLI_OUTPUTS_HPP_

#include <string>
#include <utility>
#include <vector>

namespace bodyschema::cli {

// (flag, path) pairs; empty paths are ignored. Throws UsageError when an
// output would overwrite an input ("option -o rec.csv: is the input
// recording") or another output ("option --history h.csv: is also the -o
// output"); inputs are (description, path).
void CheckOutputs(const std::vector<std::pair<std::string, std::string>>& outputs,
                  const std::vector<std::pair<std::string, std::string>>& inputs);

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_OUTPUTS_HPP_
