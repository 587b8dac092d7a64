// `amcd linearize`: the linear models at one spin rate.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace amcd::apps {

std::function<int()> add_linearize_command(CLI::App& app);

}  // namespace amcd::apps
