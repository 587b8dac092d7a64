// The picture of a tuning (`amcd tune --plot`): baseline against tuned, per print interval.
#pragma once

#include <string>

namespace amcd::apps {

/// The gnuplot script of `tune --plot`: baseline and tuned GPPP (top) and GPRMS (bottom)
/// against rpm, read from the --intervals table.
std::string tune_plot_script(const std::string& intervals_file, const std::string& plot_file, const std::string& method);

}  // namespace amcd::apps
