// Case files: a TOML table of case keys (the command line's long option names with underscores,
// in file units) applied to a case, and the controller tables beside them.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "amcd/files/file_error.hpp"
#include "amcd/model/parameters.hpp"

namespace amcd::files {

/// Applies a TOML table of case keys (as in a case file or a study's [case]) to `c`.
/// `source` names the file in messages ("FILE:LINE: key ..."). Throws FileError.
void apply_case_table(const toml::table& table, const std::string& source, SimulationCase& c);

/// Reads and applies a TOML case file (or a study file's [case]). Throws FileError naming the
/// file and line.
void apply_case_file(const std::string& path, SimulationCase& c);

/// The case table of a parsed case file: the file itself, or a study file's [case].
const toml::table& case_table_of(const toml::table& file);

}  // namespace amcd::files
