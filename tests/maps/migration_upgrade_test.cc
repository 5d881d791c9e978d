// Opens a database created at every older schema version with the current binary: each must
// migrate to the newest version and keep the rows it held.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "maps/database.h"
#include "maps/map_store.h"
#include "tests/maps/test_db.h"

namespace autochair::maps {
namespace {

class MigrationUpgradeTest : public TestDbFixture {};

TEST_F(MigrationUpgradeTest, EveryOlderVersionMigratesToTheNewest) {
  const std::vector<Migration>& all = BundledMigrations();
  ASSERT_GE(all.size(), 4u);
  db_.reset();
  for (std::size_t n = 1; n < all.size(); ++n) {
    const std::string path = (dir_ / ("v" + std::to_string(n) + ".db")).string();
    {
      const std::vector<Migration> older(all.begin(), all.begin() + static_cast<long>(n));
      auto db = Database::Open(path, older);
      ASSERT_TRUE(db.ok()) << db.status().ToString();
      EXPECT_EQ((*db)->schema_version(), static_cast<int>(n));
      ASSERT_TRUE((*db)
                      ->Exec("INSERT INTO audit_log (time_utc, actor, action) VALUES "
                             "('2024-01-01T00:00:00Z', 'old', 'kept')",
                             "seed")
                      .ok());
      if (n >= 2) {
        ASSERT_TRUE((*db)
                        ->Exec("INSERT INTO maps (name, created_utc, created_by) VALUES "
                               "('old map', '2024-01-01T00:00:00Z', 'old')",
                               "seed")
                        .ok());
      }
    }
    auto db = Database::Open(path, all);
    ASSERT_TRUE(db.ok()) << "from version " << n << ": " << db.status().ToString();
    EXPECT_EQ((*db)->schema_version(), static_cast<int>(all.size())) << "from version " << n;
    MapStore store(**db);
    auto audit = store.ListAudit(100);
    ASSERT_TRUE(audit.ok()) << audit.status().ToString();
    ASSERT_FALSE(audit->empty());
    EXPECT_EQ(audit->back().action, "kept") << "from version " << n;
    auto maps = store.ListMaps();
    ASSERT_TRUE(maps.ok());
    EXPECT_EQ(maps->size(), n >= 2 ? 1u : 0u) << "from version " << n;
    EXPECT_TRUE(store.Ping().ok());
  }
}

TEST_F(MigrationUpgradeTest, ForeignKeysAreEnforced) {
  EXPECT_FALSE(db_->Exec("INSERT INTO destinations (map_id, name, x, y, yaw) VALUES "
                         "(12345, 'nowhere', 0, 0, 0)",
                         "orphan")
                   .ok());
}

}  // namespace
}  // namespace autochair::maps
