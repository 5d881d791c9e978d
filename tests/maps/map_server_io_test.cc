#include "maps/map_server_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace autochair::maps {
namespace {

namespace fs = std::filesystem;
using nav::Status;
using ::testing::HasSubstr;

std::string Bytes(std::initializer_list<unsigned char> bytes) {
  return std::string(bytes.begin(), bytes.end());
}

const char kGoodYaml[] =
    "image: m.pgm\nresolution: 0.05\norigin: [-1.5, 2.25, 0.0]\nnegate: 0\n"
    "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";

class MapServerIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::path(::testing::TempDir()) /
        ("map_io_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& bytes) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }
  // A 3 x 2 P5 image: top row white (free), black (occupied), grey (unknown); bottom row
  // black, white, white.
  std::string WriteGoodMap() {
    Write("m.pgm", "P5\n3 2\n255\n" + Bytes({254, 0, 205, 0, 254, 254}));
    return Write("m.yaml", kGoodYaml);
  }
  std::string Code(const std::string& yaml) {
    return LoadMapServerMap(Write("m.yaml", yaml)).status().code();
  }

  fs::path dir_;
};

TEST_F(MapServerIoTest, LoadsTrinaryMapWithRowZeroAtTheBottom) {
  auto grid = LoadMapServerMap(WriteGoodMap());
  ASSERT_TRUE(grid.ok()) << grid.status().ToString();
  EXPECT_EQ(grid->width(), 3);
  EXPECT_EQ(grid->height(), 2);
  EXPECT_DOUBLE_EQ(grid->resolution(), 0.05);
  EXPECT_EQ(grid->origin(), Eigen::Vector2d(-1.5, 2.25));
  // The image's first row is the map's top row (y = 1).
  EXPECT_EQ(grid->at({0, 1}), nav::kCellFree);
  EXPECT_EQ(grid->at({1, 1}), nav::kCellOccupied);
  EXPECT_EQ(grid->at({2, 1}), nav::kCellUnknown);
  EXPECT_EQ(grid->at({0, 0}), nav::kCellOccupied);
  EXPECT_EQ(grid->at({1, 0}), nav::kCellFree);
  EXPECT_EQ(grid->at({2, 0}), nav::kCellFree);
}

TEST_F(MapServerIoTest, ReadsAsciiPgmWithComments) {
  Write("m.pgm", "P2\n# a comment\n3 2 # trailing\n255\n254 0 205\n0 254 254\n");
  auto grid = LoadMapServerMap(Write("m.yaml", kGoodYaml));
  ASSERT_TRUE(grid.ok()) << grid.status().ToString();
  EXPECT_EQ(grid->at({1, 1}), nav::kCellOccupied);
  EXPECT_EQ(grid->at({2, 1}), nav::kCellUnknown);
  EXPECT_EQ(grid->at({1, 0}), nav::kCellFree);
}

TEST_F(MapServerIoTest, ScalesSixteenBitAndSmallMaxval) {
  auto wide = DecodePgm("P5 2 1 65535\n" + Bytes({255, 255, 0, 0}), "w");
  ASSERT_TRUE(wide.ok()) << wide.status().ToString();
  EXPECT_EQ(wide->pixels, (std::vector<std::uint8_t>{255, 0}));
  auto small = DecodePgm("P2 2 1 1\n1 0\n", "s");
  ASSERT_TRUE(small.ok()) << small.status().ToString();
  EXPECT_EQ(small->pixels, (std::vector<std::uint8_t>{255, 0}));
}

TEST_F(MapServerIoTest, ModesAndNegate) {
  MapServerMetadata meta;
  EXPECT_EQ(PixelToOccupancy(254, meta), nav::kCellFree);
  EXPECT_EQ(PixelToOccupancy(0, meta), nav::kCellOccupied);
  EXPECT_EQ(PixelToOccupancy(205, meta), nav::kCellUnknown);
  meta.negate = true;
  EXPECT_EQ(PixelToOccupancy(0, meta), nav::kCellFree);
  EXPECT_EQ(PixelToOccupancy(255, meta), nav::kCellOccupied);
  meta.negate = false;
  meta.mode = MapServerMode::kScale;
  const std::int8_t mid = PixelToOccupancy(150, meta);  // occ 0.41: between the thresholds
  EXPECT_GT(mid, 1);
  EXPECT_LT(mid, 99);
  EXPECT_EQ(PixelToOccupancy(254, meta), nav::kCellFree);
  meta.mode = MapServerMode::kRaw;
  EXPECT_EQ(PixelToOccupancy(42, meta), 42);
  EXPECT_EQ(PixelToOccupancy(255, meta), nav::kCellUnknown);
}

TEST_F(MapServerIoTest, RoundTripsThroughSave) {
  nav::Grid grid(Eigen::Vector2d(-27.393, -48.5884), 0.05, 37, 23);
  std::mt19937 rng(7);
  const std::int8_t values[] = {nav::kCellUnknown, nav::kCellFree, nav::kCellOccupied};
  for (auto& c : grid.cells()) c = values[rng() % 3];
  const std::string yaml = (dir_ / "saved.yaml").string();
  ASSERT_TRUE(SaveMapServerMap(grid, yaml).ok());
  EXPECT_TRUE(fs::exists(dir_ / "saved.pgm"));
  EXPECT_FALSE(fs::exists(dir_ / "saved.pgm.tmp"));
  EXPECT_FALSE(fs::exists(dir_ / "saved.yaml.tmp"));
  auto loaded = LoadMapServerMap(yaml);
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_EQ(*loaded, grid);
  // Saving again over the same files works (rename replaces).
  grid.at({0, 0}) = nav::kCellOccupied;
  ASSERT_TRUE(SaveMapServerMap(grid, yaml).ok());
  EXPECT_EQ(LoadMapServerMap(yaml)->at({0, 0}), nav::kCellOccupied);
}

TEST_F(MapServerIoTest, SaveToMissingFolderFails) {
  nav::Grid grid(Eigen::Vector2d::Zero(), 0.05, 2, 2, nav::kCellFree);
  const Status s = SaveMapServerMap(grid, (dir_ / "no" / "such" / "m.yaml").string());
  EXPECT_EQ(s.code(), "map_write_failed");
}

TEST_F(MapServerIoTest, MissingFilesNameTheFile) {
  auto r = LoadMapServerMap((dir_ / "absent.yaml").string());
  EXPECT_EQ(r.status().code(), "file_not_found");
  EXPECT_THAT(r.status().message(), HasSubstr("absent.yaml"));
  auto img = LoadMapServerMap(Write("m.yaml", kGoodYaml));  // m.pgm not written
  EXPECT_EQ(img.status().code(), "file_not_found");
  EXPECT_THAT(img.status().message(), HasSubstr("m.pgm"));
  EXPECT_THAT(img.status().message(), HasSubstr("image"));
}

TEST_F(MapServerIoTest, BadYamlIsTyped) {
  WriteGoodMap();
  EXPECT_EQ(Code("image: [unclosed\n"), "bad_map_yaml");
  EXPECT_EQ(Code("- just\n- a list\n"), "bad_map_yaml");
}

TEST_F(MapServerIoTest, EachMissingKeyIsNamed) {
  WriteGoodMap();
  for (const std::string key :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    std::string yaml;
    std::istringstream lines(kGoodYaml);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind(key + ":", 0) != 0) yaml += line + "\n";
    }
    auto r = LoadMapServerMap(Write("m.yaml", yaml));
    EXPECT_EQ(r.status().code(), "missing_map_field") << key;
    EXPECT_THAT(r.status().message(), HasSubstr("'" + key + "'"));
    EXPECT_THAT(r.status().message(), HasSubstr("m.yaml"));
  }
  // mode is optional (trinary).
  EXPECT_TRUE(LoadMapServerMap(Write("m.yaml",
                                     "image: m.pgm\nresolution: 0.05\n"
                                     "origin: [0, 0, 0]\nnegate: 0\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n"))
                  .ok());
}

