// PNG images, the three modes and exact round trips of map_server maps.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "maps/map_server_io.h"

namespace autochair::maps {
namespace {

namespace fs = std::filesystem;

class MapServerFormatsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::path(::testing::TempDir()) /
        ("map_fmt_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

nav::Grid GridOf(std::initializer_list<std::int8_t> values, int w, int h) {
  nav::Grid g(Eigen::Vector2d(1.25, -2.5), 0.1, w, h);
  std::copy(values.begin(), values.end(), g.cells().begin());
  return g;
}

TEST_F(MapServerFormatsTest, PngEncodesAndDecodesGrey) {
  GrayImage image{3, 2, {0, 1, 2, 253, 254, 255}};
  auto png = EncodePng(image);
  ASSERT_TRUE(png.ok());
  EXPECT_TRUE(LooksLikePng(*png));
  auto back = DecodePng(*png, "x.png");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(*back, image);
  EXPECT_EQ(DecodePng("\x89PNG\r\n\x1a\nbroken", "x.png").status().code(), "bad_map_image");
}

TEST_F(MapServerFormatsTest, EveryModeRoundTripsItsValuesInPgmAndPng) {
  std::mt19937 rng(11);
  for (MapServerMode mode : {MapServerMode::kTrinary, MapServerMode::kScale, MapServerMode::kRaw}) {
    for (bool negate : {false, true}) {
      for (MapImageFormat format : {MapImageFormat::kPgm, MapImageFormat::kPng}) {
        nav::Grid grid(Eigen::Vector2d(-4.05, 7.1), 0.05, 41, 17);
        for (auto& c : grid.cells()) {
          const int r = static_cast<int>(rng() % 102) - 1;
          if (mode == MapServerMode::kTrinary) {
            c = r < 10 ? nav::kCellUnknown : r < 60 ? nav::kCellFree : nav::kCellOccupied;
          } else if (mode == MapServerMode::kScale) {
            c = static_cast<std::int8_t>(std::max(r, 0));  // scale holds no unknown
          } else {
            c = static_cast<std::int8_t>(r);
          }
        }
        MapServerMetadata meta;
        meta.mode = mode;
        meta.negate = negate;
        const std::string yaml = (dir_ / "m.yaml").string();
        ASSERT_TRUE(SaveMapServerMap(grid, yaml, meta, format).ok());
        auto back = LoadMapServerMap(yaml);
        ASSERT_TRUE(back.ok()) << back.status().ToString();
        if (mode == MapServerMode::kScale) {
          // Scale reaches every value the thresholds leave room for; each within one step.
          int worst = 0;
          for (std::size_t i = 0; i < grid.cells().size(); ++i) {
            worst = std::max(worst, std::abs(grid.cells()[i] - back->cells()[i]));
          }
          EXPECT_LE(worst, 1) << "negate " << negate;
        } else {
          EXPECT_EQ(*back, grid) << "mode " << static_cast<int>(mode) << " negate " << negate;
        }
      }
    }
  }
}

TEST_F(MapServerFormatsTest, YamlTextParsesBack) {
  MapServerMetadata meta;
  meta.image = "floor.png";
  meta.resolution = 0.025;
  meta.origin = {-10.5, 3.75};
  meta.mode = MapServerMode::kRaw;
  meta.negate = true;
  auto back = ParseMapServerYaml(MapServerYaml(meta), "x.yaml");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->image, "floor.png");
  EXPECT_DOUBLE_EQ(back->resolution, 0.025);
  EXPECT_DOUBLE_EQ(back->origin.x(), -10.5);
  EXPECT_EQ(back->mode, MapServerMode::kRaw);
  EXPECT_TRUE(back->negate);
  EXPECT_EQ(ParseMapServerYaml("image: [", "x.yaml").status().code(), "bad_map_yaml");
}

TEST_F(MapServerFormatsTest, TrinaryGradedValuesFollowMapSaver) {
  const nav::Grid grid = GridOf({10, 40, 80, -1}, 4, 1);
  const GrayImage image = ImageFromGrid(grid, MapServerMetadata{});
  EXPECT_EQ(image.pixels, (std::vector<std::uint8_t>{254, 205, 0, 205}));
}

TEST_F(MapServerFormatsTest, SharedMapsRoundTripPixelForPixel) {
  const fs::path maps = fs::path(AUTOCHAIR_SHARED_DATA_DIR) / "maps";
  if (!fs::exists(maps / "intel.yaml")) {
    GTEST_SKIP() << "shared data absent: " << maps << " (real-map round trips skipped)";
  }
  for (const char* name : {"intel", "aces", "freiburg-079"}) {
    const fs::path yaml = maps / (std::string(name) + ".yaml");
    auto meta = ReadMapServerYaml(yaml.string());
    ASSERT_TRUE(meta.ok()) << meta.status().ToString();
    auto original = DecodeMapImage(ReadFile(maps / meta->image), name);
    ASSERT_TRUE(original.ok());
    const nav::Grid grid = GridFromImage(*original, *meta);
    EXPECT_EQ(ImageFromGrid(grid, *meta), *original) << name;
    // Through PNG files and back.
    const std::string out = (dir_ / (std::string(name) + ".yaml")).string();
    ASSERT_TRUE(SaveMapServerMap(grid, out, *meta, MapImageFormat::kPng).ok());
    auto again = LoadMapServerMap(out);
    ASSERT_TRUE(again.ok()) << again.status().ToString();
    EXPECT_EQ(*again, grid) << name;
    auto png_image = DecodeMapImage(ReadFile(dir_ / (std::string(name) + ".png")), name);
    ASSERT_TRUE(png_image.ok());
    EXPECT_EQ(*png_image, *original) << name;
  }
}

}  // namespace
}  // namespace autochair::maps
