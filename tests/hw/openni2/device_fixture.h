#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hw/openni2/openni2_frames.h"
#include "nav/core/rgbd_frame.h"
#include "nav/core/status.h"

// Recorded frames for the OpenNI2 conversion tests. There is no recording of a real OpenNI2
// camera in the tree, so the fixture makes one: the simulated chair turning in the bundled
// office, seen by a PrimeSense-like camera (640 x 480, 58 degrees wide), written as a recording
// in the TUM layout (hw/replay). Its frames are then re-encoded into the buffers an OpenNI2
// driver hands over (1 mm or 100 um depth, mirrored, SXGA colour, padded rows) and written as
// raw device buffers beside it, so the conversion runs on exactly what a driver would deliver.
namespace autochair::hw::openni2::testing {

// PrimeSense-like depth intrinsics: 640 x 480, 58 degrees horizontal field of view.
nav::CameraIntrinsics PrimeSenseIntrinsics();

// The recording folder (made once per test process, under the test temp dir): 4 frames.
const std::string& SimRecordingDir();
// Frame i of that recording, as the replay camera reads it (depth mm, registered RGB).
nav::RgbdFrame RecordedFrame(std::size_t i);
std::size_t RecordedFrameCount();

// One image as a driver would hand it over, owning its bytes.
struct RawImage {
  int width = 0;
  int height = 0;
  int stride_bytes = 0;
  PixelFormat format = PixelFormat::kUnknown;
  std::vector<std::uint8_t> bytes;
  std::uint64_t timestamp_us = 0;
  bool mirrored = false;
  DeviceImage View() const;
};
struct RawFrame {
  RawImage depth;
  std::optional<RawImage> color;
  DeviceFrame View() const;
};

// How to encode a recorded frame.
struct Encoding {
  PixelFormat depth_format = PixelFormat::kDepth1mm;  // 1 mm or 100 um
  bool mirrored = false;  // flip the images and flag them mirrored, as a mirroring driver
  bool color = true;      // include the colour image
  int color_width = 0;    // 0: the depth's size; 1280 x 1024: PrimeSense SXGA (see below)
  int color_height = 0;
  int row_padding_bytes = 0;  // extra bytes after each row (a driver's stride)
  std::uint64_t timestamp_us = 0;
};
// Encodes `frame`. A colour size of twice the width with a taller aspect is made as
// PrimeSense's SXGA mode is laid out: the 4:3 view scaled up (pixels repeated) in the top rows,
// extra rows below filled with magenta, which must never reach a converted frame.
RawFrame EncodeAsDevice(const nav::RgbdFrame& frame, const Encoding& encoding);

// Raw device buffers on disk: DIR/device/frames.txt lists "<timestamp_us> <depth file> <w> <h>
// <stride> <format> [<colour file> <w> <h> <stride> <format>]" with files under DIR/device/.
nav::Status WriteRawFrames(const std::string& dir, const std::vector<RawFrame>& frames);
nav::Result<std::vector<RawFrame>> ReadRawFrames(const std::string& dir);

}  // namespace autochair::hw::openni2::testing
