// matio and libhdf5 parse hostile files in a child process: a malformed MAT-file or HDF5
// structure that crashes or hangs the library (libhdf5 1.10 can fault on a damaged global heap)
// becomes a DataError, not a crash of amcd. The child sends the vectors back through a pipe.
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "amcd/optimize/measured_data.hpp"
#include "measured_binary.hpp"

namespace amcd::optimize {
namespace {

void put(std::string& out, const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); }
void put_text(std::string& out, const std::string& s) {
  const std::uint64_t n = s.size();
  put(out, &n, sizeof n);
  out += s;
}

// The child's message: 'E' and the error, or 'V' and the vectors.
std::string encode(const std::function<std::vector<NamedVector>()>& read) {
  std::string out;
  try {
    const std::vector<NamedVector> v = read();
    out.assign(1, 'V');
    const std::uint64_t count = v.size();
    put(out, &count, sizeof count);
    for (const NamedVector& x : v) {
      put_text(out, x.name);
      put_text(out, x.label);
      const std::uint64_t n = x.values.size();
      put(out, &n, sizeof n);
      put(out, x.values.data(), n * sizeof(double));
    }
  } catch (const std::exception& e) {
    out = std::string("E") + e.what();
  }
  return out;
}

// Reads the message back (`at`: where the next field starts); false if it is cut short.
struct Decoder {
  const std::string& s;
  std::size_t at = 1;
  bool get(void* p, std::size_t n) {
    if (s.size() - at < n) return false;
    std::memcpy(p, s.data() + at, n);
    at += n;
    return true;
  }
  bool text(std::string& t) {
    std::uint64_t n = 0;
    if (!get(&n, sizeof n) || s.size() - at < n) return false;
    t.assign(s, at, n);
    at += n;
    return true;
  }
};

std::vector<NamedVector> decode(const std::string& s, const std::string& path) {
  if (!s.empty() && s[0] == 'E') throw DataError(s.substr(1));
  Decoder d{s};
  std::uint64_t count = 0;
  std::vector<NamedVector> out;
  bool ok = !s.empty() && s[0] == 'V' && d.get(&count, sizeof count) && count < 1000;
  for (std::uint64_t i = 0; ok && i < count; ++i) {
    NamedVector v;
    std::uint64_t n = 0;
    ok = d.text(v.name) && d.text(v.label) && d.get(&n, sizeof n) && n <= (s.size() - d.at) / sizeof(double);
    if (!ok) break;
    v.values.resize(n);
    ok = d.get(v.values.data(), n * sizeof(double));
    out.push_back(std::move(v));
  }
  if (!ok) throw DataError(path + ": the file's reader stopped without an answer (a malformed MAT-file or HDF5 file)");
  return out;
}

// Everything the child writes to `fd` until it closes it, within `seconds`; false on timeout.
bool read_all(int fd, std::string& out, int seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  char buffer[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now()).count();
    if (left <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;
    out.append(buffer, static_cast<std::size_t>(n));
  }
}

}  // namespace

std::vector<NamedVector> read_isolated(const std::string& path, const std::function<std::vector<NamedVector>()>& read) {
  int fds[2];
  if (::pipe(fds) != 0) return read();  // no pipe: read here
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return read();
  }
  if (child == 0) {
    ::close(fds[0]);
    const rlimit no_core{0, 0};  // a fault here leaves no core file behind
    ::setrlimit(RLIMIT_CORE, &no_core);
    const std::string message = encode(read);
    for (std::size_t at = 0; at < message.size();) {
      const ssize_t n = ::write(fds[1], message.data() + at, message.size() - at);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      at += static_cast<std::size_t>(n);
    }
    ::_exit(0);  // no atexit handlers, no stdio flush of the parent's buffers
  }
  ::close(fds[1]);
  std::string message;
  const bool finished = read_all(fds[0], message, kBinaryReadSeconds);
  ::close(fds[0]);
  if (!finished) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (!finished)
    throw DataError(path + ": reading the file took more than " + std::to_string(kBinaryReadSeconds) +
                    " s: stopped (a malformed MAT-file or HDF5 file?)");
  if (WIFSIGNALED(status))
    throw DataError(path + ": the file's reader (matio or libhdf5) failed on signal " + std::to_string(WTERMSIG(status)) +
                    ": a malformed MAT-file or HDF5 file");
  return decode(message, path);
}

}  // namespace amcd::optimize
