#include "maps/map_store.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <random>

#include "tests/maps/test_db.h"

namespace autochair::maps {
namespace {

using ::testing::HasSubstr;

nav::Grid RandomGrid(int w, int h, unsigned seed) {
  nav::Grid grid(Eigen::Vector2d(-3.25, 1.5), 0.05, w, h);
  std::mt19937 rng(seed);
  for (auto& c : grid.cells()) c = static_cast<std::int8_t>(static_cast<int>(rng() % 102) - 1);
  return grid;
}

class MapStoreTest : public TestDbFixture {
 protected:
  void SetUp() override {
    TestDbFixture::SetUp();
    store_ = std::make_unique<MapStore>(*db_);
  }
  std::unique_ptr<MapStore> store_;
};

TEST_F(MapStoreTest, StoredGridsAreLossless) {
  const nav::Grid grid = RandomGrid(37, 23, 3);
  auto png = EncodeGridPng(grid);
  ASSERT_TRUE(png.ok());
  auto back = DecodeGridPng(*png, grid.origin(), grid.resolution());
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, grid);
}

TEST_F(MapStoreTest, VersionsAreNumberedImmutableAndApprovedOnce) {
  auto map = store_->CreateMap("home", "alice");
  ASSERT_TRUE(map.ok()) << map.status().ToString();
  EXPECT_EQ(store_->CreateMap("home", "bob").status().code(), "already_exists");
  const nav::Grid g1 = RandomGrid(20, 10, 1);
  auto v1 = store_->AddVersion(map->id, g1, "import", "alice", std::nullopt, "first");
  ASSERT_TRUE(v1.ok()) << v1.status().ToString();
  EXPECT_EQ(v1->number, 1);
  auto v2 = store_->AddVersion(map->id, RandomGrid(20, 10, 2), "edit", "bob", v1->id, "");
  ASSERT_TRUE(v2.ok());
  EXPECT_EQ(v2->number, 2);
  EXPECT_EQ(v2->parent_id, v1->id);
  EXPECT_EQ(store_->AddVersion(map->id, g1, "magic", "x", std::nullopt, "").status().code(),
            "invalid_argument");
  // A parent from another map is refused.
  auto other = store_->CreateMap("office", "alice");
  ASSERT_TRUE(other.ok());
  EXPECT_EQ(store_->AddVersion(other->id, g1, "edit", "x", v1->id, "").status().code(),
            "invalid_argument");

  auto loaded = store_->LoadGrid(v1->id);
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(*loaded, g1);
  EXPECT_EQ(store_->GetMap(map->id)->versions, 2);

  // The database itself refuses to change a version's grid.
  EXPECT_FALSE(db_->Exec("UPDATE map_versions SET grid_png = x'00'", "tamper").ok());

  EXPECT_EQ(store_->Activate(map->id, v1->id, "alice").code(), "conflict");  // not approved
  ASSERT_TRUE(store_->Approve(map->id, v1->id, "alice").ok());
  EXPECT_EQ(store_->Approve(map->id, v1->id, "alice").code(), "conflict");
  ASSERT_TRUE(store_->Activate(map->id, v1->id, "alice").ok());
  auto active = store_->ActiveVersion();
  ASSERT_TRUE(active.ok() && active->has_value());
  EXPECT_EQ((*active)->id, v1->id);
  EXPECT_TRUE((*active)->approved_by == std::optional<std::string>("alice"));
  EXPECT_EQ(store_->GetVersion(other->id, v1->id).status().code(), "not_found");
  EXPECT_EQ(store_->DeleteMap(map->id, "alice").code(), "conflict");  // active
  ASSERT_TRUE(store_->DeleteMap(other->id, "alice").ok());
  EXPECT_EQ(store_->GetMap(other->id).status().code(), "not_found");
}

TEST_F(MapStoreTest, DestinationsHaveUniqueNamesPerMap) {
  auto a = store_->CreateMap("a", "x");
  auto b = store_->CreateMap("b", "x");
  ASSERT_TRUE(a.ok() && b.ok());
  auto kitchen = store_->PutDestination({0, a->id, "kitchen", nav::Pose2(1, 2, 0.5)}, "x");
  ASSERT_TRUE(kitchen.ok()) << kitchen.status().ToString();
  EXPECT_EQ(store_->PutDestination({0, a->id, "kitchen", nav::Pose2()}, "x").status().code(),
            "already_exists");
  EXPECT_TRUE(store_->PutDestination({0, b->id, "kitchen", nav::Pose2()}, "x").ok());
  EXPECT_EQ(store_->PutDestination({0, a->id, "", nav::Pose2()}, "x").status().code(),
            "invalid_argument");
  auto moved = store_->PutDestination({kitchen->id, a->id, "kitchen", nav::Pose2(3, 4, 1)}, "x");
  ASSERT_TRUE(moved.ok());
  auto list = store_->ListDestinations(a->id);
  ASSERT_TRUE(list.ok());
  ASSERT_EQ(list->size(), 1u);
  EXPECT_DOUBLE_EQ((*list)[0].pose.x(), 3.0);
  EXPECT_DOUBLE_EQ((*list)[0].pose.yaw(), 1.0);
  EXPECT_TRUE(store_->DeleteDestination(a->id, kitchen->id, "x").ok());
  EXPECT_EQ(store_->DeleteDestination(a->id, kitchen->id, "x").code(), "not_found");
  EXPECT_EQ(store_->ListDestinations(999).status().code(), "not_found");
}

TEST_F(MapStoreTest, ZonesAreValidatedAndKeepTheirPolygon) {
  auto m = store_->CreateMap("m", "x");
  ASSERT_TRUE(m.ok());
  ZoneRecord z{0, m->id, "stairs", "keep_out", 0.0, {{0, 0}, {1, 0}, {1, 1}}};
  auto saved = store_->PutZone(z, "x");
  ASSERT_TRUE(saved.ok()) << saved.status().ToString();
  auto read = store_->GetZone(m->id, saved->id);
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(read->polygon, z.polygon);
  ZoneRecord slow{0, m->id, "hall", "slow", 0.0, {{0, 0}, {1, 0}, {1, 1}}};
  EXPECT_THAT(store_->PutZone(slow, "x").status().message(), HasSubstr("speed_limit"));
  slow.speed_limit = 0.4;
  EXPECT_TRUE(store_->PutZone(slow, "x").ok());
  ZoneRecord bad = z;
  bad.kind = "lava";
  EXPECT_EQ(store_->PutZone(bad, "x").status().code(), "invalid_argument");
  bad = z;
  bad.polygon.pop_back();
  EXPECT_THAT(store_->PutZone(bad, "x").status().message(), HasSubstr("3 corners"));
  EXPECT_EQ(store_->ListZones(m->id)->size(), 2u);
  EXPECT_TRUE(store_->DeleteZone(m->id, saved->id, "x").ok());
  EXPECT_EQ(store_->ListZones(m->id)->size(), 1u);
}

TEST_F(MapStoreTest, GoalsSupersedeAndFinish) {
  auto g1 = store_->AddGoal(R"({"destination":"kitchen"})", "rider");
  ASSERT_TRUE(g1.ok());
  auto g2 = store_->AddGoal(R"({"destination":"bed"})", "rider");
  ASSERT_TRUE(g2.ok());
  EXPECT_EQ(store_->GetGoal(g1->id)->state, "superseded");
  ASSERT_TRUE(store_->FinishActiveGoal("failed", "blocked", "The way is blocked.").ok());
  auto done = store_->GetGoal(g2->id);
  ASSERT_TRUE(done.ok());
  EXPECT_EQ(done->state, "failed");
  EXPECT_EQ(done->failure_code, "blocked");
  EXPECT_FALSE(store_->ActiveGoal()->has_value());
  EXPECT_EQ(store_->ListGoals(10)->size(), 2u);
}

TEST_F(MapStoreTest, EveryChangeIsAudited) {
  auto m = store_->CreateMap("m", "alice");
  ASSERT_TRUE(m.ok());
  ASSERT_TRUE(store_->PutDestination({0, m->id, "door", nav::Pose2()}, "bob").ok());
  auto log = store_->ListAudit(10);
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->size(), 2u);
  EXPECT_EQ((*log)[0].actor, "bob");
  EXPECT_EQ((*log)[0].action, "destination.put");
  EXPECT_EQ((*log)[1].action, "map.create");
  EXPECT_TRUE(store_->Ping().ok());
}

