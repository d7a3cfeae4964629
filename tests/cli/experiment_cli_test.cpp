// `bodyschema experiment` on a reduced run: every file, the right columns,
// errors equal to `estimate --truth` on the same recording, and independent
// of --jobs.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <sstream>

#include "support/run_command.hpp"

namespace bodyschema {
namespace {

using testing::CommandResult;
using testing::ReadFile;
using testing::RunCommand;
using testing::TempDir;

using testing::kCli;
constexpr int kSteps = 600;  // the quadruped needs w + 2T = 480 before its first update

using testing::Lines;

// One shared reduced experiment (2 runs of every condition) for the tests.
class ReducedExperiment : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    result_ = new CommandResult(RunCommand(kCli + " experiment all --runs 2 --steps " +
                                               std::to_string(kSteps) +
                                               " --method paper --jobs 2 --out " +
                                               *dir_ / "report",
                                           *dir_));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete dir_;
  }
  static std::string File(const std::string& name) { return ReadFile(*dir_ / ("report/" + name)); }
  static TempDir* dir_;
  static CommandResult* result_;
};
TempDir* ReducedExperiment::dir_ = nullptr;
CommandResult* ReducedExperiment::result_ = nullptr;

TEST_F(ReducedExperiment, WritesEveryFile) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  EXPECT_NE(result_->out.find("report.html"), std::string::npos);
  for (const char* figure : {"fig5", "fig6", "fig7", "fig8", "fig9"}) {
    const std::string png = File(std::string(figure) + ".png");
    ASSERT_GT(png.size(), 20000u) << figure;  // a drawn figure, not an empty canvas
    EXPECT_EQ(png.substr(1, 3), "PNG") << figure;
    const std::string svg = File(std::string(figure) + ".svg");
    EXPECT_NE(svg.find("<svg"), std::string::npos) << figure;
    EXPECT_TRUE(svg.find("steps (") != std::string::npos || svg.find("(mm") != std::string::npos)
        << figure << ": axes without units";
  }
  // figures carry their labelled axes and legends
  EXPECT_NE(File("fig6.svg").find("relative error e"), std::string::npos);
  EXPECT_NE(File("fig6.svg").find("(a) rotation"), std::string::npos);
  EXPECT_NE(File("fig6.svg").find("following"), std::string::npos);
  EXPECT_NE(File("fig7.svg").find("(d) quadruped walking"), std::string::npos);
  EXPECT_NE(File("fig8.svg").find("side view"), std::string::npos);
  EXPECT_NE(File("fig5.svg").find("estimated (x)"), std::string::npos);
  EXPECT_NE(File("fig9.svg").find("part 2"), std::string::npos);  // the turret found
  EXPECT_NE(File("fig9.svg").find("quadruped, torso and head"), std::string::npos);
}

TEST_F(ReducedExperiment, TheBodyPartsTableHasEveryConditionAndTheTwoPartRobots) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  EXPECT_NE(result_->out.find("and 6 of the two-part robots for body parts"), std::string::npos)
      << result_->out;
  const std::string md = File("report.md");
  for (const char* row : {"| (a) rotation | paper | 1 | 2 | 1 part: 2 | 1 (1 .. 1) |",
                          "| Khepera with a turret | paper | 2 | 2 | 2 parts: 2 | 1 (1 .. 1) |",
                          "| Khepera with a scanning turret | paper | 2 | 2 |",
                          "| quadruped, torso and head | paper | 2 | 2 |"}) {
    EXPECT_NE(md.find(row), std::string::npos) << row;
  }
  // the two-part robots are not among Figs. 5-8's conditions
  EXPECT_EQ(File("errors.csv").find("turret"), std::string::npos);
}

