// The picture of a finished sweep (`amcd sweep --plot`): heat maps, metric lines or histograms.
#pragma once

#include <string>
#include <vector>

#include "amcd/files/study_file.hpp"
#include "amcd/optimize/study.hpp"

namespace amcd::apps {

/// A sweep's picture: the gnuplot script that draws it, and what it shows (for the tests).
struct SweepPlot {
  std::string file;                 // the PNG
  std::string script;               // gnuplot input (the data inline)
  std::vector<std::string> panels;  // panel titles, in order
  std::vector<std::string> legend;  // legend entries, in order
};

/// The PNG a sweep draws when --plot is not given: OUT without .csv, + "_heatmaps.png" (a grid
/// of two or more parameters), "_metrics.png" (one parameter) or "_histograms.png" (Monte Carlo).
std::string default_plot_file(const optimize::StudySpec& spec, const std::string& out);

/// The picture of a finished study: heat maps of each metric over the first two grid parameters
/// (filled cells on the grid nodes, failed cases marked), each metric against a single grid
/// parameter, or histograms of each metric (Monte Carlo) with the pass/fail limits and the yield.
SweepPlot sweep_plot(const files::Study& study, const std::string& file, const std::vector<optimize::CaseResult>& rows,
                     const optimize::StudySummary& summary);

}  // namespace amcd::apps
