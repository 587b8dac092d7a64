// amcd: controller design workbench for the AMCD laboratory model.
// Exit status: 0 done, 1 internal error (a bug), 2 bad input (options, files, no equilibrium, gains
// the solvers cannot handle), 3 touchdown (rim hit a pole face) or a diverged run.
#include <cstdio>
#include <exception>
#include <functional>
#include <map>

#include <CLI/CLI.hpp>

#include "amcd/apps/campbell_command.hpp"
#include "amcd/apps/case_options.hpp"
#include "amcd/apps/fit_command.hpp"
#include "amcd/apps/linearize_command.hpp"
#include "amcd/apps/simulate_command.hpp"
#include "amcd/apps/sweep_command.hpp"
#include "amcd/apps/tune_command.hpp"
#include "amcd/linearize/linear_model.hpp"
#include "amcd/model/equilibrium.hpp"
#include "amcd/optimize/measured_data.hpp"

int main(int argc, char** argv) {
  using namespace amcd::apps;
  CLI::App app{
      "amcd: controller design and optimization workbench for NASA's Annular Momentum Control Device (AMCD) "
      "laboratory model.\nLengths in inches, gains in the listing's units (A/ft, A*s/ft), currents in A, time in s.\n"
      "Exit status: 0 done, 1 internal error, 2 bad input, 3 touchdown (the rim hit a pole face)."};
  app.require_subcommand(1);
  std::map<std::string, std::function<int()>> commands;
  commands["simulate"] = add_simulate_command(app);
  commands["linearize"] = add_linearize_command(app);
  commands["campbell"] = add_campbell_command(app);
  commands["tune"] = add_tune_command(app);
  commands["fit-warp"] = add_fit_warp_command(app);
  commands["synth-data"] = add_synth_data_command(app);
  commands["sweep"] = add_sweep_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "amcd: %s\nRun with --help for the options and their ranges.\n", e.what());
    return kExitBadInput;
  }
  for (CLI::App* sub : app.get_subcommands()) {
    try {
      return commands.at(sub->get_name())();
    } catch (const InputError& e) {
      std::fprintf(stderr, "amcd %s: %s\n", sub->get_name().c_str(), e.what());
      return kExitBadInput;
    } catch (const std::invalid_argument& e) {  // ParameterError and the libraries' range checks
      std::fprintf(stderr, "amcd %s: %s\n", sub->get_name().c_str(), e.what());
      return kExitBadInput;
    } catch (const amcd::EquilibriumError& e) {  // the case has no equilibrium: a property of the input
      std::fprintf(stderr, "amcd %s: %s\n", sub->get_name().c_str(), e.what());
      return kExitBadInput;
    } catch (const amcd::linearize::LinearizationError& e) {
      std::fprintf(stderr, "amcd %s: %s\n", sub->get_name().c_str(), e.what());
      return kExitBadInput;
    } catch (const amcd::optimize::DataError& e) {
      std::fprintf(stderr, "amcd %s: %s\n", sub->get_name().c_str(), e.what());
      return kExitBadInput;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "amcd %s: internal error: %s\n", sub->get_name().c_str(), e.what());
      return kExitInternal;
    }
  }
  return kExitInternal;
}
