// Limits of the machine meet a one-line error or a slower run, never an
// abort: a thread that cannot start (a memory limit, a process limit) costs
// speed, never a result (the lag search runs the missing threads' share on the
// threads it has, with the bytes of a run without the limit); an estimator
// that would not fit in memory is refused before it allocates.
#include <gtest/gtest.h>

#include "support/recording_csv.hpp"
#include "support/run_command.hpp"
#include "support/synthetic.hpp"

namespace bodyschema {
namespace {

using testing::CommandResult;
using testing::ReadFile;
using testing::RunCommand;
using testing::TempDir;
using testing::WriteFile;

using testing::kCli;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// Each thread's stack reserves 8 MiB of address space: under this limit a
// few start, and most of 64 cannot.
constexpr int kAddressSpaceKiB = 300000;

TEST(ThreadLimits, ThreadsThatCannotStartGiveTheSameBytesNotAnAbort) {
  // the sanitizers reserve terabytes of address space: no limit fits them
  if (kSanitized) GTEST_SKIP() << "address-space limits do not apply under a sanitizer";
  TempDir dir;
  // 32 sensors at the preset's w and T: enough work for the search to split over threads
  const std::vector<double> rows = testing::SweepRecording(testing::RandomLayout(32, 2, 9), 600, 3);
  WriteFile(dir / "rec.csv", testing::RecordingCsv(testing::SensorNames(32), rows, 1.0, 17));
  const std::string rec = dir / "rec.csv";
  for (const std::string backend : {"direct", "float32", "fft"}) {
    const std::string options = " --backend " + backend + " --threads 64";
    const CommandResult free_run = RunCommand(kCli + " estimate " + rec + options + " -o " +
                                                  dir / "free.csv", dir);
    ASSERT_EQ(free_run.exit_code, 0) << free_run.err;
    const std::string limit = "ulimit -v " + std::to_string(kAddressSpaceKiB) + "; ";
    // one malloc arena: the limit then stops the threads' stacks, not their
    // allocations, so the run can finish
    const CommandResult limited = RunCommand(limit + "MALLOC_ARENA_MAX=1 " + kCli + " estimate " +
                                                 rec + options + " -o " + dir / "limited.csv", dir);
    ASSERT_EQ(limited.exit_code, 0) << backend << ": " << limited.err;
    EXPECT_EQ(ReadFile(dir / "limited.csv"), ReadFile(dir / "free.csv")) << backend;
    // with an arena per thread an allocation may fail too: a one-line error then
    for (int k = 0; k < 3; ++k) {
      const CommandResult r = RunCommand(limit + kCli + " estimate " + rec + options + " -o " +
                                             dir / "arenas.csv", dir);
      EXPECT_TRUE(r.exit_code == 0 ||
                  (r.exit_code == 1 && r.err == "bodyschema: error: out of memory (under a memory "
                                                "limit such as ulimit -v? fewer --threads, --jobs "
                                                "or sensors need less)\n"))
          << backend << ": " << r.exit_code << " " << r.err;
    }
  }
}

// A few rows of 20,000 columns would need about 64 GB of n x n statistics:
// refused up front, naming the limit and how to raise it.
TEST(MemoryLimits, AnEstimatorTooLargeForTheLimitIsRefusedBeforeItAllocates) {
  TempDir dir;
  constexpr int kColumns = 20000;
  std::string header, row;
  for (int i = 0; i < kColumns; ++i) {
    header += (i ? ",s" : "s") + std::to_string(i);
    row += (i ? "," : "") + std::to_string(i % 7);
  }
  WriteFile(dir / "wide.csv", header + "\n" + row + "\n" + row + "\n");
  const CommandResult given = RunCommand(kCli + " estimate " + dir / "wide.csv" + " --max-memory 2", dir);
  EXPECT_EQ(given.exit_code, 1);
  EXPECT_EQ(given.err, "bodyschema: error: " + dir / "wide.csv" +
                           ": 20000 sensors need about 64 GB for their n x n statistics, more "
                           "than --max-memory (2 GB); give --max-memory GB to go on anyway\n");
  const CommandResult events = RunCommand(
      kCli + " estimate " + dir / "wide.csv" + " --format arrivals --max-memory 2", dir);
  EXPECT_EQ(events.exit_code, 1);
  EXPECT_NE(events.err.find(": 20000 sensors need about "), std::string::npos) << events.err;
  const CommandResult bad = RunCommand(kCli + " estimate " + dir / "wide.csv" + " --max-memory 0", dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "bodyschema: error: option --max-memory 0: must be a number of GB > 0\n");
  if (kSanitized) return;  // no address-space limit under a sanitizer
  const CommandResult limited =
      RunCommand("ulimit -v 2000000; " + kCli + " estimate " + dir / "wide.csv", dir);
  EXPECT_EQ(limited.exit_code, 1);
  EXPECT_NE(limited.err.find("more than the address-space limit (ulimit -v) (2.05 GB)"),
            std::string::npos) << limited.err;
}

}  // namespace
}  // namespace bodyschema
