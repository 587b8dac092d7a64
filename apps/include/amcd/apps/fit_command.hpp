// `amcd fit-warp` (rim-warp amplitudes fitted to measured data with Ceres) and
// `amcd synth-data` (simulated lab data with known warp and seeded noise).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "amcd/apps/fit_plot.hpp"
#include "amcd/optimize/measured_data.hpp"
#include "amcd/optimize/warp_fit.hpp"

namespace amcd::apps {

std::function<int()> add_fit_warp_command(CLI::App& app);
std::function<int()> add_synth_data_command(CLI::App& app);

}  // namespace amcd::apps
