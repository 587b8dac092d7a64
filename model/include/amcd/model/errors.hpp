/// \file
/// The one base class of bad input, amcd::InputError.
#pragma once

#include <stdexcept>

namespace amcd {

/// Bad input: an option, case-file, study or data value out of range or malformed, a file that
/// cannot be read or written, a case with no equilibrium, gains the linear analysis cannot
/// handle. The message names what is wrong (the option, the file and line) and the valid range.
/// Each kind derives from it (ParameterError, EquilibriumError, linearize::LinearizationError,
/// optimize::DataError, apps::InputError and apps::OutputError), and each door catches it once:
/// the command line exits 2 (apps/src/main.cpp), the Python module raises ValueError. Derived
/// from std::invalid_argument, so a caller that catches that keeps working.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace amcd
