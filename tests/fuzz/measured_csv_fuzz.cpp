// Fuzz target: measured data for fit-warp, through read_measured (interval tables and time
// histories: header, comments, numbers, limits; MAT-files and HDF5 files, told by their first
// bytes, seeded by Octave's octave_*.mat/.h5), once with every column and once restricted to
// GPPP. Expected: DataError. Anything else escapes and fails the run.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "amcd/optimize/measured_data.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = amcd::fuzz::write_input(data, size, ".csv");
  for (const std::vector<std::string>& only : {std::vector<std::string>{}, std::vector<std::string>{"GPPP"}}) {
    try {
      const amcd::optimize::MeasuredRun run = amcd::optimize::read_measured(path, only);
      if (run.values.size() != run.columns.size() || run.time.size() != run.line.size())
        throw std::logic_error("read_measured returned inconsistent columns");
      for (const auto& column : run.values)
        if (column.size() != run.time.size()) throw std::logic_error("read_measured returned a ragged column");
    } catch (const amcd::optimize::DataError&) {
    }
  }
  return 0;
}
