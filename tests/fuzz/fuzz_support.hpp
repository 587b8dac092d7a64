// Shared by the fuzz targets: the parsers read files, so each input is written to one
// temporary file per process (created on first use, removed at exit) and parsed from there.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace amcd::fuzz {

/// The process's scratch file, rewritten with `data` (truncated first). Its name ends in
/// `suffix` (".toml", ".csv"). An I/O failure here is the harness's, not the parser's: it
/// throws std::system_error, which no target catches (the run fails).
inline const std::string& write_input(const std::uint8_t* data, std::size_t size, const char* suffix) {
  static const std::string path = [suffix] {
    std::string p = (std::filesystem::temp_directory_path() / "amcd_fuzz_XXXXXX").string() + suffix;
    const int fd = ::mkstemps(p.data(), static_cast<int>(std::strlen(suffix)));
    if (fd < 0) throw std::system_error(errno, std::generic_category(), "mkstemps " + p);
    ::close(fd);
    static std::string to_remove;
    to_remove = p;
    std::atexit([] { ::unlink(to_remove.c_str()); });
    return p;
  }();
  const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "open " + path);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      throw std::system_error(e, std::generic_category(), "write " + path);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw std::system_error(errno, std::generic_category(), "close " + path);
  return path;
}

}  // namespace amcd::fuzz
