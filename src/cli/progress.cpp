#include "cli/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace bodyschema::cli {

Progress::Progress(std::string label, int64_t total)
    : label_(std::move(label)),
      total_(total),
      enabled_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_ - std::chrono::seconds(1)) {}

Progress::~Progress() { Finish(); }

void Progress::Update(int64_t done) {
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100) && (total_ <= 0 || done < total_)) return;
  last_draw_ = now;
  if (total_ <= 0) {  // a stream: a count and a rate, no bar
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "\r%s %lld (%.0f/s)   ", label_.c_str(), static_cast<long long>(done),
                 elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0);
    std::fflush(stderr);
    return;
  }
  const double fraction = static_cast<double>(done) / static_cast<double>(total_);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth + 0.5);
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  char eta[32] = "";
  if (fraction > 0.0 && fraction < 1.0) {
    std::snprintf(eta, sizeof eta, ", %.0f s left", elapsed * (1.0 - fraction) / fraction);
  }
  std::fprintf(stderr, "\r%s [%s] %lld/%lld%s   ", label_.c_str(), bar.c_str(),
               static_cast<long long>(done), static_cast<long long>(total_), eta);
  std::fflush(stderr);
}

void Progress::Finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace bodyschema::cli
