// `amcd campbell`: eigenvalues versus spin rate for the continuous, sampled and simulation
// models (a Campbell diagram).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace amcd::apps {

std::function<int()> add_campbell_command(CLI::App& app);

}  // namespace amcd::apps
