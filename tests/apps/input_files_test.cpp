// Input files that cannot be opened, through the command line: each of --config, --study and
// --data names its option and file, says why (a missing file as "no such file", any other
// failure with the operating system's message), and exits 2.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "test_support.hpp"

namespace amcd {
namespace {

using testing::temp_path;

struct Door {
  std::string option, args;  // args end in the option, the path follows
};

const Door kDoors[] = {
    {"--config", "simulate --config "},
    {"--study", "sweep --no-plot --out " + temp_path("open_out.csv") + " --study "},
    {"--data", "fit-warp --dt 0.001 --data "},
};

TEST(InputFilesCommand, MissingInputIsReportedAsMissingWithExit2) {
  const std::string path = temp_path("open_missing.toml");
  for (const Door& door : kDoors) {
    const auto r = testing::run_amcd(door.args + path);
    EXPECT_EQ(r.status, 2) << door.option << "\n" << r.err;
    EXPECT_NE(r.err.find(door.option + " " + path + ": no such file"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("malformed"), std::string::npos) << r.err;
  }
}

TEST(InputFilesCommand, OtherOpenFailureGivesTheOperatingSystemsErrorWithExit2) {
  const std::string file = temp_path("open_plain.txt");
  std::ofstream(file) << "x\n";
  const std::string path = file + "/input";  // through a regular file: ENOTDIR
  const std::string why = std::string("cannot open the file (") + std::strerror(ENOTDIR) + ")";
  for (const Door& door : kDoors) {
    const auto r = testing::run_amcd(door.args + path);
    EXPECT_EQ(r.status, 2) << door.option << "\n" << r.err;
    EXPECT_NE(r.err.find(door.option + " " + path + ": " + why), std::string::npos) << r.err;
  }
  std::remove(file.c_str());
}

}  // namespace
}  // namespace amcd
