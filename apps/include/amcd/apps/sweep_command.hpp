// `amcd sweep`: grid and Monte Carlo studies of full nonlinear runs, on threads and (when
// built with MPI) across ranks, streamed to a CSV that --resume completes. The study engine
// (cases, runs, statuses, summary) is amcd/optimize/study.hpp; this door reads the TOML
// study file, writes the files, resumes, moves rows between MPI ranks and plots.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "amcd/files/study_file.hpp"
#include "amcd/optimize/study.hpp"

namespace amcd::apps {

/// The check --resume makes of each kept row of an existing output (one line, no newline):
/// "" for a row this study writes, read into *r; otherwise why it is not kept, with
/// *out_of_range set for a well-formed case number outside the study. Exposed for the fuzz
/// target (tests/fuzz/resume_rows_fuzz.cpp).
std::string check_kept_row(const optimize::StudySpec& s, const std::string& line, optimize::CaseResult* r,
                           bool* out_of_range);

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

std::function<int()> add_sweep_command(CLI::App& app);

}  // namespace amcd::apps
