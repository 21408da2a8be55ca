// The pieces the sample and checkpoint formats share: the checksum, exact
// numbers as text, and a file replaced only by a complete one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rhizodem/core/errors.h"
#include "rhizodem/io/file_format.h"

namespace rhizodem {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("rhizodem_test_format_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string errorOf(const std::string& path, const std::string& bytes) {
  try {
    replaceFileDurably(path, bytes, "test file");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FileFormat, Fnv1aIsTheStandardHash) {
  // The published FNV-1a 64 test vectors.
  EXPECT_EQ(Fnv1a().value(), 0xcbf29ce484222325ull);
  EXPECT_EQ(Fnv1a().add("a", 1).value(), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Fnv1a().add("foobar", 6).value(), 0x85944171f73967e8ull);
  EXPECT_EQ(Fnv1a().add("foo", 3).add("bar", 3).value(), 0x85944171f73967e8ull);
  EXPECT_EQ(Fnv1a().line("foobar").value(), Fnv1a().add("foobar\n", 7).value());
  EXPECT_EQ(Fnv1a().add("a", 1).hex(), "af63dc4c8601ec8c");
}

TEST(FileFormat, HexDoublesReadBackToTheSameBits) {
  for (double v : {0.1, -1.0 / 3.0, 6.02214076e23, 4.9e-324, 0.0, -0.0}) {
    const double back = std::strtod(hexDouble(v).c_str(), nullptr);
    EXPECT_EQ(std::memcmp(&v, &back, sizeof v), 0) << hexDouble(v);
  }
}

TEST(FileFormat, AFileIsReplacedWholeAndNoTemporaryStays) {
  const fs::path d = freshDir("replace");
  const std::string path = (d / "f").string();
  ASSERT_EQ(errorOf(path, "first"), "");
  ASSERT_EQ(errorOf(path, "second, longer"), "");
  EXPECT_EQ(contents(path), "second, longer");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  EXPECT_EQ(readWholeFile(path, "test file"), "second, longer");
  fs::remove_all(d);
}

TEST(FileFormat, AFailedWriteLeavesTheOldFileAndSaysWhy) {
  const fs::path d = freshDir("fail");
  const std::string path = (d / "f").string();
  ASSERT_EQ(errorOf(path, "kept"), "");

  // The temporary file cannot be made (a directory is in its place).
  fs::create_directory(path + ".tmp");
  std::string msg = errorOf(path, "lost");
  EXPECT_NE(msg.find("cannot write test file '" + path + ".tmp'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Is a directory"), std::string::npos) << msg;
  EXPECT_EQ(contents(path), "kept");
  EXPECT_TRUE(fs::is_directory(path + ".tmp"));  // not ours to remove
  fs::remove(path + ".tmp");

  // The rename fails (the target is a directory that is not empty): the
  // temporary file goes, the target stays.
  const fs::path target = d / "dir";
  fs::create_directories(target / "inside");
  msg = errorOf(target.string(), "never");
  EXPECT_NE(msg.find("cannot rename"), std::string::npos) << msg;
  EXPECT_NE(msg.find("left as it was"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(target.string() + ".tmp"));
  EXPECT_TRUE(fs::is_directory(target / "inside"));

  // A folder that does not exist.
  msg = errorOf((d / "no" / "such" / "f").string(), "x");
  EXPECT_NE(msg.find("No such file or directory"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(d / "no"));

  msg = "";
  try {
    readWholeFile((d / "absent").string(), "test file");
  } catch (const ConfigError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("cannot read test file '" + (d / "absent").string() + "'"), std::string::npos)
      << msg;
  fs::remove_all(d);
}

}  // namespace
}  // namespace rhizodem