TEST_F(MapServerIoTest, BadFieldsAreNamed) {
  WriteGoodMap();
  const std::string base = "image: m.pgm\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  auto expect = [&](const std::string& extra, const std::string& code, const std::string& field) {
    auto r = LoadMapServerMap(Write("m.yaml", base + extra));
    EXPECT_EQ(r.status().code(), code) << extra;
    EXPECT_THAT(r.status().message(), HasSubstr(field)) << extra;
  };
  expect("resolution: -1\norigin: [0, 0, 0]\n", "bad_map_field", "resolution");
  expect("resolution: abc\norigin: [0, 0, 0]\n", "bad_map_field", "resolution");
  expect("resolution: 0.05\norigin: [0, 0]\n", "bad_map_field", "origin");
  expect("resolution: 0.05\norigin: [0, x, 0]\n", "bad_map_field", "origin");
  expect("resolution: 0.05\norigin: [0, 0, 0.5]\n", "unsupported_map", "yaw");
  expect("resolution: 0.05\norigin: [0, 0, 0]\nmode: fancy\n", "bad_map_field", "mode");
  auto r = LoadMapServerMap(Write("m.yaml",
                                  "image: m.pgm\nresolution: 0.05\norigin: [0,0,0]\n"
                                  "negate: 2\noccupied_thresh: 0.65\n"
                                  "free_thresh: 0.196\n"));
  EXPECT_EQ(r.status().code(), "bad_map_field");
  EXPECT_THAT(r.status().message(), HasSubstr("negate"));
  r = LoadMapServerMap(Write("m.yaml",
                             "image: m.pgm\nresolution: 0.05\norigin: [0,0,0]\n"
                             "negate: 0\noccupied_thresh: 0.1\nfree_thresh: 0.5\n"));
  EXPECT_EQ(r.status().code(), "bad_map_field");
  r = LoadMapServerMap(Write("m.yaml",
                             "image: m.pgm\nresolution: 0.05\norigin: [0,0,0]\n"
                             "negate: 0\noccupied_thresh: 1.5\nfree_thresh: 0.5\n"));
  EXPECT_EQ(r.status().code(), "bad_map_field");
  EXPECT_THAT(r.status().message(), HasSubstr("occupied_thresh"));
}

