// `amcd linearize` (the linear models at one spin rate) and `amcd campbell` (eigenvalues
// versus spin rate for the continuous, sampled and simulation models).
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace amcd::apps {

std::function<int()> add_linearize_command(CLI::App& app);
std::function<int()> add_campbell_command(CLI::App& app);

}  // namespace amcd::apps