TEST_F(MapStoreTest, AnImportCreatesItsMapAndVersionTogether) {
  auto v1 = store_->ImportVersion("flat", RandomGrid(20, 10, 1), "alice", "first");
  ASSERT_TRUE(v1.ok()) << v1.status().ToString();
  EXPECT_EQ(v1->number, 1);
  EXPECT_EQ(v1->source, "import");
  // The same name again: the next version of that map, not a second map.
  auto v2 = store_->ImportVersion("flat", RandomGrid(20, 10, 2), "bob", "");
  ASSERT_TRUE(v2.ok()) << v2.status().ToString();
  EXPECT_EQ(v2->map_id, v1->map_id);
  EXPECT_EQ(v2->number, 2);
  EXPECT_EQ(store_->ListMaps()->size(), 1u);
  // A created map's record is the stored one, its time included.
  auto other = store_->CreateMap("office", "alice");
  ASSERT_TRUE(other.ok());
  EXPECT_EQ(other->created_utc, store_->GetMap(other->id)->created_utc);
}

// Storage failures say what (disk full, read-only) and where (the database file).
class StorageFailureTest : public MapStoreTest {
 protected:
  long long PageCount() {
    sqlite3_stmt* stmt = nullptr;
    sqlite3_prepare_v2(db_->handle(), "PRAGMA page_count", -1, &stmt, nullptr);
    long long n = sqlite3_step(stmt) == SQLITE_ROW ? sqlite3_column_int64(stmt, 0) : -1;
    sqlite3_finalize(stmt);
    return n;
  }
  // The database cannot grow by a page: as a full disk looks to SQLite.
  void FillDisk() {
    ASSERT_TRUE(
        db_->Exec("PRAGMA max_page_count = " + std::to_string(PageCount()), "limit pages").ok());
  }
};

