#include "hw/openni2/openni2_frames.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/hw/openni2/device_fixture.h"

namespace autochair::hw::openni2 {
namespace {

using testing::EncodeAsDevice;
using testing::Encoding;
using ::testing::HasSubstr;
using testing::RawFrame;
using testing::RecordedFrame;

constexpr double kPi = 3.14159265358979323846;
double Rad(double deg) { return deg * kPi / 180.0; }

ConversionSpec Spec(bool flip = false) {
  ConversionSpec spec;
  spec.width = 640;
  spec.height = 480;
  spec.intrinsics = testing::PrimeSenseIntrinsics();
  spec.flip = flip;
  return spec;
}

std::vector<std::uint16_t> FlipDepth(const std::vector<std::uint16_t>& d, int w, int h) {
  std::vector<std::uint16_t> out(d.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out[y * w + (w - 1 - x)] = d[y * w + x];
  return out;
}

std::vector<std::uint8_t> FlipRgb(const std::vector<std::uint8_t>& d, int w, int h) {
  std::vector<std::uint8_t> out(d.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) out[(y * w + (w - 1 - x)) * 3 + c] = d[(y * w + x) * 3 + c];
  return out;
}

TEST(Openni2FramesTest, TheFixtureIsARealisticRecording) {
  ASSERT_EQ(testing::RecordedFrameCount(), 4u);
  const nav::RgbdFrame f = RecordedFrame(0);
  ASSERT_TRUE(f.HasConsistentSize());
  ASSERT_EQ(f.intrinsics.width, 640);
  std::size_t returns = 0;
  for (std::uint16_t v : f.depth_mm) returns += v != 0;
  // Most of the office is in range; some pixels (far, black, glass) return nothing.
  EXPECT_GT(returns, f.depth_mm.size() / 2);
  EXPECT_LT(returns, f.depth_mm.size());
  EXPECT_NE(RecordedFrame(0).depth_mm, RecordedFrame(3).depth_mm);  // the chair turned
}

TEST(Openni2FramesTest, MillimetreDepthAndSameSizeColourPassUnchanged) {
  for (std::size_t i = 0; i < testing::RecordedFrameCount(); ++i) {
    const nav::RgbdFrame rec = RecordedFrame(i);
    const RawFrame raw = EncodeAsDevice(rec, Encoding{});
    auto out = ConvertDeviceFrame(raw.View(), Spec());
    ASSERT_TRUE(out.ok()) << out.status().ToString();
    EXPECT_EQ(out->depth_mm, rec.depth_mm) << "frame " << i;
    EXPECT_EQ(out->rgb, rec.rgb) << "frame " << i;
    EXPECT_TRUE(out->HasConsistentSize());
    EXPECT_DOUBLE_EQ(out->intrinsics.fx, rec.intrinsics.fx);
  }
}

TEST(Openni2FramesTest, PaddedDriverRowsAreRead) {
  const nav::RgbdFrame rec = RecordedFrame(1);
  Encoding e;
  e.row_padding_bytes = 64;  // junk bytes after every row, as some drivers' strides
  auto out = ConvertDeviceFrame(EncodeAsDevice(rec, e).View(), Spec());
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_EQ(out->depth_mm, rec.depth_mm);
  EXPECT_EQ(out->rgb, rec.rgb);
}

TEST(Openni2FramesTest, HundredMicrometreDepthIsScaledToMillimetres) {
  const nav::RgbdFrame rec = RecordedFrame(2);
  Encoding e;
  e.depth_format = PixelFormat::kDepth100um;
  auto out = ConvertDeviceFrame(EncodeAsDevice(rec, e).View(), Spec());
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_EQ(out->depth_mm, rec.depth_mm);

  // Tenths of a millimetre are rounded to the nearest millimetre.
  RawFrame raw = EncodeAsDevice(rec, e);
  auto set = [&](int i, std::uint16_t v) {
    raw.depth.bytes[2 * i] = v & 0xFF;
    raw.depth.bytes[2 * i + 1] = v >> 8;
  };
  set(0, 12344);
  set(1, 12345);
  set(2, 65535);
  auto rounded = ConvertDeviceFrame(raw.View(), Spec());
  ASSERT_TRUE(rounded.ok());
  EXPECT_EQ(rounded->depth_mm[0], 1234);
  EXPECT_EQ(rounded->depth_mm[1], 1235);
  EXPECT_EQ(rounded->depth_mm[2], 6554);
}

TEST(Openni2FramesTest, MirroredFramesAreFlippedBack) {
  const nav::RgbdFrame rec = RecordedFrame(0);
  Encoding e;
  e.mirrored = true;
  const RawFrame raw = EncodeAsDevice(rec, e);
  // The raw buffer really is mirrored: its first pixel is the recording's last of the row.
  ASSERT_EQ(raw.depth.bytes[0] | (raw.depth.bytes[1] << 8), rec.depth_mm[639]);
  auto out = ConvertDeviceFrame(raw.View(), Spec());
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_EQ(out->depth_mm, rec.depth_mm);
  EXPECT_EQ(out->rgb, rec.rgb);

  // The "mirror" option flips frames the driver says are not mirrored...
  auto flipped = ConvertDeviceFrame(EncodeAsDevice(rec, Encoding{}).View(), Spec(/*flip=*/true));
  ASSERT_TRUE(flipped.ok());
  EXPECT_EQ(flipped->depth_mm, FlipDepth(rec.depth_mm, 640, 480));
  EXPECT_EQ(flipped->rgb, FlipRgb(rec.rgb, 640, 480));
  // ...and, with a mirroring driver, undoes the driver's flip (the flag lies both ways).
  auto both = ConvertDeviceFrame(raw.View(), Spec(/*flip=*/true));
  ASSERT_TRUE(both.ok());
  EXPECT_EQ(both->depth_mm, FlipDepth(rec.depth_mm, 640, 480));
}

TEST(Openni2FramesTest, SxgaColourIsCroppedAndResizedToTheDepthSize) {
  const nav::RgbdFrame rec = RecordedFrame(3);
  Encoding e;
  e.color_width = 1280;
  e.color_height = 1024;
  const RawFrame raw = EncodeAsDevice(rec, e);
  ASSERT_EQ(raw.color->width, 1280);
  ASSERT_EQ(raw.color->bytes.size(), 1280u * 1024u * 3u);
  auto out = ConvertDeviceFrame(raw.View(), Spec());
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  ASSERT_EQ(out->rgb.size(), 640u * 480u * 3u);
  // 2 x 2 area averaging of the repeated pixels gives the recording back exactly, and none of
  // the magenta rows below the 4:3 view leaks in.
  EXPECT_EQ(out->rgb, rec.rgb);
  EXPECT_EQ(out->depth_mm, rec.depth_mm);

  // A smaller colour image (QVGA) is enlarged to the depth size.
  Encoding small;
  small.color_width = 320;
  small.color_height = 240;
  RawFrame qvga = EncodeAsDevice(rec, small);
  auto up = ConvertDeviceFrame(qvga.View(), Spec());
  ASSERT_TRUE(up.ok()) << up.status().ToString();
  ASSERT_EQ(up->rgb.size(), 640u * 480u * 3u);
  double diff = 0;
  for (std::size_t i = 0; i < up->rgb.size(); ++i) diff += std::abs(up->rgb[i] - rec.rgb[i]);
  EXPECT_LT(diff / up->rgb.size(), 20.0);  // the same picture, blurred by the round trip
}

TEST(Openni2FramesTest, RegistrationCropKeepsTheDepthAspect) {
  const ColorCrop sxga = RegistrationCrop(1280, 1024, 640, 480);
  EXPECT_EQ(sxga.x, 0);
  EXPECT_EQ(sxga.y, 0);
  EXPECT_EQ(sxga.width, 1280);
  EXPECT_EQ(sxga.height, 960);
  const ColorCrop wide = RegistrationCrop(1280, 720, 640, 480);
  EXPECT_EQ(wide.height, 720);
  EXPECT_EQ(wide.width, 960);
  EXPECT_EQ(wide.x, 160);
  const ColorCrop same = RegistrationCrop(1280, 960, 640, 480);
  EXPECT_EQ(same.width, 1280);
  EXPECT_EQ(same.height, 960);
  // The kept 960 rows of a 1024-row image see a narrower vertical field.
  const FieldOfView fov = CroppedFov({Rad(58), Rad(48)}, 1280, 1024, sxga);
  EXPECT_NEAR(fov.horizontal_rad, Rad(58), 1e-12);
  EXPECT_NEAR(std::tan(fov.vertical_rad / 2), std::tan(Rad(24)) * 960.0 / 1024.0, 1e-12);
}

TEST(Openni2FramesTest, IntrinsicsComeFromTheFieldOfView) {
  // The recording's camera: the driver would report these fields of view for it.
  const nav::CameraIntrinsics rec = RecordedFrame(0).intrinsics;
  const FieldOfView fov{2 * std::atan(rec.width / 2.0 / rec.fx),
                        2 * std::atan(rec.height / 2.0 / rec.fy)};
  auto k = IntrinsicsFromFov(640, 480, fov, 0.5, 4.5);
  ASSERT_TRUE(k.ok());
  EXPECT_NEAR(k->fx, rec.fx, 1e-9);
  EXPECT_NEAR(k->fy, rec.fy, 1e-9);
  EXPECT_DOUBLE_EQ(k->cx, rec.cx);
  EXPECT_DOUBLE_EQ(k->cy, rec.cy);
  EXPECT_EQ(k->width, 640);
  EXPECT_EQ(k->height, 480);
  EXPECT_DOUBLE_EQ(k->max_range, 4.5);

  // A PrimeSense depth stream reports about 58.5 x 45.6 degrees: fx ~ 571, fy ~ 571.
  auto ps = IntrinsicsFromFov(640, 480, {Rad(58.5), Rad(45.6)}, 0.5, 4.5);
  ASSERT_TRUE(ps.ok());
  EXPECT_NEAR(ps->fx, 320.0 / std::tan(Rad(58.5) / 2), 1e-9);
  EXPECT_NEAR(ps->fx, 571, 2);
  EXPECT_NEAR(ps->fy, 571, 3);
  // Half the resolution, half the focal length.
  auto qvga = IntrinsicsFromFov(320, 240, {Rad(58.5), Rad(45.6)}, 0.5, 4.5);
  EXPECT_NEAR(qvga->fx, ps->fx / 2, 1e-9);
  EXPECT_DOUBLE_EQ(qvga->cx, 159.5);

  auto zero = IntrinsicsFromFov(640, 480, {0.0, Rad(45)}, 0.5, 4.5);
  ASSERT_FALSE(zero.ok());
  EXPECT_EQ(zero.status().code(), "camera_fov");
  EXPECT_FALSE(IntrinsicsFromFov(640, 480, {Rad(58), Rad(180)}, 0.5, 4.5).ok());
  EXPECT_FALSE(IntrinsicsFromFov(640, 480, {std::nan(""), Rad(45)}, 0.5, 4.5).ok());
}

TEST(Openni2FramesTest, TimestampsAreMonotonicWithTheEstimatedOffset) {
  FrameConverter converter(Spec());
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> delay_us(2000, 9000);  // USB and driver buffering
  const std::uint64_t device0 = 7'000'000;                  // the camera's clock at our t0
  const nav::Time host0 = nav::TimeFromSeconds(500.0);
  nav::Time last{};
  for (int i = 0; i < 40; ++i) {
    const nav::RgbdFrame rec = RecordedFrame(i % testing::RecordedFrameCount());
    Encoding e;
    e.timestamp_us = device0 + 33'333ull * i;
    const nav::Time capture = host0 + std::chrono::microseconds(33'333 * i);
    const nav::Time arrival = capture + std::chrono::microseconds(delay_us(rng));
    auto out = converter.Convert(EncodeAsDevice(rec, e).View(), arrival);
    ASSERT_TRUE(out.ok()) << out.status().ToString();
    EXPECT_LE(out->stamp, arrival);
    if (i > 0) {
      EXPECT_GT(out->stamp, last);
    }
    last = out->stamp;
    if (i >= 20) {
      // The offset settles on the least delayed frame: stamps within the delay spread (7 ms)
      // of the true capture time, and never after it by more than that.
      EXPECT_GE(out->stamp, capture);
      EXPECT_LE(out->stamp - capture, std::chrono::microseconds(7000));
    }
  }
  EXPECT_EQ(converter.clock().resyncs(), 0u);

  // The same capture delivered twice is refused, not stamped twice.
  Encoding again;
  again.timestamp_us = device0 + 33'333ull * 39;
  auto repeat = converter.Convert(EncodeAsDevice(RecordedFrame(0), again).View(),
                                  last + std::chrono::milliseconds(30));
  ASSERT_FALSE(repeat.ok());
  EXPECT_EQ(repeat.status().code(), "camera_frame_repeat");
}

TEST(Openni2FramesTest, ADeviceClockGoingBackwardsOrJumpingIsResynced) {
  DeviceClock clock;
  const nav::Time t0 = nav::TimeFromSeconds(100.0);
  auto at = [&](double s) { return t0 + nav::FromSeconds(s); };
  nav::Time prev = clock.ToHost(1'000'000, at(0.005)).stamp;
  EXPECT_EQ(prev, at(0.005));  // the first frame fixes the offset
  auto m = clock.ToHost(1'033'333, at(0.040));
  EXPECT_FALSE(m.resynced);
  EXPECT_NEAR(nav::ToSeconds(m.stamp - t0), 0.038333, 1e-4);  // + creep of the offset
  prev = m.stamp;
  // The camera restarted: its clock is back near zero.
  m = clock.ToHost(20'000, at(0.075));
  EXPECT_TRUE(m.resynced);
  EXPECT_THAT(m.reason, HasSubstr("backwards"));
  EXPECT_GT(m.stamp, prev);
  EXPECT_LE(m.stamp, at(0.075));
  prev = m.stamp;
  // The device clock leaps 10 s ahead of ours.
  m = clock.ToHost(10'053'333, at(0.108));
  EXPECT_TRUE(m.resynced);
  EXPECT_THAT(m.reason, HasSubstr("ahead"));
  EXPECT_GT(m.stamp, prev);
  prev = m.stamp;
  // The device clock stalls while 2 s pass on ours.
  m = clock.ToHost(10'086'666, at(2.1));
  EXPECT_TRUE(m.resynced);
  EXPECT_THAT(m.reason, HasSubstr("behind"));
  EXPECT_GT(m.stamp, prev);
  EXPECT_EQ(clock.resyncs(), 3u);
}

// --- rejected frames ---------------------------------------------------------------------------

TEST(Openni2FramesTest, WrongSizeIsRejectedNamingBothSizes) {
  nav::RgbdFrame small = RecordedFrame(0);
  // A QVGA frame (every other pixel) where VGA was asked for.
  nav::RgbdFrame qvga;
  qvga.intrinsics = small.intrinsics;
  qvga.intrinsics.width = 320;
  qvga.intrinsics.height = 240;
  for (int y = 0; y < 480; y += 2)
    for (int x = 0; x < 640; x += 2) qvga.depth_mm.push_back(small.depth_mm[y * 640 + x]);
  Encoding e;
  e.color = false;
  auto out = ConvertDeviceFrame(EncodeAsDevice(qvga, e).View(), Spec());
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), "camera_frame_size");
  EXPECT_EQ(out.status().message(), "wrong frame size 320x240, expected 640x480");
}

TEST(Openni2FramesTest, WrongFormatsAreRejected) {
  RawFrame raw = EncodeAsDevice(RecordedFrame(0), Encoding{});
  raw.depth.format = PixelFormat::kGray16;
  auto depth = ConvertDeviceFrame(raw.View(), Spec());
  ASSERT_FALSE(depth.ok());
  EXPECT_EQ(depth.status().code(), "camera_frame_format");
  EXPECT_THAT(depth.status().message(), HasSubstr("GRAY16"));
  EXPECT_THAT(depth.status().message(), HasSubstr("expected 1 mm or 100 um depth"));

  raw = EncodeAsDevice(RecordedFrame(0), Encoding{});
  raw.color->format = PixelFormat::kYuv422;
  auto color = ConvertDeviceFrame(raw.View(), Spec());
  ASSERT_FALSE(color.ok());
  EXPECT_EQ(color.status().code(), "camera_frame_format");
  EXPECT_EQ(color.status().message(), "colour stream delivers YUV422, expected RGB888");
}

TEST(Openni2FramesTest, TruncatedBuffersAreRejected) {
  RawFrame raw = EncodeAsDevice(RecordedFrame(0), Encoding{});
  raw.depth.bytes.resize(640 * 2 * 100);  // a USB transfer cut short
  auto out = ConvertDeviceFrame(raw.View(), Spec());
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), "camera_frame_truncated");
  EXPECT_THAT(out.status().message(), HasSubstr("depth frame has 128000 bytes, expected 614400"));

