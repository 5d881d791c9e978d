#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "maps/database.h"

namespace autochair::maps {

// A fresh database file per test case, in a folder named after the test (cases run in
// parallel as separate processes).
class TestDbFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::path(::testing::TempDir()) /
        ("maps_" + std::string(::testing::UnitTest::GetInstance()->current_test_suite()->name()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "autochair.db").string();
    auto db = Database::Open(path_, BundledMigrations());
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    db_ = std::move(db).value();
  }
  void TearDown() override {
    db_.reset();
    std::filesystem::remove_all(dir_);
  }

  std::filesystem::path dir_;
  std::string path_;
  std::unique_ptr<Database> db_;
};

}  // namespace autochair::maps
