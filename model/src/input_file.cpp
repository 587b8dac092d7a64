#include "amcd/model/input_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace amcd {

namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a device (character special file)";
  if (S_ISBLK(mode)) return "a device (block special file)";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

InputFileRead failed(std::string why) {
  InputFileRead r;
  r.error = std::move(why);
  return r;
}

}  // namespace

InputFileRead read_regular_file(const std::string& path, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the type is checked on the descriptor.
  Descriptor d;
  d.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (d.fd < 0) {
    const int e = errno;
    if (e == ENOENT) {
      InputFileRead r = failed("no such file");
      r.missing = true;
      return r;
    }
    return failed(std::string("cannot open the file (") + std::strerror(e) + ")");
  }
  struct stat st {};
  if (::fstat(d.fd, &st) != 0) return failed(std::string("cannot read the file (") + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode)) return failed(std::string("is ") + kind_of(st.st_mode) + ", not a regular file");
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    return failed("the file is " + std::to_string(st.st_size) + " bytes, more than the limit of " +
                  std::to_string(max_bytes));
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size));
  std::size_t have = 0;
  for (;;) {
    if (have == text.size()) {  // the file may have grown since fstat: read on, up to one byte past the limit
      if (text.size() >= max_bytes + 1) break;
      text.resize(std::min(max_bytes + 1, text.size() + 65536));
    }
    const ssize_t n = ::read(d.fd, text.data() + have, text.size() - have);
    if (n < 0) {
      if (errno == EINTR) continue;
      return failed(std::string("cannot read the file (") + std::strerror(errno) + ")");
    }
    if (n == 0) break;
    have += static_cast<std::size_t>(n);
  }
  if (have > max_bytes) return failed("the file is more than the limit of " + std::to_string(max_bytes) + " bytes");
  text.resize(have);
  InputFileRead r;
  r.text = std::move(text);
  return r;
}

}  // namespace amcd
