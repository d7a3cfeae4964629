// `bodyschema estimate` end to end: the real binary, its output and exit codes.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>

#include "bodyschema/io.hpp"
#include "support/recording_csv.hpp"
#include "support/run_command.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

using testing::CommandResult;
using testing::ReadFile;
using testing::RunCommand;
using testing::SummaryNumber;
using testing::TempDir;
using testing::WriteFile;

using testing::kCli;

std::string RecordingCsv(const Matrix& layout, const std::vector<double>& rows,
                         bool with_time = true) {
  return testing::RecordingCsv(testing::SensorNames(layout.rows), rows, with_time ? 0.064 : 0.0);
}

std::string TruthCsv(const Matrix& layout) {
  return testing::PositionsCsv(testing::SensorNames(layout.rows), layout);
}

class EstimateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    layout_ = testing::RandomLayout(10, 2, 4);
    WriteFile(dir_ / "rec.csv", RecordingCsv(layout_, testing::SweepRecording(layout_, 20000, 21)));
    WriteFile(dir_ / "truth.csv", TruthCsv(layout_));
  }
  CommandResult Run(const std::string& arguments) {
    return RunCommand(kCli + " " + arguments, dir_);
  }
  Matrix layout_;
  TempDir dir_;
};
// Whole 20,000-step estimates: ctest's label "long" (the sanitizers' suite
// leaves them out; the shorter estimates run the same code).
class EstimateCliLong : public EstimateCli {};

