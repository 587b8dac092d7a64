// The case options every subcommand shares: one table of parameters, read from the
// command line (--name, inches for lengths) and from TOML case files (name with
// underscores), applied in order: listing defaults, then the file, then the command line.
#pragma once

#include <optional>
#include "amcd/model/errors.hpp"
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <toml++/toml.h>

#include "amcd/model/case_parameters.hpp"
#include "amcd/model/parameters.hpp"

namespace amcd::apps {

/// Bad user input found by the command line (an option combination, a file): amcd::InputError's
/// kind for the doors; exits with status 2 and this message.
class InputError : public amcd::InputError {
 public:
  using amcd::InputError::InputError;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;   // a bug: please report
inline constexpr int kExitBadInput = 2;   // bad option, case file, output file, no equilibrium
inline constexpr int kExitTouchdown = 3;  // the rim hit a pole face or the run diverged

/// A library message naming option fields (rpm_step, iso_ab) rewritten with their command-line
/// flags (--rpm-step, --iso-ab): the first whole-word occurrence of each listed field.
std::string with_flags(std::string message, const std::vector<std::string>& fields);

/// Everything `simulate`-style commands read before building a case.
struct CaseOptions {
  std::string config_file;
  std::vector<double> values;           // one per numeric parameter, in table order
  std::vector<CLI::Option*> options;    // the CLI11 option of each numeric parameter
  std::string integrator = "ab2";
  CLI::Option* integrator_option = nullptr;
  std::string trig = "library";
  CLI::Option* trig_option = nullptr;
  int substeps = 1;
  CLI::Option* substeps_option = nullptr;
  bool fix_radial = false;
  CLI::Option* fix_radial_option = nullptr;
  std::vector<std::string> harmonics;  // "ORDER,AMPLITUDE_IN,PHASE_DEG" each
  CLI::Option* harmonics_option = nullptr;
};

/// Which case options a subcommand offers. kModel leaves out those only a run uses (its length,
/// prints, start and end speeds, touchdown, work bound, set-point steps, extra warp harmonics),
/// for the commands that analyse the model at an operating point (linearize); a case file may
/// still carry them (one file serves every command).
enum class CaseOptionSet { kAll, kModel };

/// Whether `key` (a case parameter's) is offered by kModel.
bool model_case_option(const std::string& key);

/// Registers the case options (--dt ... --config) on a subcommand.
void add_case_options(CLI::App& app, CaseOptions& options, CaseOptionSet set = CaseOptionSet::kAll);

/// Defaults, then --config FILE, then explicit options. Throws InputError.
/// `validate` false: leave the check to the caller (fit-warp takes the spin schedule from the data).
SimulationCase build_case(const CaseOptions& options, bool validate = true);



}  // namespace amcd::apps
