#include "amcd/apps/input_files.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <sstream>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace amcd::apps {

namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

std::optional<std::string> read_file(const std::string& path, const std::string& what, std::size_t max_bytes,
                                     bool missing_ok) {
  const std::string name = what + " " + path;
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the type is checked on the descriptor.
  Descriptor d;
  d.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (d.fd < 0) {
    const int e = errno;
    if (e == ENOENT && missing_ok) return std::nullopt;
    if (e == ENOENT) throw InputError(name + ": no such file");
    throw InputError(name + ": cannot open the file (" + std::strerror(e) + ")");
  }
  struct stat st {};
  if (::fstat(d.fd, &st) != 0) throw InputError(name + ": cannot read the file (" + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode)) throw InputError(name + ": is " + kind_of(st.st_mode) + ", not a regular file");
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    throw InputError(name + ": the file is " + std::to_string(st.st_size) + " bytes, more than the limit of " +
                     std::to_string(max_bytes));
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size));
  std::size_t have = 0;
  for (;;) {
    if (have == text.size()) {  // the file may have grown since fstat
      if (text.size() >= max_bytes + 1) break;
      text.resize(std::min(max_bytes + 1, text.size() + 65536));
    }
    const ssize_t n = ::read(d.fd, text.data() + have, text.size() - have);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(name + ": cannot read the file (" + std::strerror(errno) + ")");
    }
    if (n == 0) break;
    have += static_cast<std::size_t>(n);
  }
  text.resize(have);
  if (have > max_bytes)
    throw InputError(name + ": the file is more than the limit of " + std::to_string(max_bytes) + " bytes");
  return text;
}

}  // namespace

std::string read_input_file(const std::string& path, const std::string& what, std::size_t max_bytes) {
  return *read_file(path, what, max_bytes, false);
}

std::optional<std::string> read_input_file_if_exists(const std::string& path, const std::string& what,
                                                     std::size_t max_bytes) {
  return read_file(path, what, max_bytes, true);
}

void check_toml_depth(std::string_view text, const std::string& path, int max_depth) {
  // Each open bracket or brace starts a level one deeper than its key; each dot of a key
  // outside strings adds a level. Values' dots (1.5) are counted too, harmlessly: one each.
  std::vector<int> levels;
  int dots = 0;
  long line = 1;
  auto refuse = [&]() {
    throw InputError(path + ":" + std::to_string(line) + ": nested more than " + std::to_string(max_depth) +
                     " levels deep (tables, arrays, inline tables, dotted keys): refused");
  };
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char ch = text[i];
    const int level = levels.empty() ? 0 : levels.back();
    switch (ch) {
      case '\n':
        ++line;
        dots = 0;
        break;
      case '#':
        while (i + 1 < n && text[i + 1] != '\n') ++i;
        break;
      case '"':
      case '\'': {
        const bool triple = i + 2 < n && text[i + 1] == ch && text[i + 2] == ch;
        const bool basic = ch == '"';
        i += triple ? 3 : 1;
        for (; i < n; ++i) {
          if (text[i] == '\n') {
            ++line;
            if (!triple) break;
          } else if (basic && text[i] == '\\') {
            if (i + 1 < n && text[i + 1] == '\n') ++line;
            ++i;
          } else if (text[i] == ch && (!triple || (i + 2 < n && text[i + 1] == ch && text[i + 2] == ch))) {
            if (triple) {
              i += 2;
              while (i + 1 < n && text[i + 1] == ch) ++i;  // up to two more quotes belong to the string
            }
            break;
          }
        }
        break;
      }
      case '[':
      case '{':
        levels.push_back(level + dots + 1);
        dots = 0;
        if (levels.back() > max_depth) refuse();
        break;
      case ']':
      case '}':
        if (!levels.empty()) levels.pop_back();
        dots = 0;
        break;
      case '=':
      case ',':
        dots = 0;
        break;
      case '.':
        if (level + ++dots > max_depth) refuse();
        break;
      default:
        break;
    }
  }
}

toml::table parse_toml_input(const std::string& path, const std::string& what) {
  const std::string text = read_input_file(path, what, kMaxTomlFileBytes);
  check_toml_depth(text, path);
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << path << ":" << e.source().begin.line << ": malformed TOML: " << e.description();
    throw InputError(msg.str());
  }
}

}  // namespace amcd::apps
