// Helpers shared by the tests: CSV tables and running the amcd binary.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace amcd::testing {

struct Table {
  std::vector<std::string> comments;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    throw std::runtime_error("no column " + name);
  }
};

inline std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

/// Reads a CSV with a header; '#' lines are comments. Lenient: a cell that is not a number
/// (a status word, an empty cell) reads as NaN instead of throwing.
inline Table read_csv(const std::string& path, bool lenient = false) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Table t;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      t.comments.push_back(line);
      continue;
    }
    if (t.header.empty()) {
      t.header = split(line);
      continue;
    }
    std::vector<double> row;
    for (const auto& cell : split(line)) {
      try {
        row.push_back(std::stod(cell));
      } catch (const std::exception&) {
        if (!lenient) throw;
        row.push_back(std::numeric_limits<double>::quiet_NaN());
      }
    }
    t.rows.push_back(row);
  }
  return t;
}

inline Table read_csv_lenient(const std::string& path) { return read_csv(path, true); }

// A GoogleTest parameter name from free text: runs of characters other than letters and digits
// become one '_' ("direct-l+bobyqa" -> "direct_l_bobyqa", "0.0015" -> "0_0015"). Parameterized
// tests name their instances with it so ctest names are stable and readable.
inline std::string test_name(const std::string& text) {
  std::string name;
  for (const char ch : text) {
    const bool keep = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9');
    if (keep) name += ch;
    else if (!name.empty() && name.back() != '_') name += '_';
  }
  while (!name.empty() && name.back() == '_') name.pop_back();
  return name;
}

inline std::string data_path(const std::string& name) { return std::string(AMCD_TEST_DATA_DIR) + "/" + name; }

inline std::string temp_path(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/amcd_test_" + std::to_string(::getpid()) + "_" + name;
}

/// Starts `amcd sweep --study STUDY --out OUT --threads 1 --no-plot` in a child process,
/// stdout and stderr discarded; returns its pid (the caller waits for or kills it).
inline pid_t start_sweep(const std::string& study, const std::string& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    execl(AMCD_BINARY, AMCD_BINARY, "sweep", "--study", study.c_str(), "--out", out.c_str(), "--threads", "1",
          "--no-plot", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

/// Polls `path` every 2 ms, at most `polls` times, until it has at least `lines` lines.
inline void wait_for_lines(const std::string& path, int lines, int polls) {
  for (int i = 0; i < polls; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::ifstream in(path);
    int count = 0;
    std::string line;
    while (std::getline(in, line)) ++count;
    if (count >= lines) return;
  }
}

struct CommandResult {
  int status = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Writes `text` to `path` (a test's input file).
inline void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// Whether `text` holds `part`.
inline bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// The lines of `text`, without their newlines (a last line without one included).
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    out.push_back(text.substr(pos, end - pos));
    pos = end == std::string::npos ? text.size() : end + 1;
  }
  return out;
}

/// `lines` joined, each ended by a newline.
inline std::string join_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

/// Runs `amcd ARGS`, capturing stdout and stderr; status is the exit code.
inline CommandResult run_amcd(const std::string& args) {
  static int counter = 0;
  const std::string tag = std::to_string(++counter);
  const std::string out = temp_path("out" + tag), err = temp_path("err" + tag);
  const std::string command = std::string(AMCD_BINARY) + " " + args + " >" + out + " 2>" + err + " </dev/null";
  const int raw = std::system(command.c_str());
  CommandResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

}  // namespace amcd::testing
