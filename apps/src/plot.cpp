#include "amcd/apps/plot.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace amcd::apps {

std::string gnuplot_quote(const std::string& path) {
  std::string out = "'";
  for (char ch : path) {
    if (ch == '\'') out += "''";
    else out += ch;
  }
  return out + "'";
}

std::vector<std::string> gnuplot_legend(const std::string& script) {
  std::vector<std::string> entries;
  std::size_t start = 0;
  while (start < script.size()) {
    std::size_t end = script.find('\n', start);
    if (end == std::string::npos) end = script.size();
    const std::string line = script.substr(start, end - start);
    start = end + 1;
    if (line.rfind("plot ", 0) != 0) continue;
    for (std::size_t at = line.find(" title '"); at != std::string::npos; at = line.find(" title '", at + 1)) {
      std::string title;
      std::size_t i = at + 8;
      for (; i < line.size(); ++i) {
        if (line[i] == '\'' && i + 1 < line.size() && line[i + 1] == '\'') title += '\'', ++i;  // '' is a quote
        else if (line[i] == '\'') break;
        else title += line[i];
      }
      if (!title.empty()) entries.push_back(title);
    }
  }
  return entries;
}

std::string run_gnuplot(const std::string& script) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    return "gnuplot is not installed (Debian package gnuplot-nox); the tables are written, the plot is not";
  std::FILE* pipe = popen("gnuplot 1>&2", "w");
  if (!pipe) return "cannot start gnuplot";
  std::fputs(script.c_str(), pipe);
  const int status = pclose(pipe);
  if (status != 0) return "gnuplot failed (status " + std::to_string(status) + ")";
  return "";
}

}  // namespace amcd::apps
