// Fuzz target: the rows of an existing sweep output that --resume would keep, through
// check_kept_row (the check read_done makes of each line: cell count, case number, the
// parameters equal to the study's, finite number cells, touchdown, status, the exact row).
// The input is a file's text; each line (split at '\n', as read_done does) is checked
// against two fixed studies: a 2 x 3 grid without linear metrics and a 4-case Monte Carlo
// study with them. Their texts are in this file; the corpus's valid rows were written by
// `amcd sweep` on them (tests/fuzz/README.md). No exception is expected: a bad row is a
// reason string, so anything thrown fails the run.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "amcd/apps/sweep_command.hpp"
#include "fuzz_support.hpp"

namespace {

constexpr std::string_view kCase =
    "[case]\n"
    "dt = 0.001\n"
    "print_interval = 0.5\n"
    "rpm_initial = 300\n"
    "rpm_final = 300\n"
    "duration = 1\n";

constexpr std::string_view kGrid =
    "[grid]\n"
    "kaa = [5000, 6000]\n"
    "kar = { from = 10, to = 30, step = 10 }\n";

constexpr std::string_view kMonteCarlo =
    "[monte_carlo]\n"
    "count = 4\n"
    "seed = 7\n"
    "mass = { normal = [1.54, 0.0385] }\n"
    "dt = { uniform = [0.0008, 0.0012] }\n"
    "[metrics]\n"
    "linear = true\n"
    "linear_rpm_step = 100\n";

const std::vector<amcd::optimize::StudySpec>& studies() {
  static const std::vector<amcd::optimize::StudySpec> specs = [] {
    std::vector<amcd::optimize::StudySpec> v;
    for (const std::string_view varied : {kGrid, kMonteCarlo}) {
      const std::string text = std::string(kCase) + std::string(varied);
      const std::string& path =
          amcd::fuzz::write_input(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), ".toml");
      v.push_back(amcd::files::read_study(path).spec);
    }
    return v;
  }();
  return specs;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (const amcd::optimize::StudySpec& s : studies()) {
    const long total = s.cases();
    std::size_t pos = 0;
    while (pos < text.size()) {
      std::size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      const std::string line(text.substr(pos, end - pos));
      pos = end + 1;
      amcd::optimize::CaseResult r;
      bool out_of_range = false;
      const std::string why = amcd::apps::check_kept_row(s, line, &r, &out_of_range);
      if (why.empty() && (out_of_range || r.index < 0 || r.index >= total))
        throw std::logic_error("check_kept_row kept a row outside the study: " + line);
      if (!why.empty() && out_of_range && r.index < total)
        throw std::logic_error("check_kept_row called case " + std::to_string(r.index) + " out of range");
    }
  }
  return 0;
}
