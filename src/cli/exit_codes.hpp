// How a command ends: its errors as one line on stderr and an exit code, and
// the command line as the reports quote it.
#ifndef BODYSCHEMA_SRC_CLI_EXIT_CODES_HPP_
#define BODYSCHEMA_SRC_CLI_EXIT_CODES_HPP_

#include <functional>
#include <string>

namespace bodyschema::cli {

// The command line as typed, for the reports: "bodyschema estimate rec.csv ...".
std::string QuotedCommandLine(int argc, char** argv);

// Runs `command`, its errors as one line: 2 for a bad option (UsageError), 1
// for bad input or a failure; then the summary and any output on standard
// output: a full or closed stdout is an error.
int RunReportingErrors(const std::function<int()>& command);

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_EXIT_CODES_HPP_
