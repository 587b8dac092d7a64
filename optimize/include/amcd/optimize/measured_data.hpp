/// \file
/// Measured lab data for the warp fit, read from CSV with a header naming the columns:
///  - a per-interval table (as `amcd simulate --csv` writes): TIME, RPM and any of GPPP, GPRMS,
///    GPBAR, GPL, GPU (in), CRBAR (A);
///  - a time history (as `amcd simulate --history` writes): TIME and any of GAA, GAB, GAC, GRA,
///    GRB, GRC (in), optionally RPM.
///
/// Lines starting with '#' are comments; other columns are ignored.
///
/// Or from a MATLAB MAT-file (v5, v7, v7.3; through matio) or an HDF5 file (Octave's
/// `save -hdf5` too), told by the first bytes: one real numeric vector per column, named as the
/// CSV's header would name it, at the top level or as the fields of one struct (HDF5: group).
/// The same units, limits and checks; the columns in the order `simulate --csv` writes them, so
/// the run equals that CSV's; MeasuredRun::line holds the element number.
#pragma once

#include <cstddef>
#include "amcd/model/errors.hpp"
#include <stdexcept>
#include <string>
#include <vector>

namespace amcd::optimize {

/// Bad data: the message names the file and line.
class DataError : public InputError {
 public:
  using InputError::InputError;
};

/// The two kinds of data file.
enum class DataKind {
  kIntervals,  ///< a per-interval table (`amcd simulate --csv`)
  kHistory     ///< a time history (`amcd simulate --history`)
};

/// One measured run as read from its file.
struct MeasuredRun {
  std::string path;                         ///< the file it was read from
  DataKind kind = DataKind::kIntervals;     ///< interval table or time history
  std::vector<std::string> columns;         ///< the fitted columns, in file order
  std::vector<double> time;                 ///< TIME per row, s
  std::vector<double> rpm;                  ///< RPM per row, rev/min (empty: a history without RPM)
  std::vector<std::vector<double>> values;  ///< [column][row], in or A
  std::vector<int> line;                    ///< file line of each row (1-based; a binary file: element)
};

/// The columns an interval table's fit can use: GPPP, GPRMS, GPBAR, GPL, GPU, CRBAR.
const std::vector<std::string>& interval_columns();
/// The columns a time history's fit can use: GAA, GAB, GAC, GRA, GRB, GRC.
const std::vector<std::string>& history_columns();

/// Input limits: a regular file of at most 256 MiB, lines of at most 1 MiB, every value read
/// (TIME s, RPM rev/min, gaps in, currents A) finite and within +-1e6; a binary file's vectors
/// at most 256 MiB of doubles in all, checked from their declared sizes before reading.
inline constexpr std::size_t kMaxDataFileBytes = std::size_t{256} << 20;  ///< 256 MiB
inline constexpr std::size_t kMaxDataLineBytes = std::size_t{1} << 20;    ///< 1 MiB
inline constexpr double kMaxDataMagnitude = 1e6;  ///< largest |value| read, in the column's unit

/// Reads and checks a file; `only` (if not empty) restricts the fitted columns. Throws
/// DataError naming the file (and line, or variable); a FIFO, directory or device is refused at
/// once; a .mat, .h5 or .hdf5 name whose bytes are neither MAT-file nor HDF5 is refused.
MeasuredRun read_measured(const std::string& path, const std::vector<std::string>& only = {});

}  // namespace amcd::optimize
