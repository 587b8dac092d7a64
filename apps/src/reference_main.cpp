// amcd_reference DIR: writes the manual's generated reference pages (case-keys.md, columns.md,
// options.md) into DIR. Exit 0 done, 2 bad command line or a failed write.
#include <cstdio>
#include <fstream>
#include <string>

#include <CLI/CLI.hpp>

#include "amcd/apps/command_line.hpp"
#include "amcd/apps/reference.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: amcd_reference DIR (writes DIR/case-keys.md, columns.md, options.md)\n");
    return 2;
  }
  CLI::App app{"amcd"};
  const auto commands = amcd::apps::add_commands(app);  // owns the options' storage
  const std::string dir = argv[1];
  const std::pair<const char*, std::string> pages[] = {{"case-keys.md", amcd::apps::case_keys_page(app)},
                                                       {"columns.md", amcd::apps::columns_page()},
                                                       {"options.md", amcd::apps::options_page(app)}};
  for (const auto& [name, text] : pages) {
    const std::string path = dir + "/" + name;
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.flush();
    if (!out) {
      std::fprintf(stderr, "amcd_reference: cannot write %s\n", path.c_str());
      return 2;
    }
  }
  return 0;
}