TEST_F(StorageFailureTest, AFullDiskIsReportedWithThePathAndWritesNothing) {
  auto map = store_->CreateMap("home", "alice");
  ASSERT_TRUE(map.ok());
  FillDisk();
  // A large grid needs new pages, so the insert fails.
  auto v = store_->AddVersion(map->id, RandomGrid(200, 200, 1), "import", "a", std::nullopt, "");
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.status().code(), "storage_full");
  EXPECT_THAT(v.status().message(), HasSubstr("disk full"));
  EXPECT_THAT(v.status().message(), HasSubstr(path_));
  // An import of a new name leaves no empty map behind.
  auto imported = store_->ImportVersion("office", RandomGrid(200, 200, 2), "a", "");
  EXPECT_EQ(imported.status().code(), "storage_full");
  ASSERT_EQ(store_->ListMaps()->size(), 1u);
  // A save of the editor: the same error, nothing written, and the store still works.
  MapChanges c;
  c.version = MapChanges::NewVersion{RandomGrid(200, 200, 3), 0, ""};
  auto first = store_->AddVersion(map->id, RandomGrid(5, 5, 4), "import", "a", std::nullopt, "");
  if (first.ok()) c.version->parent_id = first->id;
  auto saved = store_->ApplyChanges(map->id, c, "a");
  EXPECT_EQ(saved.status().code(), "storage_full");
  ASSERT_TRUE(db_->Exec("PRAGMA max_page_count = 1073741823", "lift the limit").ok());
  EXPECT_TRUE(store_->ApplyChanges(map->id, c, "a").ok());
}

