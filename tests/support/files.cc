#include "tests/support/files.h"

#include <fstream>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

namespace gos::testing {

namespace fs = std::filesystem;

std::string ReadFile(const fs::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

std::map<std::string, std::string> ReadTree(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.is_regular_file()) {
      files[fs::relative(entry.path(), root).string()] = ReadFile(entry.path());
    }
  }
  return files;
}

void ExpectSameTree(const fs::path& a, const fs::path& b) {
  const auto tree_a = ReadTree(a);
  const auto tree_b = ReadTree(b);
  ASSERT_FALSE(tree_a.empty()) << a;
  std::vector<std::string> names_a, names_b;
  for (const auto& [name, bytes] : tree_a) names_a.push_back(name);
  for (const auto& [name, bytes] : tree_b) names_b.push_back(name);
  ASSERT_EQ(names_a, names_b);
  for (const auto& [name, bytes] : tree_a) {
    EXPECT_TRUE(bytes == tree_b.at(name)) << name << " differs";
  }
}

}  // namespace gos::testing
