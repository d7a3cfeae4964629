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

#include "bodyschema/matrix.hpp"
#include "report/error_curves.hpp"

namespace bodyschema::report {

// Writes `text` to `path`; std::runtime_error if it cannot.
void WriteReportFile(const std::filesystem::path& path, const std::string& text);

// One method's curves in an error figure, by CurveLabel::name: `tag` names its data files
// (data/NAME_CONDITION[_TAG].dat) and its key entries ("(a) rotation, TAG");
// empty for the first. Later sets are drawn dashed, in their condition's colour.
struct CurveSet {
  std::string tag;
  const std::map<std::string, Curve>* curves = nullptr;
};

// Error curves against steps: e_r (eq. 8) on the left, the Procrustes error
// on the right; per condition and set its mean line and a band of one s.d.
// Throws std::runtime_error if gnuplot is missing or fails.
void ErrorFigure(const std::filesystem::path& directory, const std::string& name,
                 const std::string& title, const std::string& step_unit,
                 const std::vector<CurveLabel>& curves, const std::vector<CurveSet>& sets,
                 int runs);

// What a position figure shows: estimated (x) positions, one panel per
// snapshot, with the true ones (o) and a grey line from each sensor's true
// to its estimated position when there is a truth.
struct PositionPlot {
  std::vector<std::string> names;
  Matrix truth;  // n x d, or 0 x 0 for none
  // (panel title, estimate n x d: aligned onto the truth when there is one)
  std::vector<std::pair<std::string, Matrix>> panels;
  double scale = 1.0;                    // every coordinate is multiplied by it (1000: m to mm)
  std::vector<std::string> axis_labels;  // one per coordinate, units included
  bool label_sensors = true;             // false: no names (hundreds of taxels)
};

// One panel per (snapshot, view). `views` are pairs of coordinate indices
// (0 x, 1 y, 2 z) with a name each (or no names for a single view): a single
// view puts the snapshots side by side, several give a row per snapshot.
void PositionFigure(const std::filesystem::path& directory, const std::string& name,
                    const std::string& title, const PositionPlot& plot,
                    const std::vector<std::pair<int, int>>& views,
                    const std::vector<std::string>& view_names);

// Sensors coloured by their estimated body part: one panel per entry, each
// the true positions (x-y, in the frames of their bodies, mm) of one run's
// sensors, a colour per part, the sensors named.
struct PartsPanel {
  std::string title;
  std::vector<std::string> names;
  Matrix truth;            // n x d (d >= 2), metres
  std::vector<int> parts;  // 1..K per sensor
};
void PartsFigure(const std::filesystem::path& directory, const std::string& name,
                 const std::string& title, const std::vector<PartsPanel>& panels);

// An n x n matrix as a heat map with the sensors' names on both axes.
void MatrixFigure(const std::filesystem::path& directory, const std::string& name,
                  const std::string& title, const std::vector<std::string>& names,
                  const Matrix& values, const std::string& value_label);

}  // namespace bodyschema::report

#endif  // BODYSCHEMA_SRC_REPORT_FIGURES_HPP_
