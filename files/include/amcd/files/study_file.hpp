// Study files (`amcd sweep --study`, `amcd.sweep`): a [case] table, then either a [grid] of
// listed values or ranges or a [monte_carlo] of distributions, optional [metrics] and out.
#pragma once

#include <string>

#include "amcd/files/file_error.hpp"
#include "amcd/optimize/study.hpp"

namespace amcd::files {

/// A study file read: the spec it describes, where it came from, where it asks its output to go.
struct Study {
  std::string path;           ///< the study file
  optimize::StudySpec spec;   ///< the cases it describes and how they are run
  std::string out;            ///< from the file's out = "FILE.csv", if given ("" otherwise)
};

/// Reads a study file; throws FileError naming the file, line and key.
Study read_study(const std::string& path);

}  // namespace amcd::files
