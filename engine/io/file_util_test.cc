#include "engine/io/file_util.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace bdx {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("bdx-fu-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(FileUtil, WriteFileAtomicallyReplacesTheWholeFileAndLeavesNoTemporary) {
  const auto dir = TempDir("write");
  const std::string path = (dir / "cal.json").string();
  std::ofstream(path) << "an old and longer content";
  ASSERT_TRUE(WriteFileAtomically(path, "{}\n").ok());
  std::string back;
  ASSERT_TRUE(ReadWholeFile(path, &back).ok());
  EXPECT_EQ(back, "{}\n");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);  // no cal.json.tmp.* left beside it
  std::filesystem::remove_all(dir);
}

TEST(FileUtil, WriteFileAtomicallyIntoAMissingFolderFailsNamingTheFile) {
  const Status s = WriteFileAtomically("/nonexistent-bdx-dir/cal.json", "{}");
  EXPECT_EQ(s.code(), Status::Code::kIoError);
  EXPECT_NE(s.message().find("cal.json"), std::string::npos) << s.ToString();
}

TEST(FileUtil, ReadWholeFileOfNothingOrAFolderSaysWhich) {
  std::string out;
  EXPECT_EQ(ReadWholeFile("/nonexistent-bdx-file.json", &out).code(), Status::Code::kNotFound);
  EXPECT_EQ(ReadWholeFile(std::filesystem::temp_directory_path().string(), &out).code(),
            Status::Code::kInvalidArgument);
  const auto dir = TempDir("empty");
  const std::string path = (dir / "empty.json").string();
  std::ofstream(path).flush();
  out = "stale";
  ASSERT_TRUE(ReadWholeFile(path, &out).ok());
  EXPECT_EQ(out, "");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace bdx
