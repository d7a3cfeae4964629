// The touch section of the experiment report (touch_section.hpp).
#include "report/touch_section.hpp"

#include <string>
#include <vector>

#include "bodyschema/format.hpp"
#include "report/figures.hpp"
#include "report/report_parts.hpp"

namespace bodyschema::report {

using experiment::Condition;
using experiment::RunResult;

namespace {

// Fig. 11: run 1 of `condition` at its last snapshot, a panel per method.
PositionPlot FinalMaps(const ExperimentSummary& s, const Condition& condition) {
  PositionPlot plot;
  for (EstimatorMethod method : s.methods) {
    for (const RunResult& r : s.results->runs) {
      if (r.condition != condition.name || r.run != 1 || r.method != method) continue;
      if (r.snapshots.empty()) continue;
      plot.names = r.sensor_names;
      plot.truth = r.truth;
      plot.panels.emplace_back(std::string(EstimatorMethodName(method)) + ", step " +
                                   std::to_string(r.snapshots.back().step),
                               r.snapshots.back().aligned);
    }
  }
  plot.scale = 1000.0;
  plot.axis_labels = {"x (mm)", "y (mm)", "z (mm)"};
  plot.label_sensors = false;
  return plot;
}

}  // namespace

void AddTouch(Document& doc, const ExperimentSummary& s, const std::filesystem::path& directory) {
  const std::vector<const Condition*> skins = ConditionsOf(s, "skin");
  if (skins.empty()) return;
  const RunResult* first = s.FirstRun(skins.front()->name);
  if (!first) return;
  doc.Heading(2, "Touch: a finger stroking a tactile skin");
  doc.Paragraph(
      "Beyond the paper: a flat patch of " + std::to_string(first->sensor_names.size()) +
      " MuJoCo touch sensors (taxels) 1 cm apart, stroked by a finger that slides in random "
      "strokes (`simulate skin-stroke`, docs/scenarios.md), " +
      FormatNumber(1.0 / first->setting.step_seconds, 6) + " samples a second, " +
      std::to_string(first->steps) +
      " steps a run; \"pressure\" reads each taxel's force, \"binary\" whether it is touched. "
      "A taxel changes only while the finger is on it, so most pairs are never active together "
      "and their lags are noise: the khepera preset (w 60, T 90) for every method, on the same "
      "readings. The truth is each taxel's position on the patch.");
  std::vector<std::string> header = {"condition"};
  for (EstimatorMethod method : s.methods) header.push_back(EstimatorMethodName(method));
  std::vector<std::vector<std::string>> rows;
  for (const Condition* c : skins) {
    std::vector<std::string> row = {c->label};
    for (EstimatorMethod method : s.methods) {
      const Curve& curve = s.method_curves.at(method).at(c->name);
      const MeanSd final = curve.steps.empty() ? MeanSd{} : curve.procrustes.back();
      const int runs = s.results->options.runs;
      row.push_back(MeanSdText(final) + (final.count > 0 && final.count < runs
                                             ? " (" + std::to_string(final.count) + " of " +
                                                   std::to_string(runs) + " runs)"
                                             : ""));
    }
    rows.push_back(std::move(row));
  }
  doc.Paragraph("Procrustes error at the end of the runs, mean ± standard deviation over " +
                std::to_string(s.results->options.runs) +
                " runs, each method on the same runs (over those that placed three taxels or "
                "more, when some did not; n/a: none did):");
  doc.Table(header, rows);
  std::string dashed;
  for (EstimatorMethod method : s.methods) {
    if (method != s.primary)
      dashed += std::string(dashed.empty() ? "" : ", ") + EstimatorMethodName(method);
  }
  ErrorFigure(directory, "fig10", "Fig. 10: touch, a finger on a skin", StepUnit(first),
              CurveLabels(skins), MethodCurveSets(s), s.results->options.runs);
  doc.Figure("fig10.png",
             "Fig. 10: the skin, errors against steps, as Fig. 6" +
                 (dashed.empty() ? std::string(".")
                                 : "; solid lines: the " + EstimatorMethodName(s.primary) +
                                       " method, dashed: the " + dashed + " (named in the key)."));
  const PositionPlot maps = FinalMaps(s, *skins.front());
  if (maps.panels.empty()) return;
  PositionFigure(directory, "fig11", "Fig. 11: " + skins.front()->label + ", run 1", maps, {{0, 1}},
                 {});
  doc.Figure("fig11.png", "Fig. 11: true (o) and estimated (x) taxel positions of run 1 of " +
                              skins.front()->label +
                              " at its end (mm), one panel per method, each aligned onto the "
                              "truth as in Fig. 5; grey lines join each taxel's two positions.");
}

}  // namespace bodyschema::report
