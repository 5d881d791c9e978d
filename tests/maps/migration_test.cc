#include "maps/migration.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace autochair::maps {
namespace {

using ::testing::HasSubstr;

TEST(MigrationTest, OrdersByNumber) {
  auto m = MigrationsFromFiles({{"0002_b.sql", "B"}, {"0001_a.sql", "A"}});
  ASSERT_TRUE(m.ok());
  ASSERT_EQ(m->size(), 2u);
  EXPECT_EQ((*m)[0].version, 1);
  EXPECT_EQ((*m)[1].sql, "B");
}

TEST(MigrationTest, GapsAndBadNamesAreRefused) {
  EXPECT_THAT(MigrationsFromFiles({{"0001_a.sql", ""}, {"0003_c.sql", ""}}).status().message(),
              HasSubstr("'0003_c.sql': expected number 2"));
  EXPECT_THAT(MigrationsFromFiles({{"init.sql", ""}}).status().message(),
              HasSubstr("NNNN_description.sql"));
}

TEST(MigrationTest, TheBundledMigrationsAreWellFormed) {
  const auto& m = BundledMigrations();
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.front().name, "0001_init.sql");
}

}  // namespace
}  // namespace autochair::maps
