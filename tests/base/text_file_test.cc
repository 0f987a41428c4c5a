#include "base/text_file.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "base/error.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

TEST(TextFileTest, ReadsEveryByteAndNamesAFileItCannotRead) {
  const fs::path dir = fs::temp_directory_path() / ("gos_text_file_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string bytes = std::string("line 1\r\nline 2\n") + '\0' + "after a NUL";
  std::ofstream(dir / "a.txt", std::ios::binary) << bytes;
  EXPECT_EQ(ReadTextFile(dir / "a.txt"), bytes);
  try {
    ReadTextFile(dir / "missing.json");
    FAIL() << "a missing file was read";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), (dir / "missing.json").string() + ": cannot read");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gos
