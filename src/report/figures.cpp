// The report's figures: data files and gnuplot scripts under data/, drawn
// to PNG and SVG.
#include "report/figures.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "bodyschema/format.hpp"
#include "bodyschema/output_file.hpp"

namespace bodyschema::report {

namespace fs = std::filesystem;

void WriteReportFile(const fs::path& path, const std::string& text) {
  WriteFileAtomically(path.string(), text);
}

namespace {

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void RunGnuplot(const fs::path& directory, const std::string& script_name) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    throw std::runtime_error("gnuplot not found: install Debian's gnuplot-nox");
  }
  // "--": a folder whose name starts with '-' is not an option of cd
  const std::string command = "cd -- " + ShellQuote(directory.string()) + " && gnuplot " +
                              ShellQuote("data/" + script_name) + " 2> " +
                              ShellQuote("data/" + script_name + ".log");
  const fs::path log = directory / "data" / (script_name + ".log");
  if (std::system(command.c_str()) != 0) {
    // gnuplot's last complaint, so the message stands alone
    std::ifstream in(log);
    std::string line, last;
    while (std::getline(in, line)) {
      if (!line.empty()) last = line;
    }
    throw std::runtime_error("gnuplot failed on " + (directory / "data" / script_name).string() +
                             (last.empty() ? "" : ": " + last));
  }
  std::error_code ec;
  if (fs::file_size(log, ec) == 0) fs::remove(log, ec);
}

// Both terminals from one plot body: PNG first, then SVG.
std::string BothTerminals(const std::string& name, int width, int height, const std::string& body) {
  std::ostringstream out;
  out << "set terminal pngcairo size " << width << "," << height
      << " enhanced font 'DejaVu Sans,11'\nset output '" << name << ".png'\n" << body
      << "set terminal svg size " << width << "," << height
      << " enhanced font 'DejaVu Sans,11' background rgb 'white'\nset output '" << name
      << ".svg'\n" << body << "set output\n";
  return out.str();
}

// `text` as a gnuplot single-quoted string (a quote inside is doubled).
std::string Quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};

// The y range and title of an error panel: from 0 to the data's top, or,
// when one run's spike would squash every other curve (a top above twice the
// 95th percentile of the band tops), clipped at 1.5 times that percentile,
// and the title says so.
std::string RobustYRange(std::vector<double> tops, const std::string& title) {
  if (tops.size() >= 20) {
    std::sort(tops.begin(), tops.end());
    const double p95 = tops[static_cast<size_t>(0.95 * static_cast<double>(tops.size() - 1))];
    const double top = tops.back();
    if (p95 > 0.0 && top > 2.0 * p95) {
      const double limit = 1.5 * p95;
      return "set yrange [0:" + FormatNumber(limit, 3) + "]\nset title " +
             Quoted(title + " (axis clipped at " + FormatNumber(limit, 3) + "; the curves reach " +
                    FormatNumber(top, 3) + ")") +
             "\n";
    }
  }
  return "set yrange [0:*]\nset title " + Quoted(title) + "\n";
}

}  // namespace

