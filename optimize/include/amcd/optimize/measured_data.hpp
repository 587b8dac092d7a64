// Measured lab data for the warp fit, read from CSV with a header naming the columns:
//   a per-interval table (as `amcd simulate --csv` writes): TIME, RPM and any of GPPP, GPRMS,
//     GPBAR, GPL, GPU (in), CRBAR (A);
//   a time history (as `amcd simulate --history` writes): TIME and any of GAA, GAB, GAC, GRA,
//     GRB, GRC (in), optionally RPM.
// Lines starting with '#' are comments; other columns are ignored.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace amcd::optimize {

/// Bad data: the message names the file and line.
class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class DataKind { kIntervals, kHistory };

struct MeasuredRun {
  std::string path;
  DataKind kind = DataKind::kIntervals;
  std::vector<std::string> columns;         // the fitted columns, in file order
  std::vector<double> time;                 // s
  std::vector<double> rpm;                  // rev/min (empty: a history without RPM)
  std::vector<std::vector<double>> values;  // [column][row], in or A
  std::vector<int> line;                    // file line of each row (1-based)
};

const std::vector<std::string>& interval_columns();  // GPPP, GPRMS, GPBAR, GPL, GPU, CRBAR
const std::vector<std::string>& history_columns();   // GAA, GAB, GAC, GRA, GRB, GRC

/// Reads and checks a file; `only` (if not empty) restricts the fitted columns.
MeasuredRun read_measured(const std::string& path, const std::vector<std::string>& only = {});

}  // namespace amcd::optimize
