#include "cli/outputs.hpp"

#include "bodyschema/output_file.hpp"
#include "cli/commands.hpp"

namespace bodyschema::cli {

void CheckOutputs(const std::vector<std::pair<std::string, std::string>>& outputs,
                  const std::vector<std::pair<std::string, std::string>>& inputs) {
  for (size_t a = 0; a < outputs.size(); ++a) {
    const auto& [flag, path] = outputs[a];
    if (path.empty()) continue;
    for (const auto& [what, input] : inputs) {
      if (!input.empty() && OutputIsInput(path, input)) {
        throw UsageError("option " + flag + " " + path + ": is " + what);
      }
    }
    for (size_t b = 0; b < a; ++b) {
      if (!outputs[b].second.empty() && SameOutput(path, outputs[b].second)) {
        throw UsageError("option " + flag + " " + path + ": is also the " + outputs[b].first +
                         " output");
      }
    }
  }
}

}  // namespace bodyschema::cli
