// amcd: controller design workbench for the AMCD laboratory model.
// Exit status: 0 done, 1 internal error (a bug), 2 bad input (options, files, no equilibrium, gains
// the solvers cannot handle), 3 touchdown (rim hit a pole face) or a diverged run.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "amcd/apps/campbell_command.hpp"
#include "amcd/apps/case_options.hpp"
#include "amcd/apps/fit_command.hpp"
#include "amcd/apps/linearize_command.hpp"
#include "amcd/apps/option_checks.hpp"
#include "amcd/apps/simulate_command.hpp"
#include "amcd/apps/sweep_command.hpp"
#include "amcd/apps/tune_command.hpp"
#include "amcd/linearize/linear_model.hpp"
#include "amcd/model/equilibrium.hpp"
#include "amcd/optimize/measured_data.hpp"

#ifndef AMCD_VERSION
#define AMCD_VERSION "unknown"
#endif

namespace {

/// Edit distance between two names: insertions, deletions, substitutions and swaps of two
/// neighbouring characters each cost 1 (optimal string alignment), so "kaaa" is 1 from "kaa"
/// and "simualte" 1 from "simulate".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

/// The name of `names` closest to `given` by edit_distance (the first of equals).
std::string closest(const std::string& given, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const std::string& name : names)
    if (const std::size_t d = edit_distance(given, name); d < best_distance) best = name, best_distance = d;
  return best;
}

/// The long option names ("--kaa") a subcommand takes, its aliases included.
std::vector<std::string> long_options(const CLI::App& sub) {
  std::vector<std::string> names;
  for (const CLI::Option* option : sub.get_options())
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  names.push_back("--help");
  return names;
}

/// For a command line CLI11 refused: the first subcommand or option that does not exist, with
/// the closest valid name ("amcd: unknown subcommand 'simulte'; did you mean 'simulate'?").
/// "" when every name exists (the error is about a value or a missing option).
std::string unknown_name_message(const CLI::App& app, int argc, char** argv) {
  std::vector<std::string> subcommands;
  for (const CLI::App* sub : app.get_subcommands({})) subcommands.push_back(sub->get_name());
  int at = 1;
  while (at < argc && argv[at][0] == '-') ++at;  // amcd's own flags (--help, --version)
  if (at >= argc) return "";
  const std::string command = argv[at];
  const CLI::App* sub = nullptr;
  for (const CLI::App* s : app.get_subcommands({}))
    if (s->get_name() == command) sub = s;
  if (!sub) {
    std::string all;
    for (const std::string& name : subcommands) all += (all.empty() ? "" : ", ") + name;
    return "amcd: unknown subcommand '" + command + "'; did you mean '" + closest(command, subcommands) +
           "'? (subcommands: " + all + ")";
  }
  const std::vector<std::string> names = long_options(*sub);
  for (int i = at + 1; i < argc; ++i) {
    const std::string token = argv[i];
    if (token.size() < 3 || token.compare(0, 2, "--") != 0) continue;  // values, negative numbers, "--"
    const std::string name = token.substr(0, token.find('='));
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    return "amcd " + command + ": unknown option '" + name + "'; did you mean '" + closest(name, names) +
           "'? (amcd " + command + " --help lists the options)";
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace amcd::apps;
  CLI::App app{
      "amcd: controller design and optimization workbench for NASA's Annular Momentum Control Device (AMCD) "
      "laboratory model.\nLengths in inches, gains in the listing's units (A/ft, A*s/ft), currents in A, time in s.\n"
      "Exit status: 0 done, 1 internal error, 2 bad input, 3 touchdown (the rim hit a pole face)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("amcd ") + AMCD_VERSION, "print amcd's version and exit");
  std::map<std::string, std::function<int()>> commands;
  commands["simulate"] = add_simulate_command(app);
  commands["linearize"] = add_linearize_command(app);
  commands["campbell"] = add_campbell_command(app);
  commands["tune"] = add_tune_command(app);
  commands["fit-warp"] = add_fit_warp_command(app);
  commands["synth-data"] = add_synth_data_command(app);
  commands["sweep"] = add_sweep_command(app);
  add_option_checks(app);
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
    if (const std::string unknown = unknown_name_message(app, argc, argv); !unknown.empty()) {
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
    } catch (const InputError& e) {
      return fail(kExitBadInput, "", e.what());
    } catch (const std::invalid_argument& e) {  // ParameterError and the libraries' range checks
      return fail(kExitBadInput, "", e.what());
    } catch (const amcd::EquilibriumError& e) {  // the case has no equilibrium: a property of the input
      return fail(kExitBadInput, "", e.what());
    } catch (const amcd::linearize::LinearizationError& e) {
      return fail(kExitBadInput, "", e.what());
    } catch (const amcd::optimize::DataError& e) {
      return fail(kExitBadInput, "", e.what());
    } catch (const std::exception& e) {
      return fail(kExitInternal, "internal error: ", e.what());
    }
  }
  return kExitInternal;
}
