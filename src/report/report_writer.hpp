// The experiment's outputs: errors.csv, Figures 5-8 (PNG and SVG, drawn by
// gnuplot), report.md and a self-contained report.html.
#ifndef BODYSCHEMA_SRC_REPORT_REPORT_WRITER_HPP_
#define BODYSCHEMA_SRC_REPORT_REPORT_WRITER_HPP_

#include <string>
#include <vector>

#include "report/experiment.hpp"

namespace bodyschema::report {

struct ReportInputs {
  ExperimentOptions options;
  std::vector<RunResult> results;  // condition then run order
  double wall_seconds = 0.0;
  std::string command;             // how it was invoked, for the report
};

// condition,run,step,e_r,procrustes: one row per checkpoint; the error cells
// are empty before the first update (there is no estimate yet).
void WriteErrorsCsv(const std::string& path, const std::vector<RunResult>& results);

// Writes everything into `directory` (created if needed). Throws
// std::runtime_error if gnuplot is missing or fails.
void WriteReport(const std::string& directory, const ReportInputs& inputs);

}  // namespace bodyschema::report

#endif  // BODYSCHEMA_SRC_REPORT_REPORT_WRITER_HPP_