TEST_F(EstimateCliLong, RecoversTheSweptLayout) {
  const CommandResult r = Run("estimate " + dir_ / "rec.csv" + " --truth " + dir_ / "truth.csv" +
                              " -o " + dir_ / "out.csv" + " --history " + dir_ / "hist.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double relative = SummaryNumber(r.out, "relative error e_r \\(eq. 8\\)");
  const double procrustes = SummaryNumber(r.out, "procrustes error");
  std::cout << "end-to-end synthetic sweep (10 sensors, 20000 samples): e_r " << relative
            << ", procrustes " << procrustes << "\n";
  RecordProperty("relative_error", std::to_string(relative));
  RecordProperty("procrustes_error", std::to_string(procrustes));
  EXPECT_GE(procrustes, 0.0);
  EXPECT_LT(procrustes, 0.05);
  // e_r hangs on sensor 1, which sits near the centroid in this layout (0.24 of
  // an RMS radius of 0.65), so it amplifies errors; it is checked on a ring in
  // the core tests
  EXPECT_GT(relative, 0.0);
  EXPECT_NE(r.out.find("updates: 1977"), std::string::npos) << r.out;  // (20000 - 240) / 10 + 1
  EXPECT_NE(r.out.find("sensors never measured: none"), std::string::npos);

  // positions in the recording's order, and they score the same when re-read
  std::istringstream positions_text(ReadFile(dir_ / "out.csv"));
  const SensorPositions positions = ReadPositionsCsv(positions_text, "out.csv");
  ASSERT_EQ(positions.names.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(positions.names[i], "s" + std::to_string(i + 1));

  // history: a row every 100 updates, with the errors and 2 columns per sensor
  const std::string history = ReadFile(dir_ / "hist.csv");
  std::istringstream lines(history);
  std::string header, line, last;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("step,update,relative_error,procrustes_error,s1_x,s1_y,s2_x", 0), 0u);
  int rows = 0;
  while (std::getline(lines, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 19);
  EXPECT_EQ(last.rfind("19230,1900,", 0), 0u) << last;  // 240 + 1899 x 10
  EXPECT_EQ(history.find("nan"), std::string::npos);
}

// Taxel-like signals: twelve sensors on a line that a "finger" strokes
// along once every 600 samples, flat (zero) otherwise. The lag methods warn
// that they measured little and name the method that suits such signals,
// which then finds the line (a strip of sensors is one-dimensional: each
// has two neighbours); the swept recording gets no such warning.
TEST_F(EstimateCli, SignalsFlatMostOfTheTimeGetAWarningNamingTheSimilarityMethod) {
  const int n = 12, samples = 12000;
  std::vector<double> rows(static_cast<size_t>(samples) * n, 0.0);
  for (int t = 0; t < samples; ++t) {
    const int phase = t % 600;
    if (phase >= 120) continue;  // the finger is lifted
    const double finger = (t / 600 % 2 == 0 ? phase : 120 - phase) * (n - 1) / 120.0;
    for (int i = 0; i < n; ++i) {
      rows[static_cast<size_t>(t) * n + i] = std::max(0.0, 1.0 - std::abs(i - finger) / 1.5);
    }
  }
  Matrix line(n, 2);
  for (int i = 0; i < n; ++i) line(i, 0) = i;
  WriteFile(dir_ / "touch.csv", RecordingCsv(line, rows));
  WriteFile(dir_ / "touch_truth.csv", TruthCsv(line));
  const CommandResult paper = Run("estimate " + dir_ / "touch.csv" + " -o " + dir_ / "p.csv");
  ASSERT_EQ(paper.exit_code, 0) << paper.err;
  EXPECT_NE(paper.err.find(": a pair was measured in "), std::string::npos) << paper.err;
  EXPECT_NE(paper.err.find("--method similarity or fused suits signals that are flat most of the "
                           "time"),
            std::string::npos)
      << paper.err;
  // the fused method, whose similarity carries the pairs its lags miss, is not warned
  const CommandResult fused = Run("estimate " + dir_ / "touch.csv" + " --method fused");
  ASSERT_EQ(fused.exit_code, 0) << fused.err;
  EXPECT_EQ(fused.err.find("a pair was measured in"), std::string::npos) << fused.err;
  // its options name the graph of its similarity's geodesics: among 12
  // sensors, the fixed 8 (no mutual graph is local among so few)
  EXPECT_NE(fused.out.find(", neighbours 8\n"), std::string::npos) << fused.out;
  const CommandResult similarity = Run("estimate " + dir_ / "touch.csv" + " --truth " +
                                       dir_ / "touch_truth.csv" +
                                       " --method similarity --neighbours 2");
  ASSERT_EQ(similarity.exit_code, 0) << similarity.err;
  EXPECT_EQ(similarity.err, "");
  EXPECT_LT(SummaryNumber(similarity.out, "procrustes error"), 0.1) << similarity.out;
  EXPECT_NE(similarity.out.find(", neighbours 2\n"), std::string::npos) << similarity.out;
  const CommandResult swept = Run("estimate " + dir_ / "rec.csv" + " -o " + dir_ / "s.csv");
  EXPECT_EQ(swept.err.find("a pair was measured in"), std::string::npos) << swept.err;
}

// --pairs nearest K: named in the summary, kept in the saved state, and a
// resumed run's --pairs must be the state's.
TEST_F(EstimateCli, CandidatePairsAreNamedSavedAndHeldToOnResume) {
  const std::string head = "estimate " + dir_ / "rec.csv" + " --truth " + dir_ / "truth.csv";
  const CommandResult all = Run(head);
  const CommandResult nearest = Run(head + " --pairs nearest 4 --save-state " + dir_ / "s.state");
  ASSERT_EQ(nearest.exit_code, 0) << nearest.err;
  EXPECT_NE(nearest.out.find(", dim 2, pairs nearest 4, mapper sparse-smacof\n"), std::string::npos)
      << nearest.out;
  EXPECT_EQ(all.out.find("pairs nearest"), std::string::npos);
  // fewer pairs searched, and the map is still the layout (random places: about
  // 0.9; here all pairs give 0.017, nearest 4 0.050)
  EXPECT_LT(SummaryNumber(nearest.out, "procrustes error"), 0.1) << nearest.out;
  const CommandResult again =
      Run("estimate " + dir_ / "rec.csv" + " --resume " + dir_ / "s.state" + " --pairs all");
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_EQ(again.err, "bodyschema: error: option --pairs all: the state in " + dir_ / "s.state" +
                           " has nearest 4\n");
  EXPECT_EQ(
      Run("estimate " + dir_ / "rec.csv" + " --resume " + dir_ / "s.state" + " --pairs nearest 4")
          .exit_code,
      0);
}

TEST_F(EstimateCli, TheRobustMethodSaysWhenEveryPairWasMeasuredTooRarely) {
  // a finger over a strip of 12 taxels, down 5% of the time: the robust
  // method's windows (3w + 6T) are flat in most updates
  const int n = 12, samples = 12000;
  std::vector<double> rows(static_cast<size_t>(samples) * n, 0.0);
  for (int t = 0; t < samples; ++t) {
    const int phase = t % 1200;
    if (phase >= 60) continue;
    const double finger = phase * (n - 1) / 60.0;
    for (int i = 0; i < n; ++i) {
      rows[static_cast<size_t>(t) * n + i] = std::max(0.0, 1.0 - std::abs(i - finger) / 1.5);
    }
  }
  Matrix line(n, 2);
  for (int i = 0; i < n; ++i) line(i, 0) = i;
  WriteFile(dir_ / "rare.csv", RecordingCsv(line, rows));
  const CommandResult robust = Run("estimate " + dir_ / "rare.csv" + " --method robust");
  EXPECT_EQ(robust.exit_code, 1);
  EXPECT_NE(robust.err.find(": no pair of sensors was measured in a fifth of the updates, the "
                            "robust method's least"),
            std::string::npos)
      << robust.err;
  EXPECT_NE(robust.err.find("--method similarity or fused suits signals"), std::string::npos);
  const CommandResult fused = Run("estimate " + dir_ / "rare.csv" + " --method fused");
  EXPECT_EQ(fused.exit_code, 0) << fused.err;
}

TEST_F(EstimateCliLong, SameInputGivesByteIdenticalOutputAndStdinWorks) {
  ASSERT_EQ(Run("estimate " + dir_ / "rec.csv" + " -o " + dir_ / "a.csv").exit_code, 0);
  ASSERT_EQ(Run("estimate " + dir_ / "rec.csv" + " -o " + dir_ / "b.csv").exit_code, 0);
  const CommandResult piped =
      RunCommand("cat " + dir_ / "rec.csv" + " | " + kCli + " estimate - -o -", dir_);
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  const std::string a = ReadFile(dir_ / "a.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, ReadFile(dir_ / "b.csv"));
  EXPECT_EQ(piped.out, a);  // summary went to stderr
  EXPECT_NE(piped.err.find("recording: <stdin>"), std::string::npos);
}

TEST_F(EstimateCliLong, ExplicitOptionsOverrideThePreset) {
  const CommandResult r = Run("estimate " + dir_ / "rec.csv" + " --preset quadruped --dim 2 "
                              "--window 50");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("options: window 50, max-lag 200, stride 10, rate 0.001, dim 2"),
            std::string::npos)
      << r.out;
}

// --learning-rate is lambda's name; --rate, its old one, still means it.
TEST_F(EstimateCli, LearningRateAndItsOldNameRateAreOneOption) {
  const CommandResult named = Run("estimate " + dir_ / "rec.csv" + " --learning-rate 0.01");
  const CommandResult old = Run("estimate " + dir_ / "rec.csv" + " --rate 0.01");
  ASSERT_EQ(named.exit_code, 0) << named.err;
  EXPECT_EQ(named.out, old.out);
  EXPECT_NE(named.out.find(", rate 0.01,"), std::string::npos) << named.out;
  const CommandResult both = Run("estimate " + dir_ / "rec.csv" + " --learning-rate 0.01 --rate 0.02");
  EXPECT_NE(both.exit_code, 0);
}

// A typo gets the name it meant: a command, an option, a choice.
TEST_F(EstimateCli, ATypoIsNamedWithTheNearestValidName) {
  const std::string rec = dir_ / "rec.csv";
  const std::pair<std::string, std::string> cases[] = {
      {"",
       "a command is needed: estimate, bench, simulate and experiment (bodyschema --help "
       "says more)"},
      {"estimat " + rec,
       "unknown command 'estimat' (did you mean 'estimate'?); the commands are "
       "estimate, bench, simulate and experiment"},
      {"estimate " + rec + " --windw 30",
       "option --windw: estimate has no such option (did you "
       "mean '--window'?); bodyschema estimate --help lists them"},
      {"estimate " + rec + " --max_lag=30",
       "option --max_lag: estimate has no such option (did "
       "you mean '--max-lag'?); bodyschema estimate --help "
       "lists them"},
      {"estimate " + rec + " --method robst",
       "option --method robst: must be paper, robust, similarity or fused "
       "(did you mean 'robust'?)"},
      {"estimate " + rec + " --backend fftw",
       "option --backend fftw: must be auto, direct, "
       "float32, fft or reference (did you mean 'fft'?)"},
  };
  for (const auto& [arguments, message] : cases) {
    const CommandResult r = Run(arguments);
    EXPECT_EQ(r.exit_code, 2) << arguments;
    std::string expected = message;
    // without the simulator there are two commands
    if (!testing::CliHasSimulator() &&
        expected.find("estimate, bench, simulate and experiment") != std::string::npos) {
      expected.replace(expected.find("estimate, bench, simulate and experiment"),
                       std::string("estimate, bench, simulate and experiment").size(),
                       "estimate and bench");
    }
    EXPECT_EQ(r.err, "bodyschema: error: " + expected + "\n") << arguments;
  }
}

// The time column by another name, none at all, and what a wrong guess or
// dropped rows look like: warnings that say what to do, never silence.
// The summary says how the lag searches went, --diagnostics says it as JSON,
// and a lag range too short for the motion gets a warning with its remedy,
// in both.
TEST_F(EstimateCli, DiagnosticsSayHowTheLagsWentAndWarnWhenTheRangeIsShort) {
  const std::string rec = dir_ / "rec.csv";
  CommandResult r = Run("estimate " + rec + " --diagnostics " + dir_ / "d.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("lags: measured in 100% of the pair updates; of those "), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("diagnostics written to " + dir_ / "d.json"), std::string::npos);
  EXPECT_EQ(r.err, "");
  std::string json = ReadFile(dir_ / "d.json");
  for (const char* field : {"\"recording\": ", "\"sensors\": 10,", "\"method\": \"paper\"",
                            "\"time_scale\": {\"window\": 60, \"max_lag\": 90",
                            "\"lags\": {\"updates\": ", "\"measured_share\": 1,",
                            "\"map_stress\": ", "\"status\": \"ok\"", "\"unmeasured_sensors\": []",
                            "\"unknown_pair_count\": 0", "\"unknown_pairs\": []",
                            "\"pairs\": \"all\"", "\"warnings\": []"}) {
    EXPECT_NE(json.find(field), std::string::npos) << field << " in " << json;
  }
  // the stress is the map's against what it was given, whatever the scale
  ASSERT_EQ(Run("estimate " + rec + " --known-distance s1,s2,5 --diagnostics " + dir_ / "k.json")
                .exit_code, 0);
  auto stress_of = [](const std::string& text) {
    const size_t at = text.find("\"map_stress\": ");
    return at == std::string::npos ? std::string("missing") : text.substr(at, text.find(',', at) - at);
  };
  EXPECT_EQ(stress_of(ReadFile(dir_ / "k.json")), stress_of(json));
  // a lag range of 2 samples for lags of up to tens
  r = Run("estimate " + rec + " --max-lag 2 --diagnostics " + dir_ / "short.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string sentence = "of the measured lags sat on the edge of the lag range (max-lag 2)";
  EXPECT_NE(r.err.find("warning: " + rec + ": "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(sentence), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("give a larger --max-lag (and --window), or --method robust"),
            std::string::npos) << r.err;
  json = ReadFile(dir_ / "short.json");
  EXPECT_NE(json.find("\"warnings\": [\n    \""), std::string::npos) << json;
  EXPECT_NE(json.find(sentence), std::string::npos) << json;
  // a resumed run counts its own updates, and says so
  const std::string head = dir_ / "head.csv";
  std::istringstream lines(ReadFile(rec));
  std::string text, line;
  for (int k = 0; k < 2001 && std::getline(lines, line); ++k) text += line + "\n";
  WriteFile(head, text);
  ASSERT_EQ(Run("estimate " + head + " --save-state " + dir_ / "s.bin").exit_code, 0);
  r = Run("estimate " + rec + " --resume " + dir_ / "s.bin");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(" updates of this run)"), std::string::npos) << r.out;
  // --verbose: more lines; a dead sensor's pairs are unknown, and it is the least measured
  std::istringstream rows(ReadFile(rec));
  std::string with_dead;
  for (bool header = true; std::getline(rows, line); header = false) {
    with_dead += line + (header ? ",dead\n" : ",1\n");
  }
  WriteFile(dir_ / "dead.csv", with_dead);
  r = Run("estimate " + dir_ / "dead.csv" + " --verbose");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* expected :
       {"\ntime scale used: window 60, max-lag 90\n", "\nmap stress (Kruskal's stress-1): ",
        "\nunknown pairs: 10 (s1-dead, s2-dead, s3-dead, ", "s10-dead)\n",
        "\nleast measured sensors: dead 0%, s1 "}) {
    EXPECT_NE(r.out.find(expected), std::string::npos) << expected << " in " << r.out;
  }
  // events have no lag search
  WriteFile(dir_ / "ev.csv", "a,b,c\n0,1,2\n");
  r = Run("estimate " + dir_ / "ev.csv" + " --format arrivals --diagnostics " + dir_ / "e.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "bodyschema: error: option --diagnostics: only for recordings, not with "
                   "--format arrivals\n");
  r = Run("estimate " + dir_ / "ev.csv" + " --format arrivals --verbose");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "bodyschema: error: option --verbose: only for recordings, not with "
                   "--format arrivals\n");
}

TEST_F(EstimateCli, TheTimeColumnIsNamedCheckedAndReported) {
  const std::vector<double> rows = testing::SweepRecording(layout_, 3000, 21);
  const std::string csv = RecordingCsv(layout_, rows);
  WriteFile(dir_ / "t.csv", csv);
  WriteFile(dir_ / "stamp.csv", "timestamp" + csv.substr(1));
  WriteFile(dir_ / "clock.csv", "clock" + csv.substr(1));
  std::string dropped;  // the rows of lines 1001 to 1010 gone
  std::istringstream lines(csv);
  int number = 0;
  for (std::string line; std::getline(lines, line);) {
    if (++number < 1001 || number > 1010) dropped += line + "\n";
  }
  WriteFile(dir_ / "dropped.csv", dropped);

  const CommandResult plain = Run("estimate " + dir_ / "t.csv" + " -o " + dir_ / "p.csv");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(plain.err, "");
  EXPECT_NE(plain.out.find("sample period: 0.064 (the median step of the time column 't')\n"),
            std::string::npos) << plain.out;
  // a time by another name is a sensor unless named, and the user is told
  const CommandResult stamp = Run("estimate " + dir_ / "stamp.csv");
  EXPECT_EQ(stamp.err, "warning: " + dir_ / "stamp.csv" +
                           ": column 'timestamp' is named like a time but is read as a sensor: if "
                           "it is the time, give --time-column timestamp\n");
  EXPECT_NE(stamp.out.find("(11 sensors, 3000 samples)"), std::string::npos);
  const CommandResult named = Run("estimate " + dir_ / "stamp.csv" +
                                  " --time-column timestamp -o " + dir_ / "named.csv");
  ASSERT_EQ(named.exit_code, 0) << named.err;
  EXPECT_EQ(ReadFile(dir_ / "named.csv"), ReadFile(dir_ / "p.csv"));
  const CommandResult clock = Run("estimate " + dir_ / "clock.csv");
  EXPECT_EQ(clock.err, "warning: " + dir_ / "clock.csv" +
                           ": column 'clock' only increases, as a time does; it is read as a "
                           "sensor: if it is the time, give --time-column clock\n");
  // dropped rows: the step changes there
  const CommandResult gap = Run("estimate " + dir_ / "dropped.csv");
  EXPECT_EQ(gap.exit_code, 0);
  EXPECT_EQ(gap.err, "warning: " + dir_ / "dropped.csv" +
                         ": the time column's step is 0.064 but is far from it at 1 row (line "
                         "1001: 0.704): rows may be missing, and the estimator takes the rows as "
                         "equally spaced\n");
  // no time column at all
  const CommandResult none = Run("estimate " + dir_ / "t.csv" + " --no-time-column");
  EXPECT_NE(none.out.find("(11 sensors, 3000 samples)"), std::string::npos);
  EXPECT_EQ(none.out.find("sample period"), std::string::npos);
  const CommandResult missing = Run("estimate " + dir_ / "t.csv" + " --time-column T");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.err, "bodyschema: error: " + dir_ / "t.csv" +
                             ":1: no column named 'T' for the time (--time-column) (did you "
                             "mean 't'?)\n");
  const CommandResult both = Run("estimate " + dir_ / "t.csv" + " --time-column t --no-time-column");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_EQ(both.err, "bodyschema: error: option --no-time-column: not with --time-column t\n");
}

TEST_F(EstimateCli, ASampleRateTimesTheRowsOfARecordingWithoutATimeColumn) {
  // the sensors and a turn-rate column; rows at 64 Hz (k / 64 s is exact in a CSV)
  const std::vector<double> sweep = testing::SweepRecording(layout_, 2000, 21);
  std::vector<std::string> names = testing::SensorNames(layout_.rows);
  names.push_back("turn_rate");
  std::vector<double> rows;
  for (size_t k = 0; k < 2000; ++k) {
    rows.insert(rows.end(), sweep.begin() + k * 10, sweep.begin() + (k + 1) * 10);
    rows.push_back(0.3 + 0.1 * std::sin(0.01 * static_cast<double>(k)));
  }
  WriteFile(dir_ / "timed.csv", testing::RecordingCsv(names, rows, 1.0 / 64));
  WriteFile(dir_ / "untimed.csv", testing::RecordingCsv(names, rows, 0.0));
  const std::string ego = " --method robust --ego-turn-rate turn_rate -o ";
  ASSERT_EQ(Run("estimate " + dir_ / "timed.csv" + ego + dir_ / "timed_p.csv").exit_code, 0);
  const CommandResult rated =
      Run("estimate " + dir_ / "untimed.csv" + " --sample-rate 64" + ego + dir_ / "rated_p.csv");
  ASSERT_EQ(rated.exit_code, 0) << rated.err;
  EXPECT_NE(rated.out.find("sample period: 0.015625 (1 / --sample-rate 64)\n"), std::string::npos)
      << rated.out;
  // the same turns, so the same bits as with the time column
  EXPECT_EQ(ReadFile(dir_ / "rated_p.csv"), ReadFile(dir_ / "timed_p.csv"));
  // and resumed, the rows go on at the rate from where the saved run stopped
  WriteFile(dir_ / "head.csv", testing::RecordingCsv(names, rows, 0.0, 9, 0, 1000));
  WriteFile(dir_ / "tail.csv", testing::RecordingCsv(names, rows, 0.0, 9, 1000));
  ASSERT_EQ(Run("estimate " + dir_ / "head.csv" + " --sample-rate 64 --save-state " +
                dir_ / "s.bin" + ego + dir_ / "head_p.csv")
                .exit_code,
            0);
  ASSERT_EQ(Run("estimate " + dir_ / "tail.csv" + " --sample-rate 64 --resume " + dir_ / "s.bin" +
                " --ego-turn-rate turn_rate -o " + dir_ / "resumed_p.csv")
                .exit_code,
            0);
  EXPECT_EQ(ReadFile(dir_ / "resumed_p.csv"), ReadFile(dir_ / "timed_p.csv"));
  const struct {
    std::string args, error;
    int exit_code;
  } cases[] = {
      {dir_ / "untimed.csv" + ego + dir_ / "x.csv",
       "option --ego-turn-rate turn_rate: " + dir_ / "untimed.csv" +
           " has no time column (t or time) to turn the rate into angles; give one, or "
           "--sample-rate",
       2},
      {dir_ / "timed.csv" + " --sample-rate 64",
       "option --sample-rate: " + dir_ / "timed.csv" +
           " has a time column ('t'), whose steps give the rate (--no-time-column reads it as a "
           "sensor)",
       2},
      {dir_ / "untimed.csv" + " --sample-rate 0",
       "option --sample-rate 0: must be a number > 0 (Hz)", 2},
      {dir_ / "untimed.csv" + " --format arrivals --sample-rate 64",
       "option --sample-rate: only for recordings, not with --format arrivals", 2},
  };
  for (const auto& c : cases) {
    const CommandResult r = Run("estimate " + c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args;
    EXPECT_EQ(r.err, "bodyschema: error: " + c.error + "\n") << c.args;
  }
}

TEST_F(EstimateCli, ReferenceBackendAgreesWithTheDirectOne) {
  // a shorter recording: the reference backend is ~9x slower
  const Matrix layout = testing::RandomLayout(6, 2, 5);
  WriteFile(dir_ / "short.csv", RecordingCsv(layout, testing::SweepRecording(layout, 2000, 3)));
  ASSERT_EQ(Run("estimate " + dir_ / "short.csv" + " -o " + dir_ / "direct.csv").exit_code, 0);
  const CommandResult r =
      Run("estimate " + dir_ / "short.csv" + " --backend reference -o " + dir_ / "reference.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream a(ReadFile(dir_ / "direct.csv")), b(ReadFile(dir_ / "reference.csv"));
  const Matrix direct = ReadPositionsCsv(a, "direct.csv").positions;
  const Matrix reference = ReadPositionsCsv(b, "reference.csv").positions;
  ASSERT_EQ(direct.data.size(), reference.data.size());
  for (size_t k = 0; k < direct.data.size(); ++k) {
    EXPECT_NEAR(direct.data[k], reference.data[k], 1e-6 * (1 + std::abs(reference.data[k])));
  }
}

TEST_F(EstimateCli, ManyDeadChannelsAreOneWarning) {
  std::vector<double> rows = testing::SweepRecording(layout_, 3000, 2);
  for (size_t t = 0; t < rows.size() / 10; ++t) {
    for (size_t s = 2; s < 9; ++s) rows[t * 10 + s] = 0.0;  // s3 .. s9 dead
  }
  WriteFile(dir_ / "dead.csv", RecordingCsv(layout_, rows));
  const CommandResult r = Run("estimate " + dir_ / "dead.csv" + " -o " + dir_ / "out.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: 7 sensors never got a measurement (their signals are flat): s3, "
                       "s4, s5, s6, s7, and 2 more (the summary lists them)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("warning: sensor '"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("sensors never measured: s3, s4, s5, s6, s7, s8, s9"), std::string::npos);
}

// Thousands of untouched taxels: the summary names the first 20, and
// --diagnostics every one.
TEST_F(EstimateCli, ASkinOfDeadTaxelsNamesTwentyInTheSummary) {
  const Matrix layout = testing::RandomLayout(60, 2, 6);
  std::vector<double> rows = testing::SweepRecording(layout, 1200, 3);
  for (size_t t = 0; t < rows.size() / 60; ++t) {
    for (size_t s = 5; s < 60; ++s) rows[t * 60 + s] = 0.0;  // s6 .. s60 dead
  }
  WriteFile(dir_ / "skin.csv", RecordingCsv(layout, rows));
  const CommandResult r =
      Run("estimate " + dir_ / "skin.csv" + " --dim 2 --diagnostics " + dir_ / "d.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: 55 sensors never got a measurement (their signals are flat): s6, "
                       "s7, s8, s9, s10, and 50 more (--diagnostics lists them)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("sensors never measured: s6, s7, s8, s9, s10, s11, s12, s13, s14, s15, "
                       "s16, s17, s18, s19, s20, s21, s22, s23, s24, s25, and 35 more "
                       "(--diagnostics lists them all)\n"),
            std::string::npos)
      << r.out;
  const std::string json = ReadFile(dir_ / "d.json");
  EXPECT_NE(json.find("\"s60\""), std::string::npos);
  // 1,485 pairs of two dead taxels and 275 of a dead and a live one: the
  // count, and the first 1,000 listed
  EXPECT_NE(json.find("\"unknown_pair_count\": 1760,"), std::string::npos);
  const size_t list = json.find("\"unknown_pairs\": [");
  ASSERT_NE(list, std::string::npos);
  const std::string pairs = json.substr(list, json.find("]],", list) - list);
  size_t listed = 1;
  for (size_t at = pairs.find("], ["); at != std::string::npos; at = pairs.find("], [", at + 1)) {
    ++listed;
  }
  EXPECT_EQ(listed, 1000u);
}

TEST_F(EstimateCli, DeadChannelWarnsAndStaysFinite) {
  std::vector<double> rows = testing::SweepRecording(layout_, 3000, 2);
  for (size_t t = 0; t < rows.size() / 10; ++t) rows[t * 10 + 3] = 0.0;
  WriteFile(dir_ / "dead.csv", RecordingCsv(layout_, rows));
  const CommandResult r = Run("estimate " + dir_ / "dead.csv" + " --truth " + dir_ / "truth.csv" +
                              " -o " + dir_ / "out.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: sensor 's4' never got a measurement"), std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("sensors never measured: s4"), std::string::npos);
  EXPECT_NE(r.out.find("(errors over 9 of 10 sensors)"), std::string::npos);
  const std::string out = ReadFile(dir_ / "out.csv");
  EXPECT_EQ(out.find("nan"), std::string::npos);
  EXPECT_NE(out.find("s4,0,0\n"), std::string::npos) << out;
}

TEST_F(EstimateCli, HelpExplainsOptionsWithUnits) {
  const CommandResult top = Run("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("estimate"), std::string::npos);
  const CommandResult r = Run("estimate --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* text : {"--preset", "--window", "samples", "--max-lag", "--stride", "--rate",
                           "--learning-rate", "--dim", "--truth", "--history", "--history-every", "-o"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
  }
}

struct BadInput {
  std::string name;
  std::string file_text;  // written as bad.csv when not empty
  std::string arguments;  // $D is the temp dir
  int exit_code;
  std::string message;    // expected on stderr ($D replaced)
};

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

std::string Substitute(std::string text, const std::string& dir) {
  for (size_t at; (at = text.find("$D")) != std::string::npos;) text.replace(at, 2, dir);
  return text;
}

class EstimateCliBadInput : public EstimateCli, public ::testing::WithParamInterface<BadInput> {};

TEST_P(EstimateCliBadInput, OneLineErrorAndNonZeroExit) {
  const BadInput& c = GetParam();
  if (!c.file_text.empty()) WriteFile(dir_ / "bad.csv", c.file_text);
  const std::string dir = dir_.path().string();
  const CommandResult r = Run(Substitute(c.arguments, dir));
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  const std::string expected = "bodyschema: error: " + Substitute(c.message, dir);
  EXPECT_EQ(r.err.substr(0, expected.size()), expected) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.out, "");
}

// every signal flat but one: no pair is ever measured
std::string FlatRecording(int samples) {
  std::ostringstream out;
  out << "t,a,b,c\n";
  for (int t = 0; t < samples; ++t) out << t << ",0.5," << t % 5 << ",0.5\n";
  return out.str();
}

std::string ShortRecording(int samples) {
  std::ostringstream out;
  out << "t,a,b,c\n";
  for (int t = 0; t < samples; ++t) out << t << "," << t % 7 << "," << t % 5 << "," << t % 3 << "\n";
  return out.str();
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, EstimateCliBadInput,
    ::testing::Values(
        BadInput{"MissingFile", "", "estimate $D/nope.csv", 1, "$D/nope.csv: cannot open file"},
        BadInput{"EmptyFile", "\n", "estimate $D/bad.csv", 1, "$D/bad.csv: empty file"},
        BadInput{"HeaderOnly", "t,a,b\n", "estimate $D/bad.csv", 1, "$D/bad.csv:1: header only"},
        // --dim 1: two sensors pass the sensor count, checked before a streamed second row
        BadInput{"TooFewCells", "t,a,b\n0,1,2\n1,2\n", "estimate $D/bad.csv --dim 1", 1,
                 "$D/bad.csv:3: too few cells: 2 where the header has 3"},
        BadInput{"TooManyCells", "t,a,b\n0,1,2,3\n", "estimate $D/bad.csv", 1,
                 "$D/bad.csv:2: too many cells"},
        BadInput{"NonNumeric", "t,a,b\n0,1,2\n1,2,abc\n", "estimate $D/bad.csv --dim 1", 1,
                 "$D/bad.csv:3:3: 'abc' is not a number (sensor b)"},
        BadInput{"NaN", "t,a,b\n0,NaN,2\n", "estimate $D/bad.csv", 1,
                 "$D/bad.csv:2:2: 'NaN' is NaN or infinite"},
        BadInput{"Inf", "t,a,b\n0,1,inf\n", "estimate $D/bad.csv", 1,
                 "$D/bad.csv:2:3: 'inf' is NaN or infinite"},
        BadInput{"DuplicateNames", "t,a,b,a\n0,1,2,3\n", "estimate $D/bad.csv", 1,
                 "$D/bad.csv:1:4: duplicate sensor name 'a'"},
        BadInput{"TooFewSamples", ShortRecording(239), "estimate $D/bad.csv", 1,
                 "$D/bad.csv: 239 samples, but window 60 + 2 x max-lag 90 needs at least 240"},
        BadInput{"TooFewSensors", ShortRecording(300), "estimate $D/bad.csv --dim 3", 1,
                 "$D/bad.csv: 3 sensors are too few for dim 3 (need at least 4)"},
        BadInput{"Window", "", "estimate $D/rec.csv --window 1", 2,
                 "option --window: window 1 must be >= 2"},
        BadInput{"MaxLag", "", "estimate $D/rec.csv --max-lag -3", 2,
                 "option --max-lag: max_lag -3 must be >= 0"},
        BadInput{"Stride", "", "estimate $D/rec.csv --stride 0", 2,
                 "option --stride: stride 0 must be >= 1"},
        BadInput{"RateZero", "", "estimate $D/rec.csv --rate 0", 2,
                 "option --learning-rate: rate 0 must satisfy 0 < rate <= 1"},
        BadInput{"RateAboveOne", "", "estimate $D/rec.csv --rate 1.5", 2,
                 "option --learning-rate: rate 1.5 must satisfy 0 < rate <= 1"},
        BadInput{"Dim", "", "estimate $D/rec.csv --dim 4", 2,
                 "option --dim: dim 4 must be 1, 2 or 3"},
        BadInput{"Preset", "", "estimate $D/rec.csv --preset aibo", 2,
                 "option --preset aibo: must be khepera or quadruped"},
        BadInput{"HistoryEvery", "", "estimate $D/rec.csv --history-every 0", 2,
                 "option --history-every 0: must be >= 1"},
        BadInput{"Backend", "", "estimate $D/rec.csv --backend fftw", 2,
                 "option --backend fftw: must be auto, direct, float32, fft or reference"},
        BadInput{"Mapper", "", "estimate $D/rec.csv --mapper smacof", 2,
                 "option --mapper smacof: must be default, classical-mds, landmark-mds, "
                 "weighted-smacof, sparse-smacof, isomap or nonmetric-smacof"},
        BadInput{"PairsNearestAsManyAsTheSensors", "", "estimate $D/rec.csv --pairs nearest 10", 2,
                 "option --pairs: nearest pairs 10: K must be 1 to 9 (below the 10 sensors)"},
        BadInput{"PairsNearestZero", "", "estimate $D/rec.csv --pairs nearest 0", 2,
                 "option --pairs nearest 0: K must be a whole number >= 1"},
        BadInput{"PairsUnknown", "", "estimate $D/rec.csv --pairs some", 2,
                 "option --pairs some: must be all, auto or nearest K"},
        BadInput{"Method", "", "estimate $D/rec.csv --method fast", 2,
                 "option --method fast: must be paper, robust, similarity or fused"},
        BadInput{"NeighboursAsManyAsTheSensors", "",
                 "estimate $D/rec.csv --method similarity --neighbours 10", 2,
                 "option --neighbours: neighbours 10 must be below the 10 sensors"},
        BadInput{"NeighboursWithoutIsomap", "", "estimate $D/rec.csv --neighbours 3", 2,
                 "option --neighbours: neighbours needs the isomap mapper (mapper classical-mds "
                 "links every pair)"},
        BadInput{"SmoothingWithoutTheSimilarityMethod", "", "estimate $D/rec.csv --smoothing 3", 2,
                 "option --smoothing: smoothing needs the similarity or the fused method"},
        BadInput{"SmoothingLongerThanTheBuffer", "",
                 "estimate $D/rec.csv --method similarity --smoothing 241", 2,
                 "option --smoothing: smoothing 241 must be 1..240 (the buffer's length; 0: the "
                 "method's own)"},
        BadInput{"NoPairEverMeasured", FlatRecording(600), "estimate $D/bad.csv --dim 1", 1,
                 "$D/bad.csv: no pair of sensors was ever measured"},
        BadInput{"NoPairEverMeasuredBySimilarity", FlatRecording(600),
                 "estimate $D/bad.csv --dim 1 --method similarity", 1,
                 "$D/bad.csv: no pair of sensors was ever measured"},
        BadInput{"NoPairEverMeasuredByFused", FlatRecording(800),
                 "estimate $D/bad.csv --dim 1 --method fused", 1,
                 "$D/bad.csv: no pair of sensors was ever measured"},
        BadInput{"FusedWithAnotherMapper", "", "estimate $D/rec.csv --method fused --mapper isomap",
                 2,
                 "option --mapper: mapper isomap: the fused method maps its cues together with "
                 "nonmetric-smacof"},
        BadInput{"FollowChanges", "", "estimate $D/rec.csv --method robust --follow-changes maybe",
                 2, "option --follow-changes maybe: must be on or off"},
        BadInput{
            "FollowChangesNeedsRobust", "", "estimate $D/rec.csv --follow-changes off", 2,
            "option --follow-changes off: needs --method robust or fused (the paper's method never "
            "adapts)"},
        BadInput{"NumPartsZero", "", "estimate $D/rec.csv --num-parts 0", 2,
                 "option --num-parts 0: must be >= 1"},
        BadInput{"NumPartsAboveTheSensors", "", "estimate $D/rec.csv --num-parts 11", 2,
                 "option --num-parts 11: must be at most 10 (the sensors of $D/rec.csv)"},
        BadInput{"PartsAsJson", "", "estimate $D/rec.csv --parts $D/p.csv -o $D/pos.json", 2,
                 "option -o $D/pos.json: with body parts the positions come per part, as CSV "
                 "(sensor,x,y[,z],part) only"},
        BadInput{"EgoColumnMissing", "", "estimate $D/rec.csv --method robust --ego-turn-rate yaw",
                 2, "option --ego-turn-rate yaw: $D/rec.csv has no column 'yaw'"},
        BadInput{"EgoNeedsRobust", "", "estimate $D/rec.csv --ego-turn-rate s3", 2,
                 "option --ego-turn-rate s3: needs --method robust"},
        BadInput{"EgoNeedsTime", "a,b,c\n1,2,3\n",
                 "estimate $D/bad.csv --method robust "
                 "--ego-turn-rate c",
                 2,
                 "option --ego-turn-rate c: $D/bad.csv has no time column (t or time) to turn the "
                 "rate into angles"},
        BadInput{"RobustTooFewSamples", ShortRecording(719), "estimate $D/bad.csv --method robust",
                 1,
                 "$D/bad.csv: 719 samples, but the robust method's 3 x window 60 + 6 x max-lag "
                 "90 needs at least 720"},
        BadInput{"NotAnInteger", "", "estimate $D/rec.csv --window ten", 2,
                 "option --window ten: not an integer in -2147483648..2147483647"},
        BadInput{"TruthMissingSensor", "sensor,x,y\ns1,0,0\ns2,1,0\n",
                 "estimate $D/rec.csv --truth $D/bad.csv", 1,
                 "$D/bad.csv: sensor 's3' of the recording is missing"},
        BadInput{"TruthUnknownSensor",
                 "sensor,x,y\ns1,0,0\ns2,1,0\ns3,0,1\ns4,1,1\ns5,2,2\ns6,3,3\ns7,4,4\n"
                 "s8,5,5\ns9,6,6\ns10,7,7\nelbow,9,9\n",
                 "estimate $D/rec.csv --truth $D/bad.csv", 1,
                 "$D/bad.csv:12:1: sensor 'elbow' is not in the recording"},
        BadInput{"TruthAllAtOnePoint",
                 "sensor,x,y\ns1,1,2\ns2,1,2\ns3,1,2\ns4,1,2\ns5,1,2\ns6,1,2\ns7,1,2\n"
                 "s8,1,2\ns9,1,2\ns10,1,2\n",
                 "estimate $D/rec.csv --truth $D/bad.csv", 1,
                 "$D/bad.csv: all sensors at the same position"}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace bodyschema
