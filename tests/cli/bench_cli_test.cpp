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
      "([0-9.e+-]+) update_best ([0-9.e+-]+) pairs 132 peak_mb ([0-9.e+-]+)");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(last, m, format)) << last;
  // a whole update includes a lag search
  EXPECT_GT(std::stod(m[3]), 0.5 * std::stod(m[2]));
  EXPECT_GT(std::stod(m[4]), 1.0);  // megabytes, as the process holds them
  EXPECT_NE(r.out.find("pairs: all, 132 ordered pairs"), std::string::npos);  // auto: all at 12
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
        {"--backend fftw",
         "option --backend fftw: must be auto, direct, float32, fft or reference "
         "(did you mean 'fft'?)"},
        {"--pairs some", "option --pairs some: must be all, auto or nearest K"},
        {"--pairs all 3", "option --pairs all 3: must be all, auto or nearest K"},
        {"--sensors 40 --pairs nearest 0",
         "option --pairs nearest 0: K must be a whole number >= 1"},
        {"--sensors 40 --pairs nearest 40",
         "option --pairs nearest 40: K must be 1 to 39 (below the 40 sensors)"},
        {"--sensors 40 --pairs nearest x",
         "option --pairs nearest x: K must be a whole number >= 1"}}) {
    const CommandResult r = RunCommand(kCli + " bench " + arguments, dir);
    EXPECT_EQ(r.exit_code, 2) << arguments;
    EXPECT_EQ(r.err, "bodyschema: error: " + message + "\n") << arguments;
  }
}

// --pairs nearest K: the pairs kept, the lag search on them and their sparse
// map, and the memory, in the table and the last line.
TEST(BenchCli, NearestPairsAreCountedSearchedAndMapped) {
  TempDir dir;
  const CommandResult r =
      RunCommand(kCli + " bench --sensors 64 --pairs nearest 4 --seconds 0.05", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* row : {"candidate pairs (zero-lag r)", "lag search (SEM), pairs",
                          "mapping (sparse SMACOF)", "peak memory: "}) {
    EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
  }
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m,
                                std::regex("pairs: nearest 4 and 2 far per sensor: "
                                           "([0-9]+) ordered pairs")))
      << r.out;
  // each sensor's 4 and 2 far ones, each unordered pair once, both orders
  const int pairs = std::stoi(m[1]);
  EXPECT_LE(pairs, 2 * 64 * 6);
  EXPECT_GE(pairs, 64 * 4);
  EXPECT_NE(r.out.find("pairs " + m[1].str() + " lag_search_best"), std::string::npos);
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
