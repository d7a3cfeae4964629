// `bodyschema bench`: its table, its machine-readable last line, its errors;
// and --threads, which changes the speed of estimate but not its output.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>

#include "bodyschema/format.hpp"
#include "support/recording_csv.hpp"
#include "support/run_command.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

using testing::CommandResult;
using testing::ReadFile;
using testing::RunCommand;
using testing::TempDir;

using testing::kCli;

TEST(BenchCli, PrintsATableAndTheMachineReadableLastLine) {
  TempDir dir;
  const CommandResult r = RunCommand(kCli + " bench --sensors 12 --window 40 --max-lag 30 "
                                            "--stride 5 --threads 2 --seconds 0.05", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("lag search (SEM)"), std::string::npos);
  EXPECT_NE(r.out.find("mapping (classical-mds)"), std::string::npos);
  std::istringstream lines(r.out);
  std::string line, last;
  while (std::getline(lines, line)) last = line;
  const std::regex format(
      "bench: sensors 12 window 40 max_lag 30 backend (direct|float32) threads 2 lag_search_best "
      "([0-9.e+-]+) update_best ([0-9.e+-]+)");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(last, m, format)) << last;
  // a whole update includes a lag search
  EXPECT_GT(std::stod(m[3]), 0.5 * std::stod(m[2]));
  // auto names what it chose, in the table too; an explicit backend is itself
  EXPECT_NE(r.out.find("backend " + m[1].str() + " (auto)"), std::string::npos);
  const CommandResult direct = RunCommand(kCli + " bench --sensors 12 --window 40 --max-lag 30 "
                                                 "--backend direct --seconds 0.05", dir);
  ASSERT_EQ(direct.exit_code, 0) << direct.err;
  EXPECT_NE(direct.out.find("backend direct threads"), std::string::npos) << direct.out;
}

TEST(BenchCli, BadSizesAreOneLineErrors) {
  TempDir dir;
  for (const auto& [arguments, message] :
       {std::pair<std::string, std::string>{"--sensors 1", "option --sensors 1: must be 2..100000"},
        {"--sensors 2", "option --sensors 2: 2 sensors are too few for dim 2 (need at least 3)"},
        {"--threads 0", "option --threads: threads 0 must be 1..1024"},
        {"--window 1", "option --window: window 1 must be >= 2"},
        {"--seconds 0", "option --seconds 0: must be in (0, 3600]"},
        {"--backend fftw", "option --backend fftw: must be auto, direct, float32, fft or reference "
                           "(did you mean 'fft'?)"}}) {
    const CommandResult r = RunCommand(kCli + " bench " + arguments, dir);
    EXPECT_EQ(r.exit_code, 2) << arguments;
    EXPECT_EQ(r.err, "bodyschema: error: " + message + "\n") << arguments;
  }
}

// label "long", as EstimateCliLong
TEST(EstimateThreadsLong, AnyThreadCountWritesTheSameBytes) {
  TempDir dir;
  const Matrix layout = testing::RandomLayout(24, 2, 3);  // large enough to split the search
  const std::vector<double> rows = testing::SweepRecording(layout, 1200, 2);
  testing::WriteFile(dir / "rec.csv",
                     testing::RecordingCsv(testing::SensorNames(24, "s", 0), rows, 0.0));
  for (int threads : {1, 2, 4}) {
    const CommandResult r = RunCommand(kCli + " estimate " + dir / "rec.csv" + " --threads " +
                                           std::to_string(threads) + " -o " + dir / "p" +
                                           std::to_string(threads) + ".csv", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(ReadFile(dir / "p2.csv"), ReadFile(dir / "p1.csv"));
  EXPECT_EQ(ReadFile(dir / "p4.csv"), ReadFile(dir / "p1.csv"));
}

}  // namespace
}  // namespace bodyschema
