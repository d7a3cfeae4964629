// Output files that are written whole or not at all, with every write checked.
//
// Example:
//   bodyschema::OutputFile out("positions.csv");   // or "-" for standard output
//   bodyschema::WritePositionsCsv(out.stream(), names, positions);
//   out.Commit();  // throws InputError("positions.csv: write failed: ...")
#ifndef BODYSCHEMA_OUTPUT_FILE_HPP_
#define BODYSCHEMA_OUTPUT_FILE_HPP_

#include <fstream>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace bodyschema {

// A regular file is written to a temporary file in the target's folder and
// renamed over the target by Commit(), so a crash or a kill leaves either the
// old file or the new one, never half of one. "-" is standard output; a target
// that exists and is not a regular file (a device such as /dev/null, a pipe)
// is written in place. Commit() flushes and checks: any failed write (a full
// disk, /dev/full, a closed standard output) throws InputError naming the path.
class OutputFile {
 public:
  // Throws InputError(path, "cannot write file: ...").
  explicit OutputFile(std::string path);
  // Without Commit(): the temporary file is removed and the target left as it was.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ostream& stream() { return *stream_; }
  // Flushes and checks every write so far; throws InputError on a failed one.
  // Call it on every output of a command before committing any of them, so
  // that one failure replaces none.
  void Check();
  // Check(), then the temporary file replaces the target.
  void Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temporary_;  // "" when writing in place or to standard output
  std::ofstream file_;
  std::ostream* stream_ = nullptr;
  bool checked_ = false, committed_ = false;
};

// A folder of outputs that appears whole: its files are written into a fresh
// temporary folder beside the target, and Commit() swaps it in (the old
// folder, if any, is renamed aside, then removed), so the target holds one
// run's files only, and a kill before Commit() leaves the old folder as it was.
//
// Only what bodyschema wrote is ever replaced: a committed folder carries a
// marker file (kOutputFolderMarker) listing every file and folder it holds,
// and a target is replaced only when it is absent, empty, or holds nothing but
// what its marker lists. Anything else (a notes.txt the user put there, a
// folder of another program, the current folder) is refused with
// InputError(target, "holds 'notes.txt', which bodyschema did not write; ...").
class OutputFolder {
 public:
  // Checks the target (see above), creates the temporary folder (and the
  // target's parents); throws InputError(target, "cannot create the report
  // folder: ...") or the refusal above.
  explicit OutputFolder(std::string target);
  // Without Commit(): the temporary folder is removed.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // Where to write now.
  const std::string& staging() const { return staging_; }
  // The target's check again (a file may have appeared there meanwhile);
  // throws as the constructor does.
  void Check() const;
  // Check(), the marker written, then the swap.
  void Commit();
  const std::string& target() const { return target_; }

 private:
  std::string target_, staging_;
  bool committed_ = false;
};

// The marker file of a folder bodyschema wrote: one line naming it, then each
// path inside the folder, relative, one a line ('/' after a folder's name).
inline constexpr const char* kOutputFolderMarker = ".bodyschema-output";

// The outputs of one command, committed all or none: each is opened when
// added (so a bad path fails before the work), written, and CommitAll()
// checks every one (a failed write, a foreign file in a folder) before it
// replaces any target. Without CommitAll(), every target is left as it was.
// Standard output and devices are written in place, so they cannot wait.
class OutputSet {
 public:
  OutputFile& AddFile(std::string path);
  OutputFolder& AddFolder(std::string target);
  // Throws InputError naming the first output that failed its check, with
  // nothing replaced.
  void CommitAll();

 private:
  std::vector<std::unique_ptr<OutputFile>> files_;
  std::vector<std::unique_ptr<OutputFolder>> folders_;
};

// Writes `contents` to `path` through an OutputFile.
void WriteFileAtomically(const std::string& path, const std::string& contents);

// True when two output paths would write the same regular file, or are both
// "-" (standard output). Devices and pipes never count as the same.
bool SameOutput(const std::string& a, const std::string& b);
// True when output `output` would overwrite input `input` ("-" as an input is
// standard input, so it is never the same as an output).
bool OutputIsInput(const std::string& output, const std::string& input);

}  // namespace bodyschema

#endif  // BODYSCHEMA_OUTPUT_FILE_HPP_