TEST_F(ReducedExperiment, ErrorsCsvHasARowPerConditionRunAndErrorStep) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const std::vector<std::string> lines = Lines(File("errors.csv"));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "condition,run,step,e_r,procrustes");
  const int rows_per_run = kSteps / 100 + 1;
  ASSERT_EQ(lines.size(), 1u + 5 * 2 * rows_per_run);
  const std::regex row("(rotate|random|avoid|follow|quadruped),[12],[0-9]+,([0-9.e-]*),([0-9.e-]*)");
  int with_errors = 0;
  for (size_t k = 1; k < lines.size(); ++k) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(lines[k], m, row)) << lines[k];
    EXPECT_EQ(m[2].str().empty(), m[3].str().empty()) << lines[k];
    with_errors += m[2].str().empty() ? 0 : 1;
  }
  // khepera runs have estimates from step 300 (240 samples), the quadruped from 500
  EXPECT_EQ(with_errors, 4 * 2 * (rows_per_run - 3) + 2 * (rows_per_run - 5));
  EXPECT_EQ(File("errors.csv").find("nan"), std::string::npos);
}

TEST_F(ReducedExperiment, ReportHasTheTablesStatementsAndEmbeddedFigures) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const std::string md = File("report.md");
  for (const char* text : {"## Parameters (Table 1)", "| window w | 60 | 80 |",
                           "| max lag T | 90 | 200 |", "| learning rate λ | 0.001 | 0.001 |",
                           "Rotation converges first", "higher than rotation's",
                           "reaches about 0.2 by 10,000", "under the chin", "fig5.png", "fig8.png",
                           "facing readings in shadow"}) {
    EXPECT_NE(md.find(text), std::string::npos) << text;
  }
  const std::string html = File("report.html");
  size_t images = 0;
  for (size_t at = 0; (at = html.find("src=\"data:image/png;base64,", at)) != std::string::npos; ++at) {
    ++images;
  }
  EXPECT_EQ(images, 5u);
  EXPECT_EQ(html.find("src=\"fig"), std::string::npos);  // nothing outside the page
  EXPECT_NE(html.find("<table>"), std::string::npos);
}

std::string ErrorsRow(const std::string& csv, const std::string& prefix) {
  for (const std::string& line : Lines(csv)) {
    if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
  }
  return "missing";
}

TEST_F(ReducedExperiment, ErrorsMatchEstimateOnTheSameRecording) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const std::string csv = File("errors.csv");
  struct Case { std::string condition, scenario, preset; int run; };
  for (const Case& c : {Case{"avoid", "khepera-avoid", "khepera", 2},
                        Case{"quadruped", "quadruped-walk", "quadruped", 1}}) {
    const std::string rec = *dir_ / (c.condition + ".csv"), truth = *dir_ / (c.condition + "_t.csv");
    const CommandResult r = RunCommand(
        kCli + " simulate " + c.scenario + " --seed " + std::to_string(c.run) + " --steps " +
            std::to_string(kSteps) + " -o " + rec + " --truth " + truth + " && " + kCli +
            " estimate " + rec + " --preset " + c.preset + " --truth " + truth,
        *dir_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string expected = testing::SummaryText(r.out, "relative error e_r \\(eq. 8\\)") + "," +
                                 testing::SummaryText(r.out, "procrustes error");
    const std::string row = ErrorsRow(csv, c.condition + "," + std::to_string(c.run) + "," +
                                               std::to_string(kSteps) + ",");
    EXPECT_EQ(row, expected) << c.condition;
  }
}

TEST_F(ReducedExperiment, SameSeedsGiveTheSameErrorsWhateverTheJobs) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const CommandResult one = RunCommand(kCli + " experiment all --runs 2 --steps " +
                                           std::to_string(kSteps) + " --method paper --jobs 1 --out " +
                                           *dir_ / "one_job",
                                       *dir_);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(ReadFile(*dir_ / "one_job/errors.csv"), File("errors.csv"));
}

