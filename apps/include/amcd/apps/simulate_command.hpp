// `amcd simulate`: the listing's run, its report on stdout, CSV and history files.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>

namespace amcd::apps {

/// Registers the subcommand; the returned function runs it and gives the exit status.
std::function<int()> add_simulate_command(CLI::App& app);

}  // namespace amcd::apps
