// The reference pages of the manual (docs/reference/), generated from the tables the code
// runs on, so that nothing is typed twice: the case keys (case_parameters() and the case
// options of the command line), the simulator's output columns (interval_columns(),
// history_columns()) and every subcommand's options (the CLI11 app of add_commands()).
// `amcd_reference DIR` writes them; the test docs.reference checks the committed pages equal them.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace amcd::apps {

/// docs/reference/case-keys.md: every case key with its option, value, meaning and unit, default.
std::string case_keys_page(const CLI::App& app);
/// docs/reference/columns.md: the interval and history tables' columns with units and meanings.
std::string columns_page();
/// docs/reference/options.md: every subcommand's options, by group, with their help.
std::string options_page(const CLI::App& app);

}  // namespace amcd::apps
