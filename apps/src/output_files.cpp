#include "amcd/apps/output_files.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "amcd/apps/case_options.hpp"
#include "amcd/model/columns.hpp"

namespace amcd::apps {

std::string os_error(int error) { return std::strerror(error ? error : EIO); }

namespace {

/// The process's original standard output, once an output named "-" has moved the printed
/// report to standard error (so that `--json - | jq` reads the document alone); -1 before.
int original_stdout = -1;

/// A stream on the original standard output; the first call sends fd 1 to standard error.
std::FILE* open_standard_output() {
  if (original_stdout < 0) {
    std::fflush(stdout);
    original_stdout = ::dup(STDOUT_FILENO);
    if (original_stdout < 0) return nullptr;
    ::fcntl(original_stdout, F_SETFD, FD_CLOEXEC);
    if (::dup2(STDERR_FILENO, STDOUT_FILENO) < 0) return nullptr;
  }
  const int fd = ::dup(original_stdout);
  if (fd < 0) return nullptr;
  std::FILE* f = ::fdopen(fd, "w");
  if (!f) ::close(fd);
  return f;
}

}  // namespace

bool is_standard_output(const std::string& path) { return path == kStandardOutput; }

OutputFile::OutputFile(const std::string& path, const std::string& option, Mode mode)
    : path_(path), option_(option), working_(path) {
  if (path.empty()) throw InputError(option + ": an empty file name");
  if (is_standard_output(path)) {
    in_place_ = true;
    file_ = open_standard_output();
    if (!file_) throw InputError(option + " -: cannot write to standard output (" + os_error(errno) + ")");
    return;
  }
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) throw InputError(option + " " + path + ": is a directory, not a file");
  in_place_ = mode == Mode::kAppend || (exists && !S_ISREG(st.st_mode));
  if (in_place_) {
    file_ = std::fopen(path.c_str(), mode == Mode::kAppend ? "a" : "w");
    if (!file_) throw InputError(option + " " + path + ": cannot write the file (" + os_error(errno) + ")");
    return;
  }
  // A symbolic link stays one: the file it points to is replaced.
  target_ = path;
  struct stat link {};
  if (exists && ::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
    std::error_code ec;
    const auto resolved = std::filesystem::canonical(path, ec);
    if (!ec) target_ = resolved.string();
  }
  const std::filesystem::path p(target_);
  const std::filesystem::path dir = p.parent_path();
  working_ = ((dir.empty() ? std::filesystem::path(".") : dir) /
              ("." + p.filename().string() + ".tmp." + std::to_string(::getpid())))
                 .string();
  const int fd = ::open(working_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, exists ? (st.st_mode & 07777) : 0666);
  if (fd < 0) {
    const int e = errno;
    throw InputError(option + " " + path + ": cannot write the file (" + os_error(e) + ")");
  }
  if (exists) (void)::fchmod(fd, st.st_mode & 07777);  // keep the old file's permissions
  file_ = ::fdopen(fd, "w");
  if (!file_) {
    const int e = errno;
    ::close(fd);
    ::unlink(working_.c_str());
    throw InputError(option + " " + path + ": cannot write the file (" + os_error(e) + ")");
  }
}

OutputFile::~OutputFile() {
  if (!file_) return;
  if (keep_partial_ && !error_) {
    try {
      commit();
      return;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "amcd: %s\n", e.what());
    }
    if (!file_) return;
  }
  std::fclose(file_);
  file_ = nullptr;
  if (!in_place_) ::unlink(working_.c_str());
}

void OutputFile::record_error(int error) noexcept {
  if (!error_) error_ = error ? error : EIO;
}

void OutputFile::flush() noexcept {
  if (!file_) return;
  errno = 0;
  if (std::fflush(file_) != 0 || std::ferror(file_)) record_error(errno);
}

void OutputFile::write(const std::string& text) noexcept {
  if (!file_) return;
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) record_error(errno);
}

void OutputFile::fail(const std::string& what, int error) {
  record_error(error);
  throw OutputError(option_ + " " + path_ + ": " + what + " (" + os_error(error) + ")" +
                    (in_place_ ? "" : "; the previous file, if any, is left as it was"));
}

void OutputFile::check() {
  if (!file_) return;
  flush();
  if (error_) fail("write failed", error_);
}

