// The report, one short function per section, each from the results and
// the statistics computed on them.
#include "report/report_writer.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "bodyschema/body_parts.hpp"
#include "bodyschema/format.hpp"
#include "report/document.hpp"
#include "report/figures.hpp"
#include "report/findings.hpp"
#include "report/report_parts.hpp"
#include "report/statistics.hpp"
#include "report/touch_section.hpp"

namespace bodyschema::report {

namespace fs = std::filesystem;
using experiment::Condition;
using experiment::RunResult;

std::vector<const Condition*> ConditionsOf(const ExperimentSummary& s, const std::string& robot) {
  std::vector<const Condition*> out;
  for (const Condition& c : s.results->options.conditions) {
    if (c.robot == robot) out.push_back(&c);
  }
  return out;
}

std::vector<CurveLabel> CurveLabels(const std::vector<const Condition*>& conditions) {
  std::vector<CurveLabel> labels;
  for (const Condition* c : conditions) labels.push_back({c->name, c->label});
  return labels;
}

std::vector<CurveSet> MethodCurveSets(const ExperimentSummary& s) {
  std::vector<CurveSet> sets;
  for (EstimatorMethod method : s.methods) {
    sets.push_back(
        {method == s.primary ? "" : EstimatorMethodName(method), &s.method_curves.at(method)});
  }
  return sets;
}

std::string StepUnit(const RunResult* run) {
  return run ? FormatNumber(1000 * run->setting.step_seconds, 6) + " ms each" : "";
}

namespace {

// A method other than the paper's, for the report's prose.
std::string MethodDescription(EstimatorMethod method) {
  switch (method) {
    case EstimatorMethod::kRobust:
      return "our robust method (`--method robust`, docs/method.md: w and T from the signals' "
             "autocorrelation, edge peaks as missing, a clipped running mean, weighted SMACOF; "
             "its first update waits for its longer buffer, 3w + 6T samples)";
    case EstimatorMethod::kSimilarity:
      return "the signal-similarity sensor map (`--method similarity`, docs/method.md: no lags; "
             "sqrt(1 - r) of the smoothed signals, Isomap)";
    case EstimatorMethod::kFused:
      return "our fused method (`--method fused`, docs/method.md: the robust method's lags and "
             "the similarity map's correlations as two cues, each through a line of its own, "
             "mapped together by SMACOF)";
    case EstimatorMethod::kPaper: break;
  }
  return "the paper's method";
}

// The run's snapshots as a PositionPlot: in millimetres, "step N" panels.
PositionPlot RunPositions(const RunResult& run) {
  PositionPlot plot;
  plot.names = run.sensor_names;
  plot.truth = run.truth;
  for (const experiment::PositionSnapshot& snapshot : run.snapshots) {
    plot.panels.emplace_back("step " + std::to_string(snapshot.step), snapshot.aligned);
  }
  plot.scale = 1000.0;
  plot.axis_labels = {"x (mm, forward)", "y (mm, left)", "z (mm, up)"};
  return plot;
}

// The first run of the first condition of a robot, or nullptr.
const RunResult* RobotRun(const ExperimentSummary& s, const std::string& robot) {
  const auto conditions = ConditionsOf(s, robot);
  return conditions.empty() ? nullptr : s.FirstRun(conditions.front()->name);
}

void AddIntroduction(Document& doc, const ExperimentSummary& s) {
  const experiment::ExperimentOptions& o = s.results->options;
  doc.Heading(1, "Body schema from TDOA: reproduction of Sugiura et al., experiment I");
  // the timing line, a paragraph of its own: the one a merged report
  // (experiment merge) writes otherwise
  doc.Paragraph("Produced by `" + s.results->command +
                (s.results->shards > 1
                     ? "` from " + std::to_string(s.results->shards) + " shards, the longest " +
                           Fixed(s.results->wall_seconds, 1) + " s of wall time."
                     : "` in " + Fixed(s.results->wall_seconds, 1) + " s of wall time."));
  // the first condition's interval, and the others that differ from it
  const int first_every =
      o.conditions.empty() ? o.error_every : o.conditions.front().ErrorEvery(o.error_every);
  std::string every = std::to_string(first_every) + " steps";
  for (const Condition& c : o.conditions) {
    if (c.ErrorEvery(o.error_every) != first_every)
      every += ", " + c.label + " every " + std::to_string(c.ErrorEvery(o.error_every));
  }
  doc.Paragraph("Each condition was simulated in MuJoCo for " + std::to_string(o.runs) +
                " seeds (" + std::to_string(o.first_seed) + " to " +
                std::to_string(o.first_seed + o.runs - 1) +
                ") and its body schema estimated while the robot moved; errors were recorded "
                "every " +
                every +
                " (`errors.csv`). Before the first TDOA update (w + 2T samples) there is "
                "no estimate, and the error cells are empty.");
  if (s.methods.size() > 1) {
    std::string others;
    for (size_t k = 1; k < s.methods.size(); ++k) {
      const std::string name = EstimatorMethodName(s.methods[k]);
      others += (k > 1 ? "; " : "") + MethodDescription(s.methods[k]) + ", its errors in `errors-" +
                name + ".csv`";
    }
    doc.Paragraph("Each run was estimated " + std::to_string(s.methods.size()) +
                  " times on the same simulated readings, from the same presets and nothing "
                  "else: with the paper's method (first in every table and figure), and with " +
                  others + ". The statements below and Figs. 5 and 8 are about the paper's "
                  "method.");
  } else if (s.primary != EstimatorMethod::kPaper) {
    doc.Paragraph("The estimates are " + MethodDescription(s.primary) + ", not the paper's.");
  }
}

// Table 1, with each robot's world as its runs had it.
void AddParameters(Document& doc, const ExperimentSummary& s) {
  const RunResult* k = RobotRun(s, "khepera");
  const RunResult* q = RobotRun(s, "quadruped");
  if (!k && !q) return;  // the touch conditions alone: their section says theirs
  doc.Heading(2, "Parameters (Table 1)");
  const EstimatorOptions ko = EstimatorOptions::Khepera(), qo = EstimatorOptions::Quadruped();
  auto cell = [](const RunResult* run, auto text) { return run ? text(*run) : std::string("-"); };
  auto robot = [&](const RunResult* run, const char* name) {
    return cell(run, [&](const RunResult& r) {
      return std::string(name) + " (" + std::to_string(r.sensor_names.size()) +
             " light sensors), light " + FormatNumber(r.setting.light[2], 3) + " m above the centre";
    });
  };
  auto setting = [&](auto text) { return std::vector<std::string>{cell(k, text), cell(q, text)}; };
  std::vector<std::vector<std::string>> rows;
  auto row = [&](const std::string& name, std::vector<std::string> values) {
    rows.push_back({name, values[0], values[1]});
  };
  row("robot, world", {robot(k, "Khepera"), robot(q, "Aibo-like quadruped")});
  row("simulation step", setting([](const RunResult& r) {
        return FormatNumber(1000 * r.setting.step_seconds, 6) + " ms";
      }));
  row("steps per run", setting([](const RunResult& r) { return std::to_string(r.steps); }));
  row("window w", {std::to_string(ko.window), std::to_string(qo.window)});
  row("max lag T", {std::to_string(ko.max_lag), std::to_string(qo.max_lag)});
  row("stride", {std::to_string(ko.stride), std::to_string(qo.stride)});
  row("learning rate λ", {FormatNumber(ko.rate), FormatNumber(qo.rate)});
  row("position estimate", {std::to_string(ko.dim) + "D", std::to_string(qo.dim) + "D"});
  row("sensor noise", setting([](const RunResult& r) {
        return FormatNumber(100 * r.setting.noise, 6) + "% of full scale";
      }));
  row("runs", {std::to_string(s.results->options.runs), std::to_string(s.results->options.runs)});
  doc.Table({"parameter", "I-a (Khepera)", "I-b (quadruped)"}, rows);
}

void AddCheckpointErrors(Document& doc, const ExperimentSummary& s) {
  doc.Heading(2, "Errors at the paper's checkpoints");
  std::vector<std::vector<std::string>> rows;
  const bool both = s.methods.size() > 1;
  for (const Condition& c : s.results->options.conditions) {
    const std::vector<int64_t> marks = c.robot == "quadruped"
                                           ? std::vector<int64_t>{5000, 10000, 40000}
                                           : std::vector<int64_t>{2000, 5000, 10000};
    for (EstimatorMethod method : s.methods) {
      const Curve& curve = s.method_curves.at(method).at(c.name);
      for (int64_t step : marks) {
        const int k = curve.IndexAt(step);
        if (k < 0) continue;
        std::vector<std::string> row = {c.label, std::to_string(step), MeanSdText(curve.relative[k]),
                                        MeanSdText(curve.procrustes[k]),
                                        std::to_string(curve.relative[k].count)};
        if (both) row.insert(row.begin() + 1, EstimatorMethodName(method));
        rows.push_back(std::move(row));
      }
    }
  }
  doc.Paragraph("Mean ± standard deviation over runs. e_r is eq. 8 (mirror-resolved); the "
                "Procrustes error is the RMS distance left after the best similarity "
                "transform, with the truth at unit RMS radius (0 perfect, 1 a collapsed "
                "estimate).");
  if (rows.empty()) {
    doc.Paragraph("(The runs were shorter than the paper's checkpoints.)");
  } else {
    std::vector<std::string> header = {"condition", "step", "e_r", "Procrustes", "runs"};
    if (both) header.insert(header.begin() + 1, "method");
    doc.Table(header, rows);
  }
}

void AddSignal(Document& doc, const ExperimentSummary& s) {
  std::vector<std::vector<std::string>> rows;
  for (const Condition& c : s.results->options.conditions) {
    if (c.robot == "skin") continue;  // no light
    std::vector<double> fractions;
    for (const RunResult* r : RunsOf(s.results->runs, c.name, s.primary)) {
      fractions.push_back(r->shadowed_fraction);
    }
    rows.push_back({c.label, Fixed(100 * Summarise(fractions).mean, 1) + "%"});
  }
  if (rows.empty()) return;
  doc.Paragraph("How much of the signal is shadow: of all readings where a sensor faced the "
                "light (n . l > 0), the share whose path to the light was blocked (mean over "
                "runs). The rest of the change is the sensors turning with the robot.");
  doc.Table({"condition", "facing readings in shadow"}, rows);
}

void AddRobotHealth(Document& doc, const ExperimentSummary& s) {
  std::vector<std::vector<std::string>> rows;
  for (const Condition& c : s.results->options.conditions) {
    if (c.robot == "skin") continue;  // no robot
    double upright = 1.0, extent = 0.0;
    for (const RunResult* r : RunsOf(s.results->runs, c.name, s.primary)) {
      upright = std::min(upright, r->min_uprightness);
      extent = std::max(extent, r->max_extent);
    }
    rows.push_back({c.label, Fixed(upright, 3), Fixed(extent, 3) + " m"});
  }
  if (rows.empty()) return;
  doc.Paragraph("The robots over every run: the lowest uprightness (z component of the body's z "
                "axis; 1 is upright, 0 on its side) and the farthest |x| or |y| from the world's "
                "centre.");
  doc.Table({"condition", "lowest uprightness", "farthest"}, rows);
}

void AddFindings(Document& doc, const ExperimentSummary& s) {
  doc.Heading(2, "The paper's statements and ours");
  std::vector<std::vector<std::string>> rows;
  for (const Finding& finding : PaperFindings()) {
    if (!std::all_of(finding.conditions.begin(), finding.conditions.end(),
                     [&](const std::string& c) { return s.has(c); })) {
      continue;
    }
    const FindingOutcome outcome = finding.evaluate(s);
    rows.push_back({finding.claim, outcome.ours, VerdictCell(outcome)});
  }
  if (rows.empty()) {
    doc.Paragraph("(Run `all` conditions to compare with the paper's statements.)");
  } else {
    doc.Table({"the paper", "ours", "verdict"}, rows);
  }
  if (s.has("follow")) {
    const Curve& f = s.curves.at("follow");
    doc.Paragraph("Following (the abstract's robot that follows another): final e_r " +
                  Fixed(f.relative.back().mean) + ", Procrustes " +
                  Fixed(f.procrustes.back().mean) +
                  "; the paper shows no figure for it. The leader and its mast cast the shadows "
                  "here; the shadow table above says how much of the signal they make.");
  }
}

// "0, 2000 and 10000": the steps of a run's position snapshots
std::string SnapshotSteps(const RunResult& run) {
  std::string text;
  for (size_t k = 0; k < run.snapshots.size(); ++k) {
    text += (k == 0 ? "" : k + 1 == run.snapshots.size() ? " and " : ", ") +
            std::to_string(run.snapshots[k].step);
  }
  return text;
}

// Draws Figs. 5-8 (those whose conditions ran) and adds them.
void AddFigures(Document& doc, const ExperimentSummary& s, const fs::path& directory) {
  doc.Heading(2, "Figures");
  const int runs = s.results->options.runs;
  const auto khepera = ConditionsOf(s, "khepera"), quadruped = ConditionsOf(s, "quadruped");
  if (const RunResult* avoid = s.has("avoid") ? s.FirstRun("avoid") : nullptr) {
    PositionFigure(directory, "fig5", "Fig. 5: sensor positions under (c) obstacle avoidance, run 1",
                   RunPositions(*avoid), {{0, 1}}, {});
    doc.Figure("fig5.png",
               "Fig. 5: true (o) and estimated (x) sensor positions of run 1 under (c) obstacle "
               "avoidance at " + SnapshotSteps(*avoid) +
                   " steps, in the robot's frame (mm, x forward). The estimate is aligned to the "
                   "truth by the best similarity transform (translation, rotation, reflection, "
                   "scale; Procrustes); grey lines join each sensor's two positions. Before the "
                   "first update the estimate is a single point, the centroid.");
  }
  const std::vector<CurveSet> sets = MethodCurveSets(s);
  std::string methods_text;
  for (size_t k = 1; k < s.methods.size(); ++k) {
    methods_text += std::string(k == 1 ? " Solid lines: the paper's method; dashed: " : ", ") +
                    "the " + EstimatorMethodName(s.methods[k]) + " method's";
  }
  if (!methods_text.empty()) methods_text += " (named in the key).";
  if (!khepera.empty()) {
    ErrorFigure(directory, "fig6", "Fig. 6: Khepera, experiment I-a",
                StepUnit(RobotRun(s, "khepera")), CurveLabels(khepera), sets, runs);
    doc.Figure("fig6.png",
               "Fig. 6: Khepera, errors against steps, mean over runs with a band of one standard "
               "deviation; left e_r (eq. 8), right the Procrustes error." + methods_text);
  }
  if (!quadruped.empty()) {
    ErrorFigure(directory, "fig7", "Fig. 7: quadruped, experiment I-b",
                StepUnit(RobotRun(s, "quadruped")), CurveLabels(quadruped), sets, runs);
    doc.Figure("fig7.png", "Fig. 7: quadruped, errors against steps, as Fig. 6." + methods_text);
  }
  if (const RunResult* walk = s.has("quadruped") ? s.FirstRun("quadruped") : nullptr) {
    PositionFigure(directory, "fig8", "Fig. 8: head sensor positions under (d) walking, run 1",
                   RunPositions(*walk), {{1, 2}, {0, 2}, {0, 1}},
                   {"front view (y-z)", "side view (x-z)", "top view (x-y)"});
    doc.Figure("fig8.png",
               "Fig. 8: true (o) and estimated (x) positions of the head sensors of run 1 under "
               "(d) walking at " + SnapshotSteps(*walk) +
                   " steps (rows), seen from the front, the side and the top (columns), in the "
                   "head's frame (mm); aligned as in Fig. 5. light7 is under the chin.");
  }
  doc.Paragraph("Data and gnuplot scripts of every figure are in `data/`; `errors.csv` has one row "
                "per condition, run and error row" +
                std::string(s.methods.size() > 1 ? " (the other methods': `errors-METHOD.csv`)."
                                                 : "."));
}

// Body parts: per condition and method (the paper's, and the fused one when it ran), the
// parts found at the end of each run and, against the model's bodies, the adjusted Rand
// index; and Fig. 9, the two-part robots' sensors coloured by part.
void AddBodyParts(Document& doc, const ExperimentSummary& s, const fs::path& directory) {
  const experiment::ExperimentResults& results = *s.results;
  doc.Heading(2, "Body parts");
  doc.Paragraph(
      "The paper's abstract says sensors on one body part can be told apart. At the end of each "
      "run the sensors are cut on their signals' partial correlations (a light sensor reads "
      "linearly the light seen from its part, so given the others two sensors of different parts "
      "are uncorrelated; docs/method.md, \"Body parts\"): while the best normalized cut of a part "
      "is below " + FormatNumber(kPartCutNeeded) + ", it is split. If none is, the sensors are "
      "clustered on the spread of each pair's correlation over the lag search's span, into the "
      "fewest parts whose mean silhouette reaches " + FormatNumber(kPartSilhouetteCorrelation) +
      " (more only if " + FormatNumber(kPartSilhouetteGain) + " higher), else one. The adjusted "
      "Rand index (ARI) compares the parts with the bodies the sensors sit on in the model: 1 is "
      "the same grouping, about 0 chance. The two-part robots run for this table only, 10,000 "
      "steps each unless --steps is given.");
  std::vector<std::vector<std::string>> rows;
  auto add = [&](const Condition& c, const std::vector<RunResult>& runs, EstimatorMethod method) {
    std::map<int, int> found;
    std::vector<double> aris;
    std::set<std::string> bodies;
    for (const RunResult& r : runs) {
      if (r.condition != c.name || r.method != method || r.parts.empty()) continue;
      const int k = *std::max_element(r.parts.begin(), r.parts.end());
      ++found[k];
      bodies.insert(r.bodies.begin(), r.bodies.end());
      aris.push_back(AdjustedRandIndex(r.parts, NumberedLabels(r.bodies)));
    }
    if (aris.empty()) return;
    std::string counts;
    for (const auto& [k, runs_with] : found) {
      counts += (counts.empty() ? "" : ", ") + std::to_string(k) +
                (k == 1 ? " part: " : " parts: ") + std::to_string(runs_with);
    }
    double mean = 0.0;
    for (double a : aris) mean += a / static_cast<double>(aris.size());
    rows.push_back({c.label, EstimatorMethodName(method), std::to_string(bodies.size()),
                    std::to_string(aris.size()), counts,
                    FormatNumber(mean, 3) + " (" +
                        FormatNumber(*std::min_element(aris.begin(), aris.end()), 3) + " .. " +
                        FormatNumber(*std::max_element(aris.begin(), aris.end()), 3) + ")"});
  };
  const EstimatorMethod methods[] = {EstimatorMethod::kPaper, EstimatorMethod::kFused};
  for (const Condition& c : results.options.conditions) {
    for (EstimatorMethod method : methods) add(c, results.runs, method);
  }
  for (const Condition& c : results.parts_conditions) {
    for (EstimatorMethod method : methods) add(c, results.parts_runs, method);
  }
  if (rows.empty()) {
    doc.Paragraph("(No run was long enough for a lag search.)");
    return;
  }
  doc.Table({"condition", "method", "bodies in the model", "runs", "parts found (runs)",
             "ARI, mean (range)"},
            rows);
  // the figure shows the fused method's parts where it ran
  EstimatorMethod shown = EstimatorMethod::kPaper;
  for (const RunResult& r : results.parts_runs) shown = std::max(shown, r.method);
  std::vector<PartsPanel> panels;
  for (const Condition& c : results.parts_conditions) {
    for (const RunResult& r : results.parts_runs) {
      if (r.condition != c.name || r.run != 1 || r.method != shown || r.parts.empty()) continue;
      panels.push_back({c.label + ", run 1", r.sensor_names, r.positions_in_body, r.parts});
    }
  }
  if (panels.empty()) return;
  PartsFigure(directory, "fig9", "Fig. 9: sensors coloured by their estimated body part", panels);
  doc.Figure("fig9.png",
             "Fig. 9: the two-part robots' sensors at their true positions, each in the frame of "
             "the body it sits on (mm; seen from above), coloured by the part the " +
                 std::string(shown == EstimatorMethod::kFused ? "fused" : "paper's") +
                 " method estimated at the end of run 1.");
}

}  // namespace

void WriteErrorsCsv(const std::string& path, const std::vector<RunResult>& runs,
                    EstimatorMethod method) {
  std::ostringstream out;
  out << "condition,run,step,e_r,procrustes\n";
  for (const RunResult& r : runs) {
    if (r.method != method) continue;
    for (const experiment::ErrorRow& row : r.error_rows) {
      out << r.condition << ',' << r.run << ',' << row.step << ',';
      if (row.errors.valid) {
        out << FormatNumber(row.errors.relative, 6) << ',' << FormatNumber(row.errors.procrustes, 6);
      } else {
        out << ',';
      }
      out << '\n';
    }
  }
  WriteReportFile(path, out.str());
}

void WriteReport(const std::string& directory_name, const experiment::ExperimentResults& results) {
  const fs::path directory(directory_name);
  fs::create_directories(directory / "data");
  const ExperimentSummary summary = SummariseExperiment(results);
  WriteErrorsCsv((directory / "errors.csv").string(), results.runs, summary.primary);
  for (size_t k = 1; k < summary.methods.size(); ++k) {
    WriteErrorsCsv((directory / ("errors-" + EstimatorMethodName(summary.methods[k]) + ".csv")).string(),
                   results.runs, summary.methods[k]);
  }
  Document doc;
  AddIntroduction(doc, summary);
  AddParameters(doc, summary);
  AddCheckpointErrors(doc, summary);
  AddSignal(doc, summary);
  AddRobotHealth(doc, summary);
  AddFindings(doc, summary);
  AddFigures(doc, summary, directory);
  AddTouch(doc, summary, directory);
  AddBodyParts(doc, summary, directory);
  WriteReportFile(directory / "report.md", doc.Markdown());
  WriteReportFile(directory / "report.html",
                  doc.Html(directory.string(), "bodyschema: reproduction of experiment I"));
}

}  // namespace bodyschema::report