TEST_F(StorageFailureTest, AReadOnlyDatabaseIsReportedWithThePath) {
  auto map = store_->CreateMap("home", "alice");
  ASSERT_TRUE(map.ok());
  auto v1 = store_->AddVersion(map->id, RandomGrid(20, 10, 1), "import", "a", std::nullopt, "");
  ASSERT_TRUE(v1.ok());
  ASSERT_TRUE(db_->Exec("PRAGMA query_only = 1", "make read-only").ok());
  for (const nav::Status& s :
       {store_->Approve(map->id, v1->id, "a"),
        store_->ImportVersion("office", RandomGrid(20, 10, 2), "a", "").status(),
        store_->PutDestination({0, map->id, "hall", nav::Pose2()}, "a").status()}) {
    EXPECT_EQ(s.code(), "storage_read_only") << s.ToString();
    EXPECT_THAT(s.message(), HasSubstr("read-only"));
    EXPECT_THAT(s.message(), HasSubstr(path_));
  }
  // Reads go on.
  EXPECT_TRUE(store_->LoadGrid(v1->id).ok());
  EXPECT_TRUE(store_->Ping().ok());
  EXPECT_EQ(store_->ListMaps()->size(), 1u);
}

// A save with a version, places and zones: everything lands, or (one bad item anywhere)
// nothing does, not even an audit entry.
class MapChangesTest : public MapStoreTest {
 protected:
  void SetUp() override {
    MapStoreTest::SetUp();
    auto map = store_->CreateMap("home", "alice");
    ASSERT_TRUE(map.ok());
    map_ = map->id;
    auto v1 = store_->AddVersion(map_, RandomGrid(20, 10, 1), "import", "alice", std::nullopt, "");
    ASSERT_TRUE(v1.ok());
    v1_ = v1->id;
    auto hall = store_->PutDestination({0, map_, "hall", nav::Pose2(1, 1, 0)}, "alice");
    auto stairs =
        store_->PutZone({0, map_, "stairs", "keep_out", 0.0, {{0, 0}, {1, 0}, {1, 1}}}, "alice");
    ASSERT_TRUE(hall.ok() && stairs.ok());
    hall_ = hall->id;
    stairs_ = stairs->id;
  }
  // A new version, the hall renamed and moved, a kitchen added, the stairs zone replaced by a
  // slow one.
  MapChanges GoodChanges() const {
    MapChanges c;
    c.version = MapChanges::NewVersion{RandomGrid(20, 10, 2), v1_, "moved the sofa"};
    c.destinations = {{hall_, map_, "front hall", nav::Pose2(1.5, 1, 0.2)},
                      {0, map_, "kitchen", nav::Pose2(2, 3, 1.0)}};
    c.deleted_zones = {stairs_};
    c.zones = {{0, map_, "corridor", "slow", 0.4, {{0, 0}, {2, 0}, {2, 1}}}};
    return c;
  }
  std::size_t AuditSize() const { return store_->ListAudit(1000)->size(); }

  std::int64_t map_ = 0, v1_ = 0, hall_ = 0, stairs_ = 0;
};