void OutputFile::commit() {
  if (!file_) return;
  check();
  std::FILE* f = file_;
  file_ = nullptr;  // closed below whatever happens
  errno = 0;
  // fsync: the bytes are on the disk before the name points at them (a device need not sync).
  if (!in_place_ && ::fsync(::fileno(f)) != 0) {
    const int e = errno;
    std::fclose(f);
    ::unlink(working_.c_str());
    fail("write failed (fsync)", e);
  }
  errno = 0;
  if (std::fclose(f) != 0) {
    const int e = errno;
    if (!in_place_) ::unlink(working_.c_str());
    fail("write failed (close)", e);
  }
  if (!in_place_ && std::rename(working_.c_str(), target_.c_str()) != 0) {
    const int e = errno;
    ::unlink(working_.c_str());
    fail("cannot move " + working_ + " into place", e);
  }
  committed_ = true;
}

OutputLock::OutputLock(const std::string& path, const std::string& option) {
  if (is_standard_output(path)) return;  // nothing to protect
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) return;  // a device: nothing to protect
  const std::string lock_path = path + ".lock";
  fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    const int e = errno;
    throw InputError(option + " " + path + ": cannot create the lock file " + lock_path + " (" + os_error(e) + ")");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    if (e == EWOULDBLOCK)
      throw InputError(option + " " + path + ": another run is writing this file (it holds the lock " + lock_path +
                       "); wait for it to finish or give another " + option);
    throw InputError(option + " " + path + ": cannot lock " + lock_path + " (" + os_error(e) + ")");
  }
}

OutputLock& OutputLock::operator=(OutputLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

bool readable_output(const std::string& path) {
  if (path.empty() || is_standard_output(path)) return false;
  struct stat st {};
  return ::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode);
}

bool same_file(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  if (is_standard_output(a) || is_standard_output(b)) return is_standard_output(a) && is_standard_output(b);
  struct stat sa {}, sb {};
  const bool ea = ::stat(a.c_str(), &sa) == 0, eb = ::stat(b.c_str(), &sb) == 0;
  if (ea && eb) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ea != eb) return false;  // one exists, the other not: different files
  std::error_code ec1, ec2;
  const auto ca = std::filesystem::weakly_canonical(a, ec1), cb = std::filesystem::weakly_canonical(b, ec2);
  return !ec1 && !ec2 && ca == cb;
}

void check_output_path(const std::pair<std::string, std::string>& output,
                       const std::vector<std::pair<std::string, std::string>>& others) {
  const auto& [option, path] = output;
  if (path.empty()) return;
  if (is_standard_output(path)) {
    for (const auto& [other_option, other_path] : others)
      if (is_standard_output(other_path))
        throw InputError(option + " - and " + other_option + " -: only one output can go to standard output "
                         "(nothing was written)");
    // Claimed now, before the command prints its report: the report goes to standard error and
    // standard output carries the one document (a picture written at the end included).
    if (std::FILE* f = open_standard_output()) std::fclose(f);
    return;
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw InputError(option + " " + path + ": is a directory, not a file");
  for (const auto& [other_option, other_path] : others)
    if (same_file(path, other_path))
      throw InputError(option + " " + path + " and " + other_option + " " + other_path +
                       " are the same file: give the output another name (nothing was written)");
}

std::unique_ptr<OutputFile> open_if_named(const std::string& path, const std::string& option) {
  if (path.empty()) return nullptr;
  return std::make_unique<OutputFile>(path, option);
}

std::string format_number(double v) {
  if (!std::isfinite(v)) return "";  // an empty cell: a diverged run's partial row (never text in a number column)
  if (v == 0.0) v = 0.0;  // no "-0"
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.16E", v);
  return buffer;
}

namespace {

std::string csv_header(const std::vector<Column>& columns) {
  std::string header;
  for (const Column& c : columns) header += (header.empty() ? "" : ",") + std::string(c.name);
  return header;
}

const std::string& interval_header() {
  static const std::string header = csv_header(interval_columns());
  return header;
}

const std::string& history_header() {
  static const std::string header = csv_header(history_columns());
  return header;
}

/// One row of `values`, count columns as whole numbers, the rest as format_number.
template <std::size_t N>
void write_row(std::FILE* f, const std::vector<Column>& columns, const std::array<double, N>& values) {
  for (std::size_t i = 0; i < N; ++i) {
    const char separator = i + 1 < N ? ',' : '\n';
    if (columns[i].count)
      std::fprintf(f, "%ld%c", static_cast<long>(values[i]), separator);
    else
      std::fprintf(f, "%s%c", format_number(values[i]).c_str(), separator);
  }
}

}  // namespace

const char* const kIntervalCsvHeader = interval_header().c_str();

void write_interval_row(std::FILE* f, const IntervalRow& r) { write_row(f, interval_columns(), interval_values(r)); }

const char* const kHistoryCsvHeader = history_header().c_str();

void write_history_row(std::FILE* f, const SampleRecord& s) { write_row(f, history_columns(), history_values(s)); }

}  // namespace amcd::apps