// Both methods on the same runs: the robust one beside the paper's in the
// tables, the figures and its own errors file, and its numbers those of
// `estimate --method robust` on the same recording.
TEST(ExperimentCli, BothMethodsSideBySide) {
  TempDir dir;
  const int steps = 2000;  // the first checkpoint (the robust buffer: 3w + 6T = 720 samples)
  const CommandResult r = RunCommand(kCli + " experiment khepera --runs 1 --steps " +
                                         std::to_string(steps) + " --method both --out " +
                                         dir / "report",
                                     dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("the paper's method and the robust one on each"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "report/errors-similarity.csv"));
  const std::string paper = ReadFile(dir / "report/errors.csv");
  const std::string robust = ReadFile(dir / "report/errors-robust.csv");
  EXPECT_EQ(Lines(paper).size(), Lines(robust).size());
  EXPECT_NE(paper, robust);
  const std::string md = ReadFile(dir / "report/report.md");
  EXPECT_NE(md.find("| condition | method | step |"), std::string::npos) << md;
  EXPECT_LT(md.find("| (a) rotation | paper |"), md.find("| (a) rotation | robust |"));
  EXPECT_NE(ReadFile(dir / "report/fig6.svg").find("(a) rotation, robust"), std::string::npos);
  EXPECT_NE(ReadFile(dir / "report/data/fig6_rotate_robust.dat").find("# step"), std::string::npos);

  const std::string rec = dir / "rotate.csv", truth = dir / "rotate_t.csv";
  const CommandResult estimate = RunCommand(
      kCli + " simulate khepera-rotate --seed 1 --steps " + std::to_string(steps) + " -o " + rec +
          " --truth " + truth + " && " + kCli + " estimate " + rec + " --method robust --truth " +
          truth,
      dir);
  ASSERT_EQ(estimate.exit_code, 0) << estimate.err;
  const std::string expected = testing::SummaryText(estimate.out, "relative error e_r \\(eq. 8\\)") +
                               "," + testing::SummaryText(estimate.out, "procrustes error");
  EXPECT_EQ(ErrorsRow(robust, "rotate,1," + std::to_string(steps) + ","), expected);
}

// All three methods on the same runs: the similarity map beside the paper's
// method and ours, each with its errors file, its rows and its curves, and
// its numbers those of `estimate --method similarity` on the same recording.
TEST(ExperimentCli, AllFourMethodsSideBySide) {
  TempDir dir;
  const int steps = 2000;  // the first checkpoint
  // all four is the default
  const CommandResult r = RunCommand(kCli + " experiment khepera --runs 1 --steps " +
                                         std::to_string(steps) + " --out " + dir / "report",
                                     dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("the paper's, the robust, the similarity and the fused method on each"),
            std::string::npos)
      << r.out;
  const std::string similarity = ReadFile(dir / "report/errors-similarity.csv");
  EXPECT_EQ(Lines(similarity).size(), Lines(ReadFile(dir / "report/errors-robust.csv")).size());
  EXPECT_EQ(Lines(similarity).size(), Lines(ReadFile(dir / "report/errors-fused.csv")).size());
  const std::string md = ReadFile(dir / "report/report.md");
  EXPECT_LT(md.find("| (a) rotation | robust |"), md.find("| (a) rotation | similarity |")) << md;
  EXPECT_LT(md.find("| (a) rotation | similarity |"), md.find("| (a) rotation | fused |")) << md;
  EXPECT_NE(md.find("our fused method"), std::string::npos);
  EXPECT_NE(md.find("the signal-similarity sensor map"), std::string::npos);
  EXPECT_NE(ReadFile(dir / "report/fig6.svg").find("(a) rotation, similarity"), std::string::npos);

  const std::string rec = dir / "rotate.csv", truth = dir / "rotate_t.csv";
  const CommandResult estimate = RunCommand(
      kCli + " simulate khepera-rotate --seed 1 --steps " + std::to_string(steps) + " -o " + rec +
          " --truth " + truth + " && " + kCli + " estimate " + rec +
          " --method similarity --truth " + truth,
      dir);
  ASSERT_EQ(estimate.exit_code, 0) << estimate.err;
  const std::string expected = testing::SummaryText(estimate.out, "relative error e_r \\(eq. 8\\)") +
                               "," + testing::SummaryText(estimate.out, "procrustes error");
  EXPECT_EQ(ErrorsRow(similarity, "rotate,1," + std::to_string(steps) + ","), expected);
}

