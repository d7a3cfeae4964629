#include "report/estimate_report.hpp"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "bodyschema/format.hpp"
#include "bodyschema/output_file.hpp"
#include "report/document.hpp"
#include "report/figures.hpp"

namespace bodyschema::report {
namespace fs = std::filesystem;
namespace {

// The layout as PositionFigure draws it: aligned onto the truth when there is
// one (in its units), else as estimated (TDOA samples); 1D padded to 2D.
PositionPlot LayoutPlot(const EstimateReportData& data) {
  PositionPlot plot;
  plot.names = data.names;
  const bool has_truth = data.truth.rows > 0;
  Matrix shown = has_truth ? AlignProcrustes(data.truth, data.positions).aligned : data.positions;
  plot.truth = data.truth;
  if (shown.cols == 1) {
    shown = ProjectToDimension(shown, 2);
    if (has_truth) plot.truth = ProjectToDimension(data.truth, 2);
  }
  std::string title = "after " + data.recording;
  if (data.errors.valid) {
    title = "Procrustes error " + Fixed(data.errors.procrustes) + ", e_r " +
            Fixed(data.errors.relative);
  }
  plot.panels.emplace_back(title, shown);
  const std::string unit = has_truth ? " (units of the truth)" : " (" + data.position_units + ")";
  plot.axis_labels = {"x" + unit, "y" + unit, "z" + unit};
  return plot;
}

std::vector<std::pair<int, int>> Views(int dim) {
  if (dim == 3) return {{1, 2}, {0, 2}, {0, 1}};
  return {{0, 1}};
}
std::vector<std::string> ViewNames(int dim) {
  if (dim == 3) return {"front (y-z)", "side (x-z)", "top (x-y)"};
  return {};
}

// A fresh folder for the figure files of one plot, removed at the end.
class ScratchFolder {
 public:
  ScratchFolder() {
    static std::atomic<unsigned> counter{0};
    path_ = fs::temp_directory_path() /
            ("bodyschema-plot-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(path_ / "data");
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace

bool IsPlotPath(const std::string& path) {
  const std::string extension = fs::path(path).extension().string();
  return extension == ".png" || extension == ".svg";
}

std::string RenderLayoutPlot(const std::string& path, const EstimateReportData& data) {
  if (!IsPlotPath(path)) throw std::invalid_argument(path + ": a plot is a .png or .svg file");
  ScratchFolder scratch;
  const int dim = data.positions.cols;
  PositionFigure(scratch.path(), "layout", "bodyschema: sensor layout of " + data.recording,
                 LayoutPlot(data), Views(dim), ViewNames(dim));
  return ReadAll(scratch.path() / ("layout" + fs::path(path).extension().string()));
}

void WriteLayoutPlot(const std::string& path, const EstimateReportData& data) {
  WriteFileAtomically(path, RenderLayoutPlot(path, data));
}

void WriteEstimateReport(const std::string& directory_name, const EstimateReportData& data) {
  const fs::path directory(directory_name);
  fs::create_directories(directory / "data");
  const int dim = data.positions.cols;
  Document doc;
  doc.Heading(1, "bodyschema estimate of " + data.recording);
  doc.Paragraph("Produced by `" + data.command + "`.");
  doc.Heading(2, "Summary");
  std::istringstream lines(data.summary);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(lines, line);) {
    const size_t colon = line.find(": ");
    if (colon == std::string::npos) continue;
    rows.push_back({line.substr(0, colon), line.substr(colon + 2)});
  }
  doc.Table({"item", "value"}, rows);

  doc.Heading(2, "Figures");
  PositionFigure(directory, "layout", "sensor layout", LayoutPlot(data), Views(dim), ViewNames(dim));
  doc.Figure("layout.png",
             data.truth.rows > 0
                 ? "The estimated (x) positions aligned onto the true (o) ones by the best "
                   "similarity transform (Procrustes), in the truth's frame and units; grey lines "
                   "join each sensor's two positions."
                 : "The estimated positions, in " + data.position_units +
                       " (known up to rotation and mirror image).");
  if (data.dissimilarities.rows > 0) {
    MatrixFigure(directory, "tdoa", data.dissimilarity_title, data.names, data.dissimilarities,
                 data.dissimilarity_unit);
    doc.Figure("tdoa.png", data.dissimilarity_caption);
  }
  if (!data.history.empty()) {
    const std::map<std::string, Curve> curves = {{"estimate", CurveOfRun(data.history)}};
    ErrorFigure(directory, "errors", "errors against samples seen", "samples",
                {CurveLabel{"estimate", "this estimate"}}, {CurveSet{"", &curves}}, 1);
    doc.Figure("errors.png", "Both errors at each history row: e_r (eq. 8) left, Procrustes right.");
  }
  doc.Paragraph("Every figure's data and gnuplot script are in `data/`.");
  WriteReportFile(directory / "report.md", doc.Markdown());
  WriteReportFile(directory / "report.html",
                  doc.Html(directory.string(), "bodyschema estimate of " + data.recording));
}

}  // namespace bodyschema::report
