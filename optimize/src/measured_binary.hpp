// Measured data from binary files: MATLAB MAT-files (v5, v7 compressed, v7.3 through matio)
// and plain HDF5 files (Octave's `save -hdf5` too), each variable one numeric vector named as
// a CSV column (TIME, RPM, GPPP, GAA, ...), at the top level or as the fields of one struct
// (HDF5: one group). Internal to measured_data.cpp; errors are DataError naming the file and
// the variable.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace amcd::optimize {

/// What the file's first bytes say it is.
enum class BinaryFormat { kText, kMat, kHdf5 };

/// One variable: its name and values (converted to double, in the column's unit).
struct NamedVector {
  std::string name;
  std::vector<double> values;
  std::string label;  ///< in messages: "RPM", or "lab.RPM" for a struct's field
};

/// "MATLAB 5.0 MAT-file" / "MATLAB 7.3 MAT-file" at byte 0: kMat; the HDF5 signature at byte
/// 0 or 512: kHdf5; else a .mat/.h5/.hdf5 name is refused (DataError) and anything else is text.
BinaryFormat binary_format(const std::string& path, const std::string& content);

/// The variables named TIME, RPM or a fitted column (in the file's order), checked for
/// kind and size before any data is read; `content`: the file's bytes (a v5 file's tags are
/// checked against its size).
std::vector<NamedVector> read_mat_vectors(const std::string& path, const std::string& content);
/// The same from a plain HDF5 file: datasets at the root or in one group.
std::vector<NamedVector> read_hdf5_vectors(const std::string& path, std::size_t file_bytes);

/// The names read_*_vectors look for: TIME, RPM and every fitted column, in the order
/// `simulate --csv` / `--history` write them (a binary file's columns are sorted so).
const std::vector<std::string>& data_variable_names();
/// Largest number of values read from one binary file, all vectors together (the CSV's 256 MiB
/// as doubles).
inline constexpr std::size_t kMaxBinaryValues = (std::size_t{256} << 20) / sizeof(double);

/// Longest a binary file's reading may take, s (a hung library is stopped).
inline constexpr int kBinaryReadSeconds = 120;

/// `read()` run in a child process (fork), its vectors or DataError sent back: a crash or hang
/// of matio or libhdf5 on a malformed file becomes a DataError naming `path`.
std::vector<NamedVector> read_isolated(const std::string& path, const std::function<std::vector<NamedVector>()>& read);

}  // namespace amcd::optimize
