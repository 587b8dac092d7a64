#include "amcd/apps/plot.hpp"

#include <cstdio>
#include <cstdlib>

namespace amcd::apps {

std::string gnuplot_quote(const std::string& path) {
  std::string out = "'";
  for (char ch : path) {
    if (ch == '\'') out += "''";
    else out += ch;
  }
  return out + "'";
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