TEST_F(MapServerIoTest, BadImagesAreTyped) {
  const std::string yaml = Write("m.yaml", kGoodYaml);
  auto code_for = [&](const std::string& pgm) {
    Write("m.pgm", pgm);
    return LoadMapServerMap(yaml).status();
  };
  EXPECT_EQ(code_for("P6\n3 2\n255\nxxxxxxxxxxxxxxxxxx").code(), "bad_map_image");
  EXPECT_EQ(code_for("P5\n3\n").code(), "bad_map_image");
  EXPECT_EQ(code_for("P5\n0 2\n255\n").code(), "bad_map_image");
  EXPECT_EQ(code_for("P5\n3 2\n0\n").code(), "bad_map_image");
  EXPECT_EQ(code_for("P5\n99999999 99999999\n255\n").code(), "bad_map_image");
  const Status truncated = code_for("P5\n3 2\n255\n" + Bytes({254, 254}));
  EXPECT_EQ(truncated.code(), "bad_map_image");
  EXPECT_THAT(truncated.message(), HasSubstr("truncated"));
  EXPECT_THAT(truncated.message(), HasSubstr("m.pgm"));
  EXPECT_EQ(code_for("P2\n3 2\n255\n1 2 3\n").code(), "bad_map_image");
  EXPECT_EQ(code_for("P2\n1 1\n10\n11\n").code(), "bad_map_image");
  EXPECT_EQ(code_for("\x89PNG\r\n\x1a\n0000").code(), "bad_map_image");
  EXPECT_EQ(code_for("").code(), "bad_map_image");
}

// Found by tests/fuzz (map_import, corpus/map_import/crash-size-overflow): sides whose product
// overflows a long long (undefined behaviour) could pass the size check.
TEST_F(MapServerIoTest, SidesWhoseProductOverflowsAreRefused) {
  for (const std::string pgm :
       {"P2\n254 2522222222222222222 205\n205 205\n", "P5\n4611686018427387904 4 255\n",
        "P5\n3037000500 3037000500 255\n"}) {
    const auto image = DecodePgm(pgm, "m.pgm");
    ASSERT_FALSE(image.ok()) << pgm;
    EXPECT_EQ(image.status().code(), "bad_map_image");
    EXPECT_THAT(image.status().message(), HasSubstr("image size"));
  }
}

TEST_F(MapServerIoTest, LoadsTheSharedMaps) {
  const fs::path maps = fs::path(AUTOCHAIR_SHARED_DATA_DIR) / "maps";
  if (!fs::exists(maps / "intel.yaml")) {
    GTEST_SKIP() << "shared data absent: " << maps << " (real-map checks skipped)";
  }
  for (const char* name : {"intel", "aces", "freiburg-079"}) {
    const fs::path yaml = maps / (std::string(name) + ".yaml");
    if (!fs::exists(yaml)) {
      ADD_FAILURE() << yaml << " missing while intel.yaml is present";
      continue;
    }
    auto grid = LoadMapServerMap(yaml.string());
    ASSERT_TRUE(grid.ok()) << name << ": " << grid.status().ToString();
    EXPECT_DOUBLE_EQ(grid->resolution(), 0.05) << name;
    EXPECT_GT(grid->width(), 100) << name;
    EXPECT_GT(grid->height(), 100) << name;
    std::size_t free = 0, occupied = 0, unknown = 0;
    for (std::int8_t c : grid->cells()) {
      free += c == nav::kCellFree;
      occupied += c == nav::kCellOccupied;
      unknown += c == nav::kCellUnknown;
    }
    EXPECT_EQ(free + occupied + unknown, grid->cells().size()) << name << ": trinary only";
    EXPECT_GT(free, grid->cells().size() / 20) << name;
    EXPECT_GT(occupied, 1000u) << name;
    // Saving and reloading a real map is lossless.
    const std::string out = (dir_ / (std::string(name) + ".yaml")).string();
    ASSERT_TRUE(SaveMapServerMap(*grid, out).ok());
    auto again = LoadMapServerMap(out);
    ASSERT_TRUE(again.ok()) << again.status().ToString();
    EXPECT_EQ(*again, *grid) << name;
  }
}

}  // namespace
}  // namespace autochair::maps
