// The `amcd` command line as one CLI11 app: every subcommand, the option checks they share
// (option_checks.hpp), and the message for a misspelled subcommand or option. `amcd`'s main
// and the command-line fuzz target build the same app.
#pragma once

#include <functional>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

namespace amcd::apps {

/// Registers every subcommand and the shared option checks on `app`; returns each subcommand's
/// action (run after a successful parse) by name. The actions own the storage the options parse
/// into: keep the map alive while `app` parses.
std::map<std::string, std::function<int()>> add_commands(CLI::App& app);

/// For a command line CLI11 refused: the first subcommand or option that does not exist, with
/// the closest valid name ("amcd: unknown subcommand 'simulte'; did you mean 'simulate'?").
/// "" when every name exists (the error is about a value or a missing option).
std::string unknown_name_message(const CLI::App& app, int argc, const char* const* argv);

}  // namespace amcd::apps
