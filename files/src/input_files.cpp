#include "amcd/files/input_files.hpp"

#include <sstream>
#include <utility>
#include <vector>

#include "amcd/model/input_file.hpp"

namespace amcd::files {

namespace {

std::optional<std::string> read_file(const std::string& path, const std::string& what, std::size_t max_bytes,
                                     bool missing_ok) {
  InputFileRead r = read_regular_file(path, max_bytes);
  if (r.text) return std::move(r.text);
  if (r.missing && missing_ok) return std::nullopt;
  throw FileError(what + " " + path + ": " + r.error);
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
    throw FileError(path + ":" + std::to_string(line) + ": nested more than " + std::to_string(max_depth) +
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

toml::table parse_toml_text(const std::string& text, const std::string& source) {
  check_toml_depth(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source << ":" << e.source().begin.line << ": malformed TOML: " << e.description();
    throw FileError(msg.str());
  }
}

toml::table parse_toml_input(const std::string& path, const std::string& what) {
  return parse_toml_text(read_input_file(path, what, kMaxTomlFileBytes), path);
}

}  // namespace amcd::files
