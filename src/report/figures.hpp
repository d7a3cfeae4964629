// The report's figures, drawn by gnuplot (Debian's gnuplot-nox) into the
// report folder: NAME.png and NAME.svg, with the data and the script under
// data/ so that a reader can redraw them.
#ifndef BODYSCHEMA_SRC_REPORT_FIGURES_HPP_
#define BODYSCHEMA_SRC_REPORT_FIGURES_HPP_

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "experiment/results.hpp"
#include "report/statistics.hpp"

namespace bodyschema::report {

// Writes `text` to `path`; std::runtime_error if it cannot.
void WriteReportFile(const std::filesystem::path& path, const std::string& text);

// Error curves against steps: e_r (eq. 8) on the left, the Procrustes error
// on the right; per condition its mean line and a band of one s.d.
// Throws std::runtime_error if gnuplot is missing or fails.
void ErrorFigure(const std::filesystem::path& directory, const std::string& name,
                 const std::string& title, const std::string& step_unit,
                 const std::vector<const experiment::Condition*>& conditions,
                 const std::map<std::string, Curve>& curves, int runs);

// True (o) and aligned estimated (x) positions of one run, in millimetres,
// one panel per (snapshot, view). `views` are pairs of coordinate indices
// (0 x, 1 y, 2 z) with a name each (or no names for a single view).
void PositionFigure(const std::filesystem::path& directory, const std::string& name,
                    const std::string& title, const experiment::RunResult& run,
                    const std::vector<std::pair<int, int>>& views,
                    const std::vector<std::string>& view_names);

}  // namespace bodyschema::report

#endif  // BODYSCHEMA_SRC_REPORT_FIGURES_HPP_
