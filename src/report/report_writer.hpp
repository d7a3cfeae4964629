// The experiment's outputs: errors.csv, Figures 5-8 (PNG and SVG, drawn by
// gnuplot), report.md and a self-contained report.html, all from the
// results alone.
#ifndef BODYSCHEMA_SRC_REPORT_REPORT_WRITER_HPP_
#define BODYSCHEMA_SRC_REPORT_REPORT_WRITER_HPP_

#include <string>
#include <vector>

#include "experiment/results.hpp"

namespace bodyschema::report {

// condition,run,step,e_r,procrustes: one row per error row of every run of
// `method`; the error cells are empty before the first update (there is no
// estimate yet).
void WriteErrorsCsv(const std::string& path, const std::vector<experiment::RunResult>& runs,
                    EstimatorMethod method);

// Writes everything into `directory` (created if needed). Throws
// std::runtime_error if gnuplot is missing or fails, or a file cannot be
// written.
void WriteReport(const std::string& directory, const experiment::ExperimentResults& results);

}  // namespace bodyschema::report

#endif  // BODYSCHEMA_SRC_REPORT_REPORT_WRITER_HPP_
