// Fuzz target: a TOML study file (--study), through read_study: the read, the depth check,
// [case], [grid] (lists and ranges), [monte_carlo], [metrics], out; then, for an accepted
// study, its columns and the parameters of its first and last case. Expected: InputError,
// ParameterError (an std::invalid_argument). Anything else escapes and fails the run.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "amcd/apps/case_options.hpp"
#include "amcd/apps/sweep_command.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = amcd::fuzz::write_input(data, size, ".toml");
  amcd::files::Study study;
  try {
    study = amcd::files::read_study(path);
  } catch (const amcd::files::FileError&) {
    return 0;
  } catch (const std::invalid_argument&) {  // ParameterError
    return 0;
  }
  const amcd::optimize::StudySpec& s = study.spec;
  (void)amcd::optimize::study_columns(s);
  const long n = s.cases();
  if (n < 1) throw std::logic_error("read_study accepted a study of " + std::to_string(n) + " cases");
  (void)s.parameters(0);
  (void)s.parameters(n - 1);
  return 0;
}
