// Bad input found in a file amcd reads (a case, study or controller file): the message names the
// file, the line and the key, and the valid range.
#pragma once

#include "amcd/model/errors.hpp"

namespace amcd::files {

/// A case, study or controller file amcd cannot use; a kind of amcd::InputError (exit 2, ValueError).
class FileError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace amcd::files
