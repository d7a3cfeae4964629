// Atomic, checked output files.
#include "bodyschema/output_file.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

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

// True for a name TemporaryBeside gave for `filename` (".NAME.tmp-PID-N",
// with ".old" for a folder set aside), with its process id.
bool IsTemporaryOf(const std::string& name, const std::string& filename, long* pid) {
  const std::string prefix = "." + filename + ".tmp-";
  if (name.compare(0, prefix.size(), prefix) != 0) return false;
  std::string rest = name.substr(prefix.size());
  if (rest.size() > 4 && rest.compare(rest.size() - 4, 4, ".old") == 0) {
    rest.resize(rest.size() - 4);
  }
  const size_t dash = rest.find('-');
  if (dash == 0 || dash == std::string::npos || dash + 1 == rest.size()) return false;
  for (size_t k = 0; k < rest.size(); ++k) {
    if (k != dash && (rest[k] < '0' || rest[k] > '9')) return false;
  }
  if (dash > 10 || rest.size() - dash > 11) return false;  // more than a pid_t or a counter
  *pid = std::stol(rest.substr(0, dash));
  return true;
}

// Temporaries of `path` that a killed run left: ours by name, their process
// gone, and untouched for 10 minutes (a process of another PID namespace
// writing beside us would still be touching its own).
void RemoveStaleTemporaries(const std::string& path) {
  const fs::path target = fs::path(path).lexically_normal();
  const std::string filename = target.filename().string();
  if (filename.empty() || filename == "." || filename == "..") return;
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  const auto now = fs::file_time_type::clock::now();
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    long pid = 0;
    if (!IsTemporaryOf(it->path().filename().string(), filename, &pid)) continue;
    if (pid == getpid() || kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code time_ec;
    const auto written = fs::last_write_time(it->path(), time_ec);
    if (time_ec || now - written < std::chrono::minutes(10)) continue;
    std::error_code remove_ec;
    fs::remove_all(it->path(), remove_ec);
  }
}

// A folder's target without a trailing '/': "report/" is "report".
fs::path FolderPath(const std::string& target) {
  fs::path path = fs::path(target).lexically_normal();
  if (path.filename().empty() && path.has_parent_path()) path = path.parent_path();
  return path;
}

// The paths below `folder`, relative, '/' after a folder's name, sorted.
std::set<std::string> FolderEntries(const fs::path& folder) {
  std::set<std::string> entries;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    std::string relative = it->path().lexically_relative(folder).generic_string();
    if (it->is_directory() && !it->is_symlink()) relative += '/';
    entries.insert(relative);
  }
  return entries;
}

// Why `target` may not be replaced, or "" when it may: what is in it that no
// marker of ours lists.
std::string ForeignContent(const fs::path& target) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(target, ec))) return "";
  if (fs::is_symlink(fs::symlink_status(target, ec))) {
    return "is a symbolic link; name the folder itself";
  }
  if (!fs::is_directory(target, ec)) return "exists and is not a folder";
  const fs::path here = fs::current_path(ec);
  const fs::path canonical = fs::weakly_canonical(target, ec);
  if (!here.empty() && !canonical.empty()) {
    const auto [end, unused] =
        std::mismatch(canonical.begin(), canonical.end(), here.begin(), here.end());
    // the target is a prefix of the current folder (a trailing "/" is an empty element)
    if (end == canonical.end() || (std::next(end) == canonical.end() && end->empty())) {
      return "is the current folder or holds it; name a new folder";
    }
  }
  std::set<std::string> written;
  std::ifstream marker(target / kOutputFolderMarker);
  std::string line;
  if (marker && std::getline(marker, line)) {
    while (std::getline(marker, line)) written.insert(line);
  }
  for (const std::string& entry : FolderEntries(target)) {
    if (entry == kOutputFolderMarker || written.count(entry)) continue;
    return "holds '" + entry +
           "', which bodyschema did not write; name a new or empty folder, or move it away "
           "(nothing was replaced)";
  }
  return "";
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (path_ == "-") {
    stream_ = &std::cout;
    return;
  }
  if (IsRegularOrAbsent(path_) && !fs::is_directory(path_)) {
    RemoveStaleTemporaries(path_);
    temporary_ = TemporaryBeside(path_);
  }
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
  const fs::path path = FolderPath(target_);
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  Check();
  fs::create_directories(parent, ec);
  if (!ec) {
    RemoveStaleTemporaries(path.string());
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

void OutputFolder::Check() const {
  const std::string foreign = ForeignContent(FolderPath(target_));
  if (!foreign.empty()) throw InputError(target_, 0, 0, foreign);
}

void OutputFolder::Commit() {
  Check();
  {
    std::ostringstream marker;
    marker << "bodyschema output folder: it may replace what is listed here, nothing else\n";
    for (const std::string& entry : FolderEntries(staging_)) marker << entry << '\n';
    WriteFileAtomically((fs::path(staging_) / kOutputFolderMarker).string(), marker.str());
  }
  std::error_code ec;
  const fs::path path = FolderPath(target_);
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

OutputFile& OutputSet::AddFile(std::string path) {
  files_.push_back(std::make_unique<OutputFile>(std::move(path)));
  return *files_.back();
}

OutputFolder& OutputSet::AddFolder(std::string target) {
  folders_.push_back(std::make_unique<OutputFolder>(std::move(target)));
  return *folders_.back();
}

void OutputSet::CommitAll() {
  for (auto& file : files_) file->Check();
  for (auto& folder : folders_) folder->Check();
  // a folder's swap is the likelier to fail, so it goes first
  for (auto& folder : folders_) folder->Commit();
  for (auto& file : files_) file->Commit();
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
