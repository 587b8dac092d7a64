/// \file
/// The case's parameters by name: one table (key, description with the listing's symbol and
/// unit, valid range, get, set) that serves the command line (--key-with-dashes), case files
/// (key_with_underscores), design variables, studies, the warp fit and the Python module.
/// Values are in file units: inches for lengths, degrees for phases, the listing's units
/// otherwise (A/ft, A*s/ft, slug, lb, s).
#pragma once

#include <functional>
#include "amcd/model/errors.hpp"
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "amcd/model/parameters.hpp"

namespace amcd {

/// A bad parameter name or value; the message names the parameter and its valid range.
class ParameterError : public InputError {
 public:
  using InputError::InputError;
};

/// The values a numeric case parameter accepts.
enum class ParameterRange {
  kFinite,       ///< any finite value
  kPositive,     ///< > 0
  kNonNegative,  ///< >= 0
  kNegative,     ///< < 0
};

/// One numeric case parameter: its key, what it is, its unit and range, and how to read and
/// write it in a case (file units).
struct CaseParameter {
  const char* key;          ///< case-file key; the option is "--" + key with '_' -> '-'
  const char* description;  ///< with the listing's symbol and the unit
  const char* unit;         ///< "in", "A/ft", "s", ...
  ParameterRange range;     ///< the values it accepts
  std::function<double(const SimulationCase&)> get;  ///< its value in a case, file units
  std::function<void(SimulationCase&, double)> set;  ///< sets it in a case, file units, unchecked
};

/// The numeric parameters, in the order the help lists them.
const std::vector<CaseParameter>& case_parameters();

/// The numeric parameter with this key (dashes or underscores), or nullptr.
const CaseParameter* find_case_parameter(std::string_view key);

/// Every key a case accepts: the numeric ones, then integrator, substeps, fix_radial, warp_harmonics.
std::vector<std::string> case_keys();

/// The range in words: "a finite number", "a finite number > 0", "a finite number >= 0",
/// "a finite number < 0".
const char* range_text(ParameterRange range);
/// True if `value` is finite and within `range`.
bool in_range(ParameterRange range, double value);

/// True for a controller block's field by name (a key with a dot: "axial.notch.frequency",
/// "radial.B.pid.ki"); set_case_parameter and get_case_parameter take them for a case with
/// controller blocks (blocks::ControllerDescription::set/get; ranges checked when the case is).
bool is_controller_parameter(std::string_view key);

/// Sets a numeric parameter by key, value in file units. Setting nominal_gap also moves
/// touchdown_gap while it still equals the nominal gap. Throws ParameterError prefixed with
/// `where` (default: the key) on an unknown key or an out-of-range value.
void set_case_parameter(SimulationCase& c, std::string_view key, double value, const std::string& where = "");

/// A numeric parameter's value in file units. Throws ParameterError on an unknown key.
double get_case_parameter(const SimulationCase& c, std::string_view key);

/// The integrator by name ("ab2" or "rk4"); throws ParameterError.
void set_integrator(SimulationCase& c, std::string_view name, const std::string& where = "integrator");
/// Plant steps per controller sample, a whole number in 1..10000; throws ParameterError.
void set_substeps(SimulationCase& c, double substeps, const std::string& where = "substeps");
/// The warp's sin and cos: "library" (the listing's numbers) or "polynomial" (trig.hpp,
/// vectorized in a batch, within 1 ulp); ParameterError otherwise.
void set_trigonometry(SimulationCase& c, std::string_view name, const std::string& where = "trig");
/// The trigonometry's case-file name: "library" or "polynomial".
const char* trigonometry_name(Trigonometry trigonometry);
/// Appends an extra axial warp harmonic: order 1..8, amplitude in inches, phase in degrees.
void add_warp_harmonic(SimulationCase& c, double order, double amplitude_in, double phase_deg,
                       const std::string& where = "warp_harmonics");
/// Parses "ORDER,AMPLITUDE_IN,PHASE_DEG" and appends it; throws ParameterError.
void add_warp_harmonic(SimulationCase& c, const std::string& spec, const std::string& where = "warp_harmonics");

/// Shortest text that reads back as the same double ("0.025", "5965").
std::string describe_value(double value);

}  // namespace amcd
