// Pictures of one estimate: `estimate --plot FILE.png|.svg` (the layout) and
// `estimate --report DIR` (a self-contained page with the layout, the
// averaged TDOA matrix as a heat map, the error curves and the summary),
// drawn by the figure code of the experiment's report.
#ifndef BODYSCHEMA_SRC_REPORT_ESTIMATE_REPORT_HPP_
#define BODYSCHEMA_SRC_REPORT_ESTIMATE_REPORT_HPP_

#include <string>
#include <vector>

#include "bodyschema/error_measures.hpp"
#include "bodyschema/matrix.hpp"

namespace bodyschema::report {

struct EstimateReportData {
  std::string recording;           // its name, for the titles
  std::vector<std::string> names;  // the sensors
  Matrix positions;                // n x dim, in position_units
  std::string position_units = "TDOA samples";
  Matrix truth;                    // n x dim (metres), or 0 x 0 without --truth
  std::vector<int> unmeasured;     // left out of the errors
  SchemaErrors errors;             // valid with a truth
  Matrix dissimilarities;          // n x n, or 0 x 0 for none (no heat map)
  std::string dissimilarity_title = "averaged |TDOA| (eq. 7), samples";
  std::string dissimilarity_unit = "samples";
  std::string dissimilarity_caption =
      "The dissimilarities MDS got: each pair's averaged |TDOA|, bias-corrected and "
      "symmetrised, in samples (docs/method.md).";
  std::vector<ErrorAtStep> history;  // errors over time (--truth with --history)
  std::string summary;             // what the command printed
  std::string command;             // how it was invoked
};

// True when `path` ends in .png or .svg, the formats WriteLayoutPlot draws.
bool IsPlotPath(const std::string& path);

// The layout as one PNG or SVG (by the extension), atomically: with a truth,
// the estimate aligned onto it (Procrustes) with both errors in the title;
// 3D as three views. Throws std::runtime_error if gnuplot fails.
void WriteLayoutPlot(const std::string& path, const EstimateReportData& data);
// The same plot's bytes, in the format of `path`'s extension, for a file the
// caller commits with its other outputs.
std::string RenderLayoutPlot(const std::string& path, const EstimateReportData& data);

// report.html (self-contained), report.md, layout.png, tdoa.png,
// errors.png (with a history of errors) and data/ into `directory`.
void WriteEstimateReport(const std::string& directory, const EstimateReportData& data);

}  // namespace bodyschema::report

#endif  // BODYSCHEMA_SRC_REPORT_ESTIMATE_REPORT_HPP_
