// `amcd sweep`: grid and Monte Carlo studies of full nonlinear runs, on threads and (when
// built with MPI) across ranks, streamed to a CSV that --resume completes. The study engine
// (cases, runs, statuses, summary) is amcd/optimize/study.hpp; this door reads the TOML
// study file, writes the files, resumes, moves rows between MPI ranks and plots.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "amcd/apps/sweep_plot.hpp"
#include "amcd/files/study_file.hpp"
#include "amcd/optimize/study.hpp"

namespace amcd::apps {

/// The check --resume makes of each kept row of an existing output (one line, no newline):
/// "" for a row this study writes, read into *r; otherwise why it is not kept, with
/// *out_of_range set for a well-formed case number outside the study. Exposed for the fuzz
/// target (tests/fuzz/resume_rows_fuzz.cpp).
std::string check_kept_row(const optimize::StudySpec& s, const std::string& line, optimize::CaseResult* r,
                           bool* out_of_range);

std::function<int()> add_sweep_command(CLI::App& app);

}  // namespace amcd::apps
