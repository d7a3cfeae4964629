// Atomic, checked output files.
#include "bodyschema/output_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "bodyschema/error.hpp"

namespace bodyschema {
namespace fs = std::filesystem;
namespace {

// The reason of the latest failed call, or a plain one.
std::string Reason() {
  return errno != 0 ? std::string(std::strerror(errno)) : std::string("write failed");
}

bool IsRegularOrAbsent(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  return !fs::exists(status) || fs::is_regular_file(status);
}

// A name beside `path` that no other output of this or another process uses.
std::string TemporaryBeside(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  return (target.parent_path() / ("." + target.filename().string() + ".tmp-" +
                                  std::to_string(getpid()) + "-" + std::to_string(counter++)))
      .string();
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (path_ == "-") {
    stream_ = &std::cout;
    return;
  }
  if (IsRegularOrAbsent(path_) && !fs::is_directory(path_)) temporary_ = TemporaryBeside(path_);
  errno = 0;
  file_.open(temporary_.empty() ? path_ : temporary_, std::ios::binary | std::ios::trunc);
  if (!file_) throw InputError(path_, 0, 0, "cannot write file: " + Reason());
  stream_ = &file_;
}

OutputFile::~OutputFile() {
  if (committed_ || temporary_.empty()) return;
  file_.close();
  std::error_code ec;
  fs::remove(temporary_, ec);
}

void OutputFile::Check() {
  if (checked_) return;
  errno = 0;
  stream_->flush();
  if (stream_ == &file_) file_.close();
  if (!*stream_ || (stream_ == &file_ && file_.fail())) {
    const std::string reason = Reason();
    std::error_code ec;
    if (!temporary_.empty()) fs::remove(temporary_, ec);
    committed_ = true;  // nothing left to clean up
    throw InputError(path_ == "-" ? "<stdout>" : path_, 0, 0, "write failed: " + reason);
  }
  checked_ = true;
}

void OutputFile::Commit() {
  Check();
  if (committed_) return;
  committed_ = true;
  if (temporary_.empty()) return;
  std::error_code ec;
  fs::rename(temporary_, path_, ec);
  if (ec) {
    fs::remove(temporary_, ec);
    throw InputError(path_, 0, 0, "cannot replace the file: " + ec.message());
  }
}

OutputFolder::OutputFolder(std::string target) : target_(std::move(target)) {
  std::error_code ec;
  const fs::path path = fs::path(target_).lexically_normal();
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (!ec && fs::exists(path) && !fs::is_directory(path)) {
    ec = std::make_error_code(std::errc::not_a_directory);
  }
  if (!ec) {
    staging_ = TemporaryBeside(path.string());
    fs::create_directory(staging_, ec);
  }
  if (ec) {
    staging_.clear();
    throw InputError(target_, 0, 0, "cannot create the report folder: " + ec.message());
  }
}

OutputFolder::~OutputFolder() {
  if (committed_ || staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void OutputFolder::Commit() {
  std::error_code ec;
  const fs::path path = fs::path(target_).lexically_normal();
  std::string aside;
  if (fs::exists(path, ec)) {
    aside = TemporaryBeside(path.string()) + ".old";
    fs::rename(path, aside, ec);
    if (ec) throw InputError(target_, 0, 0, "cannot replace the report folder: " + ec.message());
  }
  fs::rename(staging_, path, ec);
  if (ec) {
    if (!aside.empty()) fs::rename(aside, path, ec);  // put the old one back
    throw InputError(target_, 0, 0, "cannot replace the report folder: " + ec.message());
  }
  committed_ = true;
  if (!aside.empty()) fs::remove_all(aside, ec);
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  OutputFile out(path);
  out.stream() << contents;
  out.Commit();
}

bool SameOutput(const std::string& a, const std::string& b) {
  if (a == "-" || b == "-") return a == b;
  if (!IsRegularOrAbsent(a) || !IsRegularOrAbsent(b)) return false;
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

bool OutputIsInput(const std::string& output, const std::string& input) {
  if (input == "-" || output == "-") return false;
  return SameOutput(output, input);
}

}  // namespace bodyschema
