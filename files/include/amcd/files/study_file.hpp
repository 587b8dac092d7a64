// Study files (`amcd sweep --study`, `amcd.sweep`): a [case] table, then either a [grid] of
// listed values or ranges or a [monte_carlo] of distributions, optional [metrics] and out.
#pragma once

#include <string>

#include "amcd/files/file_error.hpp"
#include "amcd/optimize/study.hpp"

namespace amcd::files {

struct Study {
  std::string path;           // the study file
  optimize::StudySpec spec;
  std::string out;            // from the file's out = "FILE.csv", if given
};

/// Reads a study file; throws FileError naming the file, line and key.
Study read_study(const std::string& path);

}  // namespace amcd::files
