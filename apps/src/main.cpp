// amcd: controller design workbench for the AMCD laboratory model.
// Exit status, decided here and only here: 0 done, 1 internal error (a bug), 2 bad input (every
// amcd::InputError: options, files, no equilibrium, gains the solvers cannot handle; and CLI11's
// parse errors), 3 touchdown (rim hit a pole face) or a diverged run (the command's own result).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "amcd/apps/case_options.hpp"
#include "amcd/apps/command_line.hpp"
#include "amcd/apps/option_checks.hpp"
#include "amcd/model/errors.hpp"

#ifndef AMCD_VERSION
#define AMCD_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace amcd::apps;
  CLI::App app{
      "amcd: controller design and optimization workbench for NASA's Annular Momentum Control Device (AMCD) "
      "laboratory model.\nLengths in inches, gains in the listing's units (A/ft, A*s/ft), currents in A, time in s.\n"
      "Exit status: 0 done, 1 internal error, 2 bad input, 3 touchdown (the rim hit a pole face)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("amcd ") + AMCD_VERSION, "print amcd's version and exit");
  const std::map<std::string, std::function<int()>> commands = add_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // A misspelled subcommand or option is named with the closest valid one; other errors
    // (a bad value, a missing required option) are CLI11's own message.
    if (const std::string unknown = unknown_name_message(app, argc, const_cast<const char* const*>(argv)); !unknown.empty()) {
      std::fprintf(stderr, "%s\n", printable(unknown).c_str());
      return kExitBadInput;
    }
    std::fprintf(stderr, "amcd: %s\nRun with --help for the options and their ranges.\n", printable(e.what()).c_str());
    return kExitBadInput;
  }
  for (CLI::App* sub : app.get_subcommands()) {
    // One line each, control characters escaped (a message may quote the user's input).
    auto fail = [&](int status, const char* kind, const char* what) {
      std::fprintf(stderr, "amcd %s: %s%s\n", sub->get_name().c_str(), kind, printable(what).c_str());
      return status;
    };
    try {
      return commands.at(sub->get_name())();
    } catch (const amcd::InputError& e) {  // every kind of bad input (amcd/model/errors.hpp)
      return fail(kExitBadInput, "", e.what());
    } catch (const std::exception& e) {
      return fail(kExitInternal, "internal error: ", e.what());
    }
  }
  return kExitInternal;
}
