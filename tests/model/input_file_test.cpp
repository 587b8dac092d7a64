// The shared input-file reader (amcd/model/input_file.hpp): regular files read whole, every
// other kind refused at once with a reason, the size limit, and the OS's own error.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include "amcd/model/input_file.hpp"
#include "test_support.hpp"

namespace amcd {
namespace {

using testing::temp_path;

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST(InputFile, ReadsARegularFileWholeUpToTheLimit) {
  const std::string path = temp_path("reader_regular.bin");
  const std::string bytes = std::string("a,b\r\n1,2\n", 9) + std::string(1, '\0') + "end";  // 13 bytes, one NUL
  write_bytes(path, bytes);
  const InputFileRead at_limit = read_regular_file(path, bytes.size());
  ASSERT_TRUE(at_limit.text.has_value()) << at_limit.error;
  EXPECT_EQ(*at_limit.text, bytes);
  EXPECT_FALSE(at_limit.missing);
  const InputFileRead over = read_regular_file(path, bytes.size() - 1);
  EXPECT_FALSE(over.text.has_value());
  EXPECT_EQ(over.error, "the file is " + std::to_string(bytes.size()) + " bytes, more than the limit of " +
                            std::to_string(bytes.size() - 1));
  write_bytes(path, "");
  const InputFileRead empty = read_regular_file(path, 0);
  ASSERT_TRUE(empty.text.has_value()) << empty.error;
  EXPECT_TRUE(empty.text->empty());
  std::remove(path.c_str());
}

TEST(InputFile, MissingFileIsReportedAsMissing) {
  const InputFileRead r = read_regular_file(temp_path("reader_none.toml"), 100);
  EXPECT_FALSE(r.text.has_value());
  EXPECT_TRUE(r.missing);
  EXPECT_EQ(r.error, "no such file");
}

TEST(InputFile, OtherOpenErrorsCarryTheOperatingSystemsMessage) {
  // A path through a regular file: open() fails with ENOTDIR, not ENOENT.
  const std::string file = temp_path("reader_plain.txt");
  write_bytes(file, "x");
  const InputFileRead r = read_regular_file(file + "/case.toml", 100);
  EXPECT_FALSE(r.text.has_value());
  EXPECT_FALSE(r.missing);
  EXPECT_EQ(r.error, std::string("cannot open the file (") + std::strerror(ENOTDIR) + ")");
  std::remove(file.c_str());
}

TEST(InputFile, DirectoryFifoAndDeviceAreRefusedWithoutReading) {
  const std::string dir = temp_path("reader_dir"), fifo = temp_path("reader.fifo");
  ASSERT_EQ(::mkdir(dir.c_str(), 0700), 0);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A FIFO with no writer: a blocking open or read would wait for ever (ctest's timeout).
  const struct {
    std::string path, error;
  } cases[] = {
      {dir, "is a directory, not a regular file"},
      {fifo, "is a FIFO (named pipe), not a regular file"},
      {"/dev/zero", "is a device (character special file), not a regular file"},
  };
  for (const auto& c : cases) {
    const InputFileRead r = read_regular_file(c.path, 1 << 20);
    EXPECT_FALSE(r.text.has_value()) << c.path;
    EXPECT_FALSE(r.missing) << c.path;
    EXPECT_EQ(r.error, c.error) << c.path;
  }
  ::rmdir(dir.c_str());
  std::remove(fifo.c_str());
}

}  // namespace
}  // namespace amcd
