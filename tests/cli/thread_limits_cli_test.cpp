// A thread that cannot start (a memory limit, a process limit) costs speed,
// never a result and never an abort: the lag search runs the missing threads'
// share on the threads it has, and the bytes are those of a run without the
// limit.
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

const std::string kCli = BODYSCHEMA_CLI;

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
constexpr int kAddressSpaceKiB = 200000;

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
    const CommandResult limited =
        RunCommand("ulimit -v " + std::to_string(kAddressSpaceKiB) + "; " + kCli + " estimate " +
                       rec + options + " -o " + dir / "limited.csv", dir);
    ASSERT_EQ(limited.exit_code, 0) << backend << ": " << limited.err;
    EXPECT_EQ(limited.err.find("terminate"), std::string::npos) << limited.err;
    EXPECT_EQ(ReadFile(dir / "limited.csv"), ReadFile(dir / "free.csv")) << backend;
  }
}

}  // namespace
}  // namespace bodyschema