  raw = EncodeAsDevice(RecordedFrame(0), Encoding{});
  raw.depth.stride_bytes = 600;
  out = ConvertDeviceFrame(raw.View(), Spec());
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), "camera_frame_truncated");

  raw = EncodeAsDevice(RecordedFrame(0), Encoding{});
  raw.color->bytes.resize(1000);
  out = ConvertDeviceFrame(raw.View(), Spec());
  ASSERT_FALSE(out.ok());
  EXPECT_THAT(out.status().message(), HasSubstr("colour frame has 1000 bytes"));
}

TEST(Openni2FramesTest, AllZeroFramesAreRejected) {
  RawFrame raw = EncodeAsDevice(RecordedFrame(0), Encoding{});
  std::fill(raw.depth.bytes.begin(), raw.depth.bytes.end(), 0);
  auto out = ConvertDeviceFrame(raw.View(), Spec());
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), "camera_frame_empty");
  EXPECT_THAT(out.status().message(), HasSubstr("all zero"));
}

TEST(Openni2FramesTest, GarbageFramesAreRejected) {
  // Random bytes (a buffer never written, a desynchronised stream): most "returns" are tens of
  // metres away.
  RawFrame raw = EncodeAsDevice(RecordedFrame(0), Encoding{});
  std::mt19937 rng(3);
  for (auto& b : raw.depth.bytes) b = static_cast<std::uint8_t>(rng());
  auto out = ConvertDeviceFrame(raw.View(), Spec());
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), "camera_frame_garbage");
  EXPECT_THAT(out.status().message(), HasSubstr("beyond 15 m"));

  // Saturated: every pixel 0xFFFF.
  std::fill(raw.depth.bytes.begin(), raw.depth.bytes.end(), 0xFF);
  out = ConvertDeviceFrame(raw.View(), Spec());
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), "camera_frame_garbage");

  // One plausible value everywhere (a stuck buffer): no real scene is flat to the millimetre.
  for (std::size_t i = 0; i < raw.depth.bytes.size(); i += 2) {
    raw.depth.bytes[i] = 0xD0;  // 2000 mm
    raw.depth.bytes[i + 1] = 0x07;
  }
  out = ConvertDeviceFrame(raw.View(), Spec());
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), "camera_frame_garbage");
  EXPECT_THAT(out.status().message(), HasSubstr("every return reads 2000 mm"));

  // A recorded frame with a few far outliers is fine.
  RawFrame ok = EncodeAsDevice(RecordedFrame(1), Encoding{});
  for (int i = 0; i < 1000; ++i) ok.depth.bytes[2 * i + 1] = 0xFF;
  EXPECT_TRUE(ConvertDeviceFrame(ok.View(), Spec()).ok());
}

