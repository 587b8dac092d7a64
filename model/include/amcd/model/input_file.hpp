/// \file
/// Reading an input file safely, for every door (case and study TOML, measured data, resumed
/// sweep rows): regular files only (a FIFO, a directory or a device is refused at once, never
/// read or waited on) and a size limit. A process utility beside interrupt.hpp; the physics
/// does not use it.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace amcd {

/// What read_regular_file found: the text, or why not.
struct InputFileRead {
  std::optional<std::string> text;  ///< the whole content; empty optional when the read failed
  bool missing = false;             ///< the file does not exist (ENOENT)
  /// Why the read failed, to follow "PATH: " in a message: "no such file", "is a directory,
  /// not a regular file", "the file is N bytes, more than the limit of M", or the OS error
  /// ("cannot open the file (Permission denied)").
  std::string error;
};

/// The content of the regular file `path`, at most `max_bytes` long (a file that grows while
/// it is read is refused once it passes the limit). Never throws for a bad file; only for
/// memory exhaustion.
InputFileRead read_regular_file(const std::string& path, std::size_t max_bytes);

}  // namespace amcd
