// Reading the command line's input files safely: regular files only (a FIFO, a directory or
// a device is refused at once, never read or waited on) and a size limit (both in
// amcd/model/input_file.hpp, shared with the measured-data reader), and, for TOML, a
// nesting-depth limit checked before the parser sees the text (deep nesting would overflow
// the parser's stack).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "amcd/files/file_error.hpp"

namespace amcd::files {

inline constexpr std::size_t kMaxTomlFileBytes = std::size_t{16} << 20;  ///< case and study files: 16 MiB at most
inline constexpr int kMaxTomlDepth = 64;  ///< tables, arrays, inline tables and dotted-key parts, nested

/// The whole content of the regular file `path`, at most `max_bytes` long. `what` names the
/// option in messages ("--config"). Throws InputError: "WHAT PATH: no such file", "... is a
/// FIFO (a regular file is needed)", "... is N bytes, more than the limit of M", ...
std::string read_input_file(const std::string& path, const std::string& what, std::size_t max_bytes);

/// Like read_input_file, but nullopt when the file does not exist.
std::optional<std::string> read_input_file_if_exists(const std::string& path, const std::string& what,
                                                     std::size_t max_bytes);

/// Throws InputError "PATH:LINE: ..." if the TOML text nests more than `max_depth` levels
/// (brackets, braces and the parts of dotted keys, outside strings and comments).
void check_toml_depth(std::string_view text, const std::string& path, int max_depth = kMaxTomlDepth);

/// Reads (read_input_file, kMaxTomlFileBytes), checks the depth and parses a TOML file.
/// Throws InputError naming the file (and line for malformed TOML).
toml::table parse_toml_input(const std::string& path, const std::string& what);

/// Checks the depth of and parses TOML text that did not come from a file (`source` names it
/// in messages, "SOURCE:LINE: malformed TOML: ..."). Throws InputError.
toml::table parse_toml_text(const std::string& text, const std::string& source);

}  // namespace amcd::files
