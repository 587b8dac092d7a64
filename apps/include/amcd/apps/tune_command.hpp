// `amcd tune`: PD gains and set points tuned with NLopt (or Ceres mode placement), every
// candidate verified in the nonlinear simulation.
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace amcd::apps {

std::function<int()> add_tune_command(CLI::App& app);

/// The gnuplot script of `tune --plot`: baseline and tuned GPPP (top) and GPRMS (bottom)
/// against rpm, read from the --intervals table.
std::string tune_plot_script(const std::string& intervals_file, const std::string& plot_file, const std::string& method);

}  // namespace amcd::apps