// Error curves: e_r on the left, Procrustes on the right; mean line with a
// band of one s.d. for each condition and curve set.
void ErrorFigure(const fs::path& directory, const std::string& name, const std::string& title,
                 const std::string& step_unit,
                 const std::vector<CurveLabel>& conditions, const std::vector<CurveSet>& sets,
                 int runs) {
  std::string plots[2];
  std::vector<double> band_tops[2];  // mean + s.d. of every point, per panel
  for (size_t c = 0; c < conditions.size(); ++c) {
    for (size_t set = 0; set < sets.size(); ++set) {
      const std::string tag = sets[set].tag;
      const std::string data = "data/" + name + "_" + conditions[c].name +
                               (tag.empty() ? "" : "_" + tag) + ".dat";
      std::ostringstream table;
      table << "# step e_r_mean e_r_sd procrustes_mean procrustes_sd runs_with_estimate\n";
      const Curve& curve = sets[set].curves->at(conditions[c].name);
      for (size_t k = 0; k < curve.steps.size(); ++k) {
        table << curve.steps[k];
        for (int panel = 0; panel < 2; ++panel) {
          const MeanSd* m = panel == 0 ? &curve.relative[k] : &curve.procrustes[k];
          if (m->count == 0) {
            table << " ? ?";
          } else {
            table << ' ' << FormatNumber(m->mean, 6) << ' ' << FormatNumber(m->sd, 6);
            band_tops[panel].push_back(m->mean + m->sd);
          }
        }
        table << ' ' << curve.relative[k].count << "\n";
      }
      WriteReportFile(directory / data, table.str());
      const std::string colour = kColours[c % 5];
      const std::string dash = set == 0 ? "" : " dt " + std::to_string(set + 1);
      const std::string key = conditions[c].label + (tag.empty() ? "" : ", " + tag);
      for (int panel = 0; panel < 2; ++panel) {
        const int mean = panel == 0 ? 2 : 4, sd = mean + 1;
        plots[panel] += std::string(plots[panel].empty() ? "plot " : ", \\\n     ") + "'" +
                        data + "' using 1:($" + std::to_string(mean) + "-$" + std::to_string(sd) +
                        "):($" + std::to_string(mean) + "+$" + std::to_string(sd) +
                        ") with filledcurves lc rgb '" + colour + "' notitle, '" + data +
                        "' using 1:" + std::to_string(mean) + " with lines lw 2" + dash +
                        " lc rgb '" + colour + "' title '" + key + "'";
      }
    }
  }
  std::ostringstream body;
  body << "set datafile missing '?'\nset multiplot layout 1,2 title '" << title
       << (runs > 1 ? " (mean of " + std::to_string(runs) + " runs; band: ±1 s.d.)" : "") << "'\n"
       << "set grid\nset key top right\nset style fill transparent solid 0.18 noborder\n"
       << "set xlabel 'steps (" << step_unit << ")'\nset xrange [0:*]\n"
       << "set ylabel 'relative error e_r (eq. 8)'\n"
       << RobustYRange(band_tops[0], "relative error e_r") << plots[0] << "\n"
       << "set ylabel 'Procrustes error (truth at unit RMS radius)'\n"
       << RobustYRange(band_tops[1], "Procrustes error") << plots[1] << "\nunset multiplot\n";
  WriteReportFile(directory / "data" / (name + ".gp"), BothTerminals(name, 1400, 560, body.str()));
  RunGnuplot(directory, name + ".gp");
}

void PositionFigure(const fs::path& directory, const std::string& name, const std::string& title,
                    const PositionPlot& plot, const std::vector<std::pair<int, int>>& views,
                    const std::vector<std::string>& view_names) {
  const int n = static_cast<int>(plot.names.size());
  const bool has_truth = plot.truth.rows > 0;
  const bool single = views.size() == 1;
  const size_t layout_rows = single ? 1 : plot.panels.size();
  const size_t layout_cols = single ? plot.panels.size() : views.size();
  std::ostringstream body;
  // names and file names are set literally (noenhanced: front_left has no
  // subscript); the key sits below the panels, off the data
  body << "set multiplot layout " << layout_rows << "," << layout_cols << " title " << Quoted(title)
       << " noenhanced\nset size ratio -1\nset grid\nset key below horizontal font ',9'\n";
  for (size_t s = 0; s < plot.panels.size(); ++s) {
    const auto& [panel_title, estimate] = plot.panels[s];
    const int d = estimate.cols;
    const std::string data = "data/" + name + "_" + std::to_string(s) + ".dat";
    std::ostringstream table;
    table << "# sensor" << (has_truth ? " truth" : "") << " estimate"
          << (has_truth ? " (aligned onto the truth)" : "") << ", x y [z] each\n";
    for (int i = 0; i < n; ++i) {
      table << '"' << plot.names[i] << '"';  // quoted: a name may hold spaces
      if (has_truth) {
        for (int c = 0; c < d; ++c) table << ' ' << FormatNumber(plot.scale * plot.truth(i, c), 6);
      }
      for (int c = 0; c < d; ++c) table << ' ' << FormatNumber(plot.scale * estimate(i, c), 6);
      table << "\n";
    }
    WriteReportFile(directory / data, table.str());
    for (size_t v = 0; v < views.size(); ++v) {
      // gnuplot columns: the truth's from 2, the estimate's after it
      const int a = views[v].first + 2, b = views[v].second + 2;
      const int ea = has_truth ? a + d : a, eb = has_truth ? b + d : b;
      body << "set title " << Quoted(panel_title + (view_names.empty() ? "" : ", " + view_names[v]))
           << " noenhanced\nset xlabel " << Quoted(plot.axis_labels[views[v].first])
           << "\nset ylabel "
           << Quoted(plot.axis_labels[views[v].second]) << "\n";
      // without names, smaller marks: hundreds of sensors
      const char* size = plot.label_sensors ? "1.6" : "0.8";
      if (has_truth) {
        body << "plot '" << data << "' using " << a << ":" << b << ":($" << ea << "-$" << a
             << "):($" << eb << "-$" << b << ") with vectors nohead lc rgb '#aaaaaa' notitle, \\\n"
             << "     '' using " << a << ":" << b << " with points pt 6 ps " << size
             << " lw 2 lc rgb "
             << "'#1f77b4' title 'true (o)', \\\n     '' using ";
      } else {
        body << "plot '" << data << "' using ";
      }
      body << ea << ":" << eb << " with points pt 2 ps " << size << " lw 2 lc rgb '#d62728' "
           << "title 'estimated (x)'";
      if (plot.label_sensors) {
        body << ", \\\n     '' using " << (has_truth ? a : ea) << ":" << (has_truth ? b : eb)
             << ":1 with labels offset 1.2,0.8 font ',8' noenhanced notitle";
      }
      body << "\n";
      if (s == 0 && v == 0) body << "set key off\n";  // the legend on the first panel only
    }
  }
  body << "unset multiplot\n";
  const int width = static_cast<int>(layout_cols) * 460 + 40;
  const int height = static_cast<int>(layout_rows) * 420 + 60;
  WriteReportFile(directory / "data" / (name + ".gp"), BothTerminals(name, width, height, body.str()));
  RunGnuplot(directory, name + ".gp");
}

