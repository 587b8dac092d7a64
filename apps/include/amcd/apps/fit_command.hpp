// `amcd fit-warp` (rim-warp amplitudes fitted to measured data with Ceres) and
// `amcd synth-data` (simulated lab data with known warp and seeded noise).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "amcd/optimize/measured_data.hpp"
#include "amcd/optimize/warp_fit.hpp"

namespace amcd::apps {

/// The fit's picture: the gnuplot script that draws it, and what it shows (for the tests).
struct FitPlot {
  std::string file;                 // the PNG
  std::string script;               // gnuplot input (the data inline)
  std::vector<std::string> panels;  // one per fitted column (sensor), in order
  std::vector<std::string> legend;  // the legend entries of each panel: measured, fitted (per run)
};

/// One panel per fitted column (sensor): the measured points and the fitted model, each run in
/// its own colour, with the residuals (fitted - measured) in a strip below, against RPM
/// (per-interval tables) or TIME (histories).
FitPlot fit_plot(const std::vector<optimize::MeasuredRun>& runs, const optimize::WarpFitResult& result,
                 const std::string& file);

std::function<int()> add_fit_warp_command(CLI::App& app);
std::function<int()> add_synth_data_command(CLI::App& app);

}  // namespace amcd::apps
