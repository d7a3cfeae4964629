// Writes a synthetic sweep recording and its truth (the test's data) to
// OUT_DIR/sweep.csv and OUT_DIR/sweep_truth.csv: usage make_sweep_recording OUT_DIR.
#include <fstream>
#include <iostream>

#include "bodyschema/io.hpp"
#include "support/synthetic.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_sweep_recording OUT_DIR\n";
    return 2;
  }
  const std::string dir = argv[1];
  const bodyschema::Matrix layout = bodyschema::testing::RandomLayout(10, 2, 4);
  const std::vector<double> rows = bodyschema::testing::SweepRecording(layout, 20000, 21);
  std::vector<std::string> names;
  for (int i = 0; i < layout.rows; ++i) names.push_back("s" + std::to_string(i + 1));
  std::ofstream rec(dir + "/sweep.csv"), truth(dir + "/sweep_truth.csv");
  rec << "t";
  for (const auto& name : names) rec << "," << name;
  rec << "\n";
  for (size_t t = 0; t < rows.size() / names.size(); ++t) {
    rec << bodyschema::FormatNumber(t * 0.064);
    for (size_t i = 0; i < names.size(); ++i) {
      rec << "," << bodyschema::FormatNumber(rows[t * names.size() + i]);
    }
    rec << "\n";
  }
  bodyschema::WritePositionsCsv(truth, names, layout);
  return rec && truth ? 0 : 1;
}