TEST_F(MapChangesTest, AGoodSaveLandsWhole) {
  auto applied = store_->ApplyChanges(map_, GoodChanges(), "bob");
  ASSERT_TRUE(applied.ok()) << applied.status().ToString();
  ASSERT_TRUE(applied->version.has_value());
  EXPECT_EQ(applied->version->number, 2);
  EXPECT_EQ(applied->version->parent_id, v1_);
  EXPECT_EQ(applied->version->source, "edit");
  EXPECT_EQ(applied->version->author, "bob");
  EXPECT_EQ(*store_->LoadGrid(applied->version->id), RandomGrid(20, 10, 2));
  ASSERT_EQ(applied->destinations.size(), 2u);
  EXPECT_EQ(applied->destinations[0].id, hall_);
  EXPECT_GT(applied->destinations[1].id, hall_);
  auto places = store_->ListDestinations(map_);
  ASSERT_EQ(places->size(), 2u);
  EXPECT_EQ((*places)[0].name, "front hall");
  EXPECT_DOUBLE_EQ((*places)[0].pose.x(), 1.5);
  auto zones = store_->ListZones(map_);
  ASSERT_EQ(zones->size(), 1u);
  EXPECT_EQ((*zones)[0].name, "corridor");
  EXPECT_DOUBLE_EQ((*zones)[0].speed_limit, 0.4);
}

TEST_F(MapChangesTest, AnyBadItemWritesNothing) {
  const std::size_t audit = AuditSize();
  const auto unchanged = [&] {
    EXPECT_EQ(store_->ListVersions(map_)->size(), 1u);
    auto places = store_->ListDestinations(map_);
    ASSERT_EQ(places->size(), 1u);
    EXPECT_EQ((*places)[0].name, "hall");
    auto zones = store_->ListZones(map_);
    ASSERT_EQ(zones->size(), 1u);
    EXPECT_EQ((*zones)[0].name, "stairs");
    EXPECT_EQ(AuditSize(), audit);
  };
  // Checked before the transaction: a zone with two corners.
  MapChanges c = GoodChanges();
  c.zones.push_back({0, map_, "bad", "keep_out", 0.0, {{0, 0}, {1, 0}}});
  auto r = store_->ApplyChanges(map_, c, "bob");
  EXPECT_EQ(r.status().code(), "invalid_argument");
  EXPECT_THAT(r.status().message(), HasSubstr("zones[1]: polygon needs at least 3 corners"));
  unchanged();
  // Found inside the transaction, after the deletes and the first writes: a taken name,
  // an unknown id, a parent from nowhere.
  c = GoodChanges();
  c.destinations.push_back({0, map_, "kitchen", nav::Pose2()});
  r = store_->ApplyChanges(map_, c, "bob");
  EXPECT_EQ(r.status().code(), "already_exists");
  EXPECT_THAT(r.status().message(), HasSubstr("destinations[2]"));
  unchanged();
  c = GoodChanges();
  c.deleted_destinations = {hall_ + 100};
  EXPECT_EQ(store_->ApplyChanges(map_, c, "bob").status().code(), "not_found");
  unchanged();
  c = GoodChanges();
  c.zones[0].id = stairs_ + 100;
  EXPECT_EQ(store_->ApplyChanges(map_, c, "bob").status().code(), "not_found");
  unchanged();
  c = GoodChanges();
  c.version->parent_id = v1_ + 100;
  EXPECT_EQ(store_->ApplyChanges(map_, c, "bob").status().code(), "invalid_argument");
  unchanged();
  EXPECT_EQ(store_->ApplyChanges(map_ + 100, GoodChanges(), "bob").status().code(), "not_found");
  unchanged();
  // And the store still works afterwards (no transaction left open).
  EXPECT_TRUE(store_->ApplyChanges(map_, GoodChanges(), "bob").ok());
  EXPECT_EQ(store_->ListVersions(map_)->size(), 2u);
}

TEST_F(MapChangesTest, ADeletedNameCanBeReusedInTheSameSave) {
  MapChanges c;
  c.deleted_destinations = {hall_};
  c.destinations = {{0, map_, "hall", nav::Pose2(4, 4, 0)}};
  auto r = store_->ApplyChanges(map_, c, "bob");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_FALSE(r->version.has_value());
  auto places = store_->ListDestinations(map_);
  ASSERT_EQ(places->size(), 1u);
  EXPECT_DOUBLE_EQ((*places)[0].pose.x(), 4.0);
  EXPECT_EQ(store_->ListVersions(map_)->size(), 1u);
}

}  // namespace
}  // namespace autochair::maps
