#include "server/app/data_dir.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace autochair::server {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class DataDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("data_dir_test_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(DataDirTest, CreatesAMissingFolderAndLeavesNoProbe) {
  const fs::path dir = root_ / "a" / "b";
  ASSERT_TRUE(PrepareDataDir(dir.string()).ok());
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST_F(DataDirTest, AFileInTheWayIsAnError) {
  const fs::path file = root_ / "file";
  std::ofstream(file) << "x";
  const auto s = PrepareDataDir(file.string());
  EXPECT_THAT(s.message(), HasSubstr("exists but is not a folder"));
  const auto below = PrepareDataDir((file / "data").string());
  EXPECT_THAT(below.message(), HasSubstr("cannot be created"));
  EXPECT_FALSE(fs::exists(file / "data"));
}

TEST_F(DataDirTest, AnUnwritableFolderIsAnError) {
  // /proc refuses new files even to root, unlike a chmod'ed folder.
  const auto s = PrepareDataDir("/proc/self");
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("data folder '/proc/self' is not writable"));
}

}  // namespace
}  // namespace autochair::server