void PartsFigure(const fs::path& directory, const std::string& name, const std::string& title,
                 const std::vector<PartsPanel>& panels) {
  std::ostringstream body;
  body << "set multiplot layout 1," << panels.size() << " title " << Quoted(title)
       << " noenhanced\nset size ratio -1\nset grid\nset key below horizontal font ',9'\n"
       << "set xlabel 'x (mm)'\nset ylabel 'y (mm)'\nset offsets graph 0.1, graph 0.1, graph 0.1, "
          "graph 0.1\n";
  for (size_t p = 0; p < panels.size(); ++p) {
    const PartsPanel& panel = panels[p];
    const std::string data = "data/" + name + "_" + std::to_string(p) + ".dat";
    std::ostringstream table;
    table << "# sensor x y (mm, in its body's frame) estimated_part\n";
    int parts = 1;
    for (size_t i = 0; i < panel.names.size(); ++i) {
      const int row = static_cast<int>(i);
      table << '"' << panel.names[i] << "\" " << FormatNumber(1000.0 * panel.truth(row, 0), 6)
            << ' ' << FormatNumber(1000.0 * panel.truth(row, 1), 6) << ' ' << panel.parts[i]
            << "\n";
      parts = std::max(parts, panel.parts[i]);
    }
    WriteReportFile(directory / data, table.str());
    body << "set title " << Quoted(panel.title) << " noenhanced\nplot ";
    for (int k = 1; k <= parts; ++k) {
      body << (k > 1 ? ", \\\n     " : "") << "'" << data << "' using ($4 == " << k
           << " ? $2 : 1/0):3 with points pt 7 ps 1.8 lc rgb '" << kColours[(k - 1) % 5]
           << "' title 'part " << k << "'";
    }
    body << ", \\\n     '' using 2:3:1 with labels offset 1.2,0.8 font ',8' noenhanced notitle\n";
  }
  body << "unset multiplot\n";
  const int width = static_cast<int>(panels.size()) * 480 + 40;
  WriteReportFile(directory / "data" / (name + ".gp"), BothTerminals(name, width, 480, body.str()));
  RunGnuplot(directory, name + ".gp");
}

void MatrixFigure(const fs::path& directory, const std::string& name, const std::string& title,
                  const std::vector<std::string>& names, const Matrix& values,
                  const std::string& value_label) {
  const std::string data = "data/" + name + ".dat";
  std::ostringstream table, tics;
  for (int i = 0; i < values.rows; ++i) {
    for (int j = 0; j < values.cols; ++j) table << (j ? " " : "") << FormatNumber(values(i, j), 6);
    table << "\n";
    tics << (i ? ", " : "") << Quoted(names[i]) << " " << i;
  }
  WriteReportFile(directory / data, table.str());
  const int size = std::min(900, 240 + 40 * values.rows);
  std::ostringstream body;
  body << "set title " << Quoted(title) << " noenhanced\nset size ratio -1\nset xtics ("
       << tics.str() << ") rotate by 45 right font ',9' noenhanced\nset ytics (" << tics.str()
       << ") font ',9' noenhanced\n"
       << "set yrange [" << values.rows - 0.5 << ":-0.5]\nset xrange [-0.5:" << values.cols - 0.5
       << "]\nset cblabel " << Quoted(value_label) << "\nset palette rgb 33,13,10\n"
       << "plot '" << data << "' matrix with image notitle\n";
  WriteReportFile(directory / "data" / (name + ".gp"),
                  BothTerminals(name, size + 160, size, body.str()));
  RunGnuplot(directory, name + ".gp");
}

}  // namespace bodyschema::report
