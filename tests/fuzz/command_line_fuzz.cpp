// Fuzz target: the `amcd` command line as main() parses it (apps::add_commands: every
// subcommand and the shared option checks), without running the command. The input's lines
// (split at '\n') are the arguments after "amcd". A refused line is CLI11's ParseError (its
// message and unknown_name_message's are built, as main does); an accepted one is checked:
// every number option given holds a finite number, every whole-number option decimal digits
// (a '-' only for a signed one), no text option is empty. Anything else thrown fails the run.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "amcd/apps/command_line.hpp"
#include "amcd/apps/option_checks.hpp"

namespace {

void check_accepted(const CLI::App& app) {
  for (const CLI::Option* option : app.get_options()) {
    if (option->count() == 0 || option->get_type_size() == 0) continue;
    const std::string type = option->get_type_name();
    for (const std::string& value : option->results()) {
      if (type.rfind("FLOAT", 0) == 0) {
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (end != value.c_str() + value.size() || !std::isfinite(v))
          throw std::logic_error(option->get_name() + " accepted '" + value + "'");
      } else if (type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0) {
        const std::size_t first = !value.empty() && value[0] == '-' && type[0] == 'I' ? 1 : 0;
        if (value.size() == first || value.find_first_not_of("0123456789", first) != std::string::npos ||
            (value.size() > first + 1 && value[first] == '0'))
          throw std::logic_error(option->get_name() + " accepted the whole number '" + value + "'");
      } else if (type.rfind("TEXT", 0) == 0 && value.empty()) {
        throw std::logic_error(option->get_name() + " accepted an empty value");
      }
    }
  }
  for (const CLI::App* sub : app.get_subcommands({})) check_accepted(*sub);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> words = {"amcd"};
  std::size_t start = 0;
  while (start <= text.size() && words.size() < 256) {
    const std::size_t end = text.find('\n', start);
    words.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (!words.empty() && words.back().empty()) words.pop_back();  // a trailing newline
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());
  CLI::App app{"amcd"};
  app.require_subcommand(1);
  // The actions own the options' storage: kept alive while the app parses into it.
  const auto commands = amcd::apps::add_commands(app);
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
  } catch (const CLI::ParseError& e) {
    (void)amcd::apps::printable(e.what());
    (void)amcd::apps::unknown_name_message(app, static_cast<int>(argv.size()), argv.data());
    return 0;
  }
  check_accepted(app);
  return 0;
}
