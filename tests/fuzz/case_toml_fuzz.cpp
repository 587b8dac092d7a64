// Fuzz target: a TOML case file (--config), through apply_case_file: the regular-file read,
// the nesting-depth check, toml++'s parser and apply_case_table's keys and values; then
// validate_case on whatever was accepted. Expected: FileError, ParameterError (both
// amcd::InputError). Anything else escapes and fails the run.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "amcd/files/case_file.hpp"
#include "amcd/model/simulator.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = amcd::fuzz::write_input(data, size, ".toml");
  amcd::SimulationCase c;
  try {
    amcd::files::apply_case_file(path, c);
  } catch (const amcd::InputError&) {  // FileError, ParameterError
    return 0;
  }
  (void)amcd::validate_case(c);
  return 0;
}
