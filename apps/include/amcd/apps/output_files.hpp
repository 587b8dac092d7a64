// Output files. Each is written to a temporary file beside its destination,
// `<dir>/.<name>.tmp.<pid>` (same directory, so the rename is atomic), and renamed into
// place by commit() once complete: fflush, fsync and fclose are checked and any failure is an
// OutputError naming the file and the OS error (exit 2); the previous file, if any, is left as
// it was. An OutputFile destroyed without commit() removes its temporary file, unless
// keep_partial() was called (a streamed output whose completed rows must survive a later
// failure: it is then committed with what was written, provided no write failed).
// A destination that exists and is not a regular file (a device such as /dev/null or
// /dev/full, a FIFO) is written in place, with the same checks; a directory is refused.
// The name "-" is standard output: written in place, and from the moment it is opened what
// the command prints (its report) goes to standard error, so standard output carries the one
// document (`amcd linearize --json - | jq .`); only one output may be "-".
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "amcd/apps/case_options.hpp"
#include "amcd/model/simulator.hpp"

namespace amcd::apps {

/// The OS's text for errno `error` (EIO's for 0).
std::string os_error(int error);

/// The output name that means standard output.
inline constexpr const char* kStandardOutput = "-";
bool is_standard_output(const std::string& path);

/// A write that failed (full disk, I/O error): bad outcome for the user, exit 2.
class OutputError : public InputError {
 public:
  using InputError::InputError;
};

class OutputFile {
 public:
  /// kReplace: temporary file + rename (the default). kAppend: the destination itself,
  /// opened for appending (created if missing) — for a file that must grow in place.
  enum class Mode { kReplace, kAppend };

  OutputFile() = default;
  /// Opens the temporary file; throws InputError naming `option` if it cannot be.
  OutputFile(const std::string& path, const std::string& option, Mode mode = Mode::kReplace);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  bool is_open() const { return file_ != nullptr; }
  std::FILE* get() const { return file_; }
  /// fflush; a failure is recorded (first error kept) and reported by check() or commit().
  /// Does not throw: safe in callbacks on any thread.
  void flush() noexcept;
  /// Writes `text`; a failure is recorded with its OS error (as flush()).
  void write(const std::string& text) noexcept;
  /// Throws OutputError if any write so far failed (stream error state or a failed flush).
  void check();
  /// flush + check + fsync + fclose + rename (kReplace) into place. Throws OutputError.
  void commit();
  /// A later failure still commits what was written (see the top of this file).
  void keep_partial() { keep_partial_ = true; }
  bool committed() const { return committed_; }
  const std::string& path() const { return path_; }
  /// Where the bytes are going now: the temporary file, or path() when written in place.
  const std::string& working_path() const { return working_; }

 private:
  void record_error(int error) noexcept;
  [[noreturn]] void fail(const std::string& what, int error);
  std::FILE* file_ = nullptr;
  std::string path_, option_, working_;
  std::string target_;  // what the rename replaces: path_, or the file a symbolic link at path_ points to
  bool in_place_ = false, committed_ = false, keep_partial_ = false;
  int error_ = 0;  // first errno of a failed write; 0: none
};

/// An OutputFile for `path` when the option named one, else null (the option left out).
std::unique_ptr<OutputFile> open_if_named(const std::string& path, const std::string& option);

/// An advisory lock, flock(LOCK_EX | LOCK_NB) on `<path>.lock` beside the output, held while
/// the object lives (the lock file itself stays: removing it would race with a second run).
/// Throws InputError naming the file if another process holds it. No lock for a destination
/// that is not a regular file (a device).
class OutputLock {
 public:
  OutputLock() = default;
  OutputLock(const std::string& path, const std::string& option);
  OutputLock(OutputLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  OutputLock& operator=(OutputLock&& other) noexcept;
  ~OutputLock();

 private:
  int fd_ = -1;
};

/// Throws InputError (before anything is opened) if `output` is an existing directory, or is
/// the same file as one of `others` (stat's st_dev + st_ino when both exist, otherwise the
/// canonical paths): {option, path} pairs of the inputs and the other outputs. Empty paths
/// are skipped. An output named "-" claims standard output at once (the report moves to
/// standard error), so that a document written at the end is alone there.
void check_output_path(const std::pair<std::string, std::string>& output,
                       const std::vector<std::pair<std::string, std::string>>& others);
/// Whether an output can be read back once written (by a picture that plots it): not standard
/// output, and not an existing device, FIFO or directory.
bool readable_output(const std::string& path);
/// Whether two paths name the same file (as check_output_path decides it).
bool same_file(const std::string& a, const std::string& b);

/// The interval CSV header (the first columns are the contract): the names of
/// amcd::interval_columns() (amcd/model/columns.hpp), joined by commas.
extern const char* const kIntervalCsvHeader;
void write_interval_row(std::FILE* f, const IntervalRow& row);

/// The history CSV header: the names of amcd::history_columns().
extern const char* const kHistoryCsvHeader;
void write_history_row(std::FILE* f, const SampleRecord& s);

/// "%.16E" with -0 printed as 0; a non-finite value (a diverged run's partial row) is "" (an empty cell).
std::string format_number(double v);

}  // namespace amcd::apps
