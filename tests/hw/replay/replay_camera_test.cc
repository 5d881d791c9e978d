#include "hw/replay/replay_camera.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace autochair::hw {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

nav::RgbdFrame SyntheticFrame(double t, int seed) {
  nav::RgbdFrame f;
  f.intrinsics.width = 32;
  f.intrinsics.height = 24;
  f.stamp = nav::TimeFromSeconds(t);
  const std::size_t n = 32 * 24;
  for (std::size_t i = 0; i < n; ++i) {
    f.depth_mm.push_back(static_cast<std::uint16_t>((i * 37 + seed * 1000) % 60000));
    for (int c = 0; c < 3; ++c)
      f.rgb.push_back(static_cast<std::uint8_t>((i * 7 + c * 50 + seed) % 256));
  }
  return f;
}

class ReplayCameraTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::path(::testing::TempDir()) /
        ("replay_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Record(int frames) {
    auto writer = RecordingWriter::Create(dir_.string());
    ASSERT_TRUE(writer.ok()) << writer.status().ToString();
    for (int i = 0; i < frames; ++i)
      ASSERT_TRUE(writer->Write(SyntheticFrame(100.0 + 0.1 * i, i)).ok());
  }
  fs::path dir_;
};

TEST_F(ReplayCameraTest, RecordedFramesComeBackExactlyAndOnTime) {
  Record(5);
  auto cam = ReplayCamera::Open(dir_.string(), /*loop=*/false);
  ASSERT_TRUE(cam.ok()) << cam.status().ToString();
  const nav::Time t0 = nav::TimeFromSeconds(7.0);
  auto first = (*cam)->Poll(t0);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->depth_mm, SyntheticFrame(100.0, 0).depth_mm);
  EXPECT_EQ(first->rgb, SyntheticFrame(100.0, 0).rgb);
  EXPECT_EQ(first->stamp, t0);
  EXPECT_FALSE((*cam)->Poll(t0 + nav::FromSeconds(0.05)).has_value());
  // Late polling skips to the newest due frame.
  auto later = (*cam)->Poll(t0 + nav::FromSeconds(0.35));
  ASSERT_TRUE(later.has_value());
  EXPECT_EQ(later->depth_mm, SyntheticFrame(100.3, 3).depth_mm);
  EXPECT_NEAR(nav::ToSeconds(later->stamp - t0), 0.3, 1e-6);
  EXPECT_TRUE((*cam)->Poll(t0 + nav::FromSeconds(0.45)).has_value());
  EXPECT_FALSE((*cam)->Poll(t0 + nav::FromSeconds(5.0)).has_value());
  EXPECT_TRUE((*cam)->finished());
  EXPECT_FALSE((*cam)->status().connected);
}

TEST_F(ReplayCameraTest, LoopingStartsAgain) {
  Record(3);
  auto cam = ReplayCamera::Open(dir_.string(), /*loop=*/true);
  ASSERT_TRUE(cam.ok());
  const nav::Time t0 = nav::TimeFromSeconds(1.0);
  int delivered = 0;
  for (int k = 0; k <= 12; ++k)
    delivered += (*cam)->Poll(t0 + nav::FromSeconds(0.1 * k)).has_value();
  EXPECT_GE(delivered, 11);
  EXPECT_FALSE((*cam)->finished());
}

TEST_F(ReplayCameraTest, BadRecordingsAreClearErrors) {
  EXPECT_THAT(ReplayCamera::Open((dir_ / "missing").string(), false).status().message(),
              HasSubstr("camera.json"));
  Record(2);
  {
    std::ofstream f(dir_ / "frames.txt", std::ios::app);
    f << "not-a-number rgb/x.png\n";
  }
  EXPECT_THAT(ReplayCamera::Open(dir_.string(), false).status().message(),
              HasSubstr("frames.txt:5: expected"));
}

TEST_F(ReplayCameraTest, AWrongSizedImageIsCountedNotCrashed) {
  Record(2);
  // Replace frame 1's depth with one of another size.
  auto index = ReadRecordingIndex(dir_.string());
  ASSERT_TRUE(index.ok());
  nav::RgbdFrame small = SyntheticFrame(0, 0);
  small.intrinsics.width = 16;
  small.intrinsics.height = 12;
  small.depth_mm.resize(16 * 12);
  small.rgb.resize(16 * 12 * 3);
  const fs::path other = dir_ / "other";
  auto w = RecordingWriter::Create(other.string());
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE(w->Write(small).ok());
  const auto small_index = ReadRecordingIndex(other.string());
  fs::copy_file(other / small_index->frames[0].depth_path, dir_ / index->frames[1].depth_path,
                fs::copy_options::overwrite_existing);
  auto frame = ReadRecordedFrame(dir_.string(), *index, 1);
  ASSERT_FALSE(frame.ok());
  EXPECT_THAT(frame.status().message(), HasSubstr("differs from camera.json"));
  auto cam = ReplayCamera::Open(dir_.string(), false);
  ASSERT_TRUE(cam.ok());
  const nav::Time t0 = nav::TimeFromSeconds(0);
  EXPECT_TRUE((*cam)->Poll(t0).has_value());
  EXPECT_FALSE((*cam)->Poll(t0 + nav::FromSeconds(0.1)).has_value());
  EXPECT_EQ((*cam)->status().errors, 1u);
}

TEST_F(ReplayCameraTest, TheWriterRefusesANonEmptyFolder) {
  Record(1);
  EXPECT_THAT(RecordingWriter::Create(dir_.string()).status().message(), HasSubstr("not empty"));
}

}  // namespace
}  // namespace autochair::hw
