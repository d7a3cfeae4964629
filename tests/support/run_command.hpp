// Runs a shell command for end-to-end tests, capturing stdout, stderr and
// the exit code.
#ifndef BODYSCHEMA_TESTS_SUPPORT_RUN_COMMAND_HPP_
#define BODYSCHEMA_TESTS_SUPPORT_RUN_COMMAND_HPP_

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace bodyschema::testing {

// The executable under test: $BODYSCHEMA_CORE_ONLY_CLI when set (ctest sets
// it to run the command-line tests against the executable built without the
// simulator), else this build's bodyschema.
inline std::string CliUnderTest() {
  const char* core_only = std::getenv("BODYSCHEMA_CORE_ONLY_CLI");
  return core_only != nullptr && *core_only != '\0' ? core_only : BODYSCHEMA_CLI;
}
inline const std::string kCli = CliUnderTest();
// The Pyramic array's recordings and calibration (examples/pyramic).
inline const std::string kPyramic = std::string(BODYSCHEMA_SOURCE_DIR) + "/examples/pyramic/";

// Whether the executable under test has the simulator.
inline bool CliHasSimulator() {
  const char* core_only = std::getenv("BODYSCHEMA_CORE_ONLY_CLI");
  return (core_only == nullptr || *core_only == '\0') && BODYSCHEMA_WITH_SIM != 0;
}

inline bool HaveGnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A fresh directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("bodyschema_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Runs `command` with /bin/sh; stdout and stderr go to files in `dir`.
inline CommandResult RunCommand(const std::string& command, const TempDir& dir) {
  const std::string out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string full = "( " + command + " ) >'" + out + "' 2>'" + err + "' </dev/null";
  const int status = std::system(full.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadFile(out);
  result.err = ReadFile(err);
  return result;
}

// The number after "label: " in a command's summary, as printed, or "".
inline std::string SummaryText(const std::string& text, const std::string& label) {
  std::smatch match;
  if (!std::regex_search(text, match, std::regex(label + ": ([-0-9.e+]+)"))) return "";
  return match[1];
}
// The same as a number, -1 when it is missing.
inline double SummaryNumber(const std::string& text, const std::string& label) {
  const std::string value = SummaryText(text, label);
  return value.empty() ? -1.0 : std::stod(value);
}

// A built-in scenario's recording with its defaults, its truth and its
// trajectory: NAME.csv, NAME.truth.csv and NAME.traj in the folder the
// ctest fixture `builtin_recordings` filled once for the run
// ($BODYSCHEMA_TEST_RECORDINGS, tests/support/builtin_recordings.sh), else
// simulated into `dir`. Returns the path without the extension.
inline std::string BuiltInRecording(const std::string& scenario, const TempDir& dir) {
  const char* shared = std::getenv("BODYSCHEMA_TEST_RECORDINGS");
  if (shared != nullptr && *shared != '\0') {
    const std::string base = std::string(shared) + "/" + scenario;
    if (std::filesystem::exists(base + ".csv") && std::filesystem::exists(base + ".traj")) {
      return base;
    }
  }
  const std::string base = dir / scenario;
  const CommandResult r = RunCommand(kCli + " simulate " + scenario + " -o " + base + ".csv" +
                                         " --truth " + base + ".truth.csv --trajectory " + base +
                                         ".traj",
                                     dir);
  if (r.exit_code != 0) return "";
  return base;
}

}  // namespace bodyschema::testing

#endif  // BODYSCHEMA_TESTS_SUPPORT_RUN_COMMAND_HPP_
