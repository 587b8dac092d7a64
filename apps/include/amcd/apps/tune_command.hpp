// `amcd tune`: PD gains and set points tuned with NLopt (or Ceres mode placement), every
// candidate verified in the nonlinear simulation.
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "amcd/apps/tune_plot.hpp"

namespace amcd::apps {

std::function<int()> add_tune_command(CLI::App& app);

}  // namespace amcd::apps
