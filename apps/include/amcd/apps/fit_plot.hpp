// The picture of a warp fit (`amcd fit-warp --plot`): data, fitted model and residuals.
#pragma once

#include <string>
#include <vector>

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

}  // namespace amcd::apps
