// A progress line on a terminal; silent when stderr is not a terminal.
#ifndef BODYSCHEMA_SRC_CLI_PROGRESS_HPP_
#define BODYSCHEMA_SRC_CLI_PROGRESS_HPP_

#include <chrono>
#include <cstdint>
#include <string>

namespace bodyschema::cli {

class Progress {
 public:
  // `total` units of work (0: not known, as for a stream: a count is shown);
  // shown on stderr only if it is a terminal.
  Progress(std::string label, int64_t total);
  ~Progress();
  // Sets the units done; redraws at most ten times a second.
  void Update(int64_t done);
  // Clears the line.
  void Finish();
  bool enabled() const { return enabled_; }

 private:
  std::string label_;
  int64_t total_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace bodyschema::cli

#endif  // BODYSCHEMA_SRC_CLI_PROGRESS_HPP_
