// The case file's controller tables: `[controller.axial]` / `[controller.radial]`
// (every loop of the axis group) and `[controller.axial.A]` ... (one station's loop), each with
// an ordered list of blocks `[[controller.axial.block]]` (type = "pd", "pid", "lead_lag",
// "notch", "low_pass", "synchronous", "zero_power"). The schema is in
// docs/guide/controller-blocks.md. Values in file units (Hz, dB, deg, in, the listing's gains).
#pragma once

#include <optional>
#include <string>

#include <toml++/toml.h>

#include "amcd/files/file_error.hpp"
#include "amcd/model/controller_blocks.hpp"
#include "amcd/model/parameters.hpp"

namespace amcd::files {

/// The controller described by the `controller` table of a parsed case file, or nullopt when the
/// file has none (the listing's PD then runs as before). `c` is the case the file builds (its dt,
/// spin range, PD gains for blocks that leave kp/kd out, bias current and nominal gap are used).
/// `source` names the file in messages. Throws InputError "FILE:LINE: key 'controller....': ..."
/// for an unknown block or key, a wrong type, a bad range, an unstable filter, a notch or
/// harmonic above Nyquist, and a zero_power block without permanent-magnet bias.
std::optional<blocks::ControllerDescription> read_controller_table(const toml::table& case_table,
                                                                   const std::string& source,
                                                                   const SimulationCase& c);

/// The controller of a TOML text holding `[controller.axial]` / `[controller.radial]` tables (as
/// in a case file; other keys refused), for the Python module's Case.set_controller. `source`
/// names the text in messages ("FILE:LINE: ..."); the nesting-depth limit applies. Throws
/// InputError; nullopt when the text has no controller table.
std::optional<blocks::ControllerDescription> read_controller_text(const std::string& text, const std::string& source,
                                                                  const SimulationCase& c);
/// Reads a case file (parse_toml_input) and its controller table.
std::optional<blocks::ControllerDescription> read_controller_file(const std::string& path, const SimulationCase& c);

}  // namespace amcd::files