// Touch: both skins, every method side by side in a section of their own
// (a table, Fig. 10's curves, Fig. 11's maps), the lit robots' tables left
// out, and the fused method's errors those of `estimate` on the recording.
TEST(ExperimentCli, TheSkinsHaveTheirOwnSection) {
  TempDir dir;
  const int steps = 800;
  const CommandResult r = RunCommand(kCli + " experiment skin --runs 1 --steps " +
                                         std::to_string(steps) + " --out " + dir / "report",
                                     dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = ReadFile(dir / "report/report.md");
  const size_t touch = md.find("## Touch: a finger stroking a tactile skin");
  ASSERT_NE(touch, std::string::npos) << md;
  EXPECT_NE(md.find("| condition | paper | robust | similarity | fused |", touch),
            std::string::npos);
  EXPECT_NE(md.find("| skin stroke, pressure | ", touch), std::string::npos);
  EXPECT_NE(md.find("| skin stroke, binary | ", touch), std::string::npos);
  EXPECT_NE(md.find("![fig10.png](fig10.png)"), std::string::npos);
  EXPECT_NE(md.find("![fig11.png](fig11.png)"), std::string::npos);
  EXPECT_NE(ReadFile(dir / "report/fig10.svg").find("skin stroke, binary, fused"),
            std::string::npos);
  EXPECT_NE(ReadFile(dir / "report/fig11.svg").find("fused, step 800"), std::string::npos);
  // no light, no robot: neither the paper's Table 1 nor the shadow and health tables
  for (const char* absent : {"Parameters (Table 1)", "facing readings in shadow", "uprightness"}) {
    EXPECT_EQ(md.find(absent), std::string::npos) << absent;
  }
  const std::string rec = dir / "skin.csv", truth = dir / "skin_t.csv";
  const CommandResult estimate =
      RunCommand(kCli + " simulate skin-stroke-binary --seed 1 --steps " + std::to_string(steps) +
                     " -o " + rec + " --truth " + truth + " && " + kCli + " estimate " + rec +
                     " --method fused --truth " + truth,
                 dir);
  ASSERT_EQ(estimate.exit_code, 0) << estimate.err;
  const std::string expected =
      testing::SummaryText(estimate.out, "relative error e_r \\(eq. 8\\)") + "," +
      testing::SummaryText(estimate.out, "procrustes error");
  EXPECT_EQ(ErrorsRow(ReadFile(dir / "report/errors-fused.csv"),
                      "skin-binary,1," + std::to_string(steps) + ","),
            expected);
}

TEST(ExperimentCli, BadOptionsAreOneLineErrors) {
  TempDir dir;
  struct Case { std::string arguments, message; };
  for (const Case& c :
       {Case{"experiment kangaroo", "argument kangaroo: must be khepera, quadruped, all or skin"},
        Case{"experiment --runs 0", "option --runs 0: must be >= 1"},
        Case{"experiment --jobs -2", "option --jobs -2: must be >= 1"},
        Case{"experiment quadruped --steps 100 --method paper",
             "option --steps 100: must be >= 480 (window + 2 x max-lag)"},
        Case{"experiment khepera --steps 500",
             "option --steps 500: must be >= 720 (the robust method's 3 x window "
             "+ 6 x max-lag)"},
        Case{"experiment khepera --steps 500 --method fused",
             "option --steps 500: must be >= 720 (the fused method's 3 x window "
             "+ 6 x max-lag)"},
        Case{"experiment --method fast",
             "option --method fast: must be paper, robust, similarity, fused, both or all"}}) {
    const CommandResult r = RunCommand(kCli + " " + c.arguments + " --out " + dir / "r", dir);
    EXPECT_EQ(r.exit_code, 2) << c.arguments;
    EXPECT_EQ(r.err, "bodyschema: error: " + c.message + "\n") << c.arguments;
  }
}

TEST(ExperimentCli, UnusableReportFolderFailsBeforeAnyRun) {
  TempDir dir;
  testing::WriteFile(dir / "a_file", "x");
  const CommandResult r =
      RunCommand(kCli + " experiment --out " + dir / "a_file/report", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("bodyschema: error: " + dir / "a_file/report" +
                            ": cannot create the report folder: ", 0),
            0u)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

}  // namespace
}  // namespace bodyschema