TEST(Openni2FramesTest, RawDeviceBuffersRoundTripThroughFiles) {
  // The fixture's device recording: every variant written as raw driver buffers and read back.
  std::vector<RawFrame> frames;
  Encoding plain, um, mirrored, sxga;
  um.depth_format = PixelFormat::kDepth100um;
  mirrored.mirrored = true;
  sxga.color_width = 1280;
  sxga.color_height = 1024;
  int i = 0;
  for (Encoding* e : {&plain, &um, &mirrored, &sxga}) {
    e->timestamp_us = 1'000'000 + 33'333ull * i;
    frames.push_back(EncodeAsDevice(RecordedFrame(i), *e));
    ++i;
  }
  ASSERT_TRUE(testing::WriteRawFrames(testing::SimRecordingDir(), frames).ok());
  auto read = testing::ReadRawFrames(testing::SimRecordingDir());
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  ASSERT_EQ(read->size(), 4u);
  FrameConverter converter(Spec());
  nav::Time arrival = nav::TimeFromSeconds(10);
  for (std::size_t k = 0; k < read->size(); ++k) {
    arrival += std::chrono::milliseconds(34);
    auto out = converter.Convert((*read)[k].View(), arrival);
    ASSERT_TRUE(out.ok()) << k << ": " << out.status().ToString();
    EXPECT_EQ(out->depth_mm, RecordedFrame(k).depth_mm) << k;
    EXPECT_EQ(out->rgb, RecordedFrame(k).rgb) << k;
  }
}

}  // namespace
}  // namespace autochair::hw::openni2
