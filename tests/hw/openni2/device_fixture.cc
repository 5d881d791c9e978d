#include "tests/hw/openni2/device_fixture.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "hw/replay/recording.h"
#include "hw/sim/simulator.h"
#include "nav/core/chair_model.h"

namespace autochair::hw::openni2::testing {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 4;
constexpr double kPi = 3.14159265358979323846;

std::string MakeRecording() {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("openni2_sim_recording_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  sim::SimulatorOptions options;
  options.seed = 12;
  options.camera_hz = 10.0;
  options.camera.intrinsics = PrimeSenseIntrinsics();
  auto sim = sim::MakeSimulator(options, nav::ChairModel{}, nav::TimeFromSeconds(100.0));
  if (!sim.ok()) {
    ADD_FAILURE() << sim.status().ToString();
    return dir.string();
  }
  auto writer = RecordingWriter::Create(dir.string());
  if (!writer.ok()) {
    ADD_FAILURE() << writer.status().ToString();
    return dir.string();
  }
  // The chair turns on the spot, so every frame sees a different part of the office.
  for (int k = 1; writer->frames_written() < kFrames && k < 200; ++k) {
    const nav::Time now = nav::TimeFromSeconds(100.0 + 0.1 * k);
    (*sim)->SetJoystick({0, 60}, now);
    (*sim)->AdvanceTo(now);
    if (auto f = (*sim)->TakeFrame()) {
      if (nav::Status s = writer->Write(f->frame); !s.ok()) ADD_FAILURE() << s.ToString();
    }
  }
  return dir.string();
}

std::vector<std::uint8_t> Pack(const cv::Mat& m, int padding) {
  const std::size_t row = m.cols * m.elemSize();
  std::vector<std::uint8_t> out((row + padding) * m.rows, 0xAB);  // padding bytes: junk
  for (int y = 0; y < m.rows; ++y) std::memcpy(out.data() + (row + padding) * y, m.ptr(y), row);
  return out;
}

const char* FormatName(PixelFormat f) {
  switch (f) {
    case PixelFormat::kDepth1mm:
      return "depth1mm";
    case PixelFormat::kDepth100um:
      return "depth100um";
    case PixelFormat::kRgb888:
      return "rgb888";
    case PixelFormat::kGray16:
      return "gray16";
    case PixelFormat::kYuv422:
      return "yuv422";
    default:
      return "unknown";
  }
}

PixelFormat FormatFromName(const std::string& s) {
  for (PixelFormat f : {PixelFormat::kDepth1mm, PixelFormat::kDepth100um, PixelFormat::kRgb888,
                        PixelFormat::kGray16, PixelFormat::kYuv422}) {
    if (s == FormatName(f)) return f;
  }
  return PixelFormat::kUnknown;
}

}  // namespace

nav::CameraIntrinsics PrimeSenseIntrinsics() {
  nav::CameraIntrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = k.fy = 320.0 / std::tan(58.0 / 2.0 * kPi / 180.0);
  k.cx = 319.5;
  k.cy = 239.5;
  k.min_range = 0.5;
  k.max_range = 4.5;
  return k;
}

const std::string& SimRecordingDir() {
  static const std::string dir = MakeRecording();
  return dir;
}

std::size_t RecordedFrameCount() {
  auto index = ReadRecordingIndex(SimRecordingDir());
  return index.ok() ? index->frames.size() : 0;
}

nav::RgbdFrame RecordedFrame(std::size_t i) {
  auto index = ReadRecordingIndex(SimRecordingDir());
  EXPECT_TRUE(index.ok()) << index.status().ToString();
  if (!index.ok() || i >= index->frames.size()) return {};
  auto frame = ReadRecordedFrame(SimRecordingDir(), *index, i);
  EXPECT_TRUE(frame.ok()) << frame.status().ToString();
  return frame.ok() ? std::move(frame).value() : nav::RgbdFrame{};
}

DeviceImage RawImage::View() const {
  DeviceImage v;
  v.width = width;
  v.height = height;
  v.stride_bytes = stride_bytes;
  v.format = format;
  v.data = bytes.data();
  v.size_bytes = bytes.size();
  v.timestamp_us = timestamp_us;
  v.mirrored = mirrored;
  return v;
}

DeviceFrame RawFrame::View() const {
  DeviceFrame f;
  f.depth = depth.View();
  if (color) f.color = color->View();
  return f;
}

RawFrame EncodeAsDevice(const nav::RgbdFrame& frame, const Encoding& e) {
  const int w = frame.intrinsics.width, h = frame.intrinsics.height;
  cv::Mat depth(h, w, CV_16UC1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint32_t v = frame.depth_mm[static_cast<std::size_t>(y) * w + x];
      if (e.depth_format == PixelFormat::kDepth100um) v = v > 6553 ? 0 : v * 10;  // 16-bit range
      depth.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(v);
    }
  }
  if (e.mirrored) cv::flip(depth, depth, 1);
  RawFrame out;
  out.depth.width = w;
  out.depth.height = h;
  out.depth.stride_bytes = w * 2 + e.row_padding_bytes;
  out.depth.format = e.depth_format;
  out.depth.bytes = Pack(depth, e.row_padding_bytes);  // little-endian host: as USB delivers
  out.depth.timestamp_us = e.timestamp_us;
  out.depth.mirrored = e.mirrored;
  if (e.color && !frame.rgb.empty()) {
    cv::Mat rgb(h, w, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data()));
    cv::Mat color = rgb.clone();
    const int cw = e.color_width ? e.color_width : w, ch = e.color_height ? e.color_height : h;
    if (cw != w || ch != h) {
      // The 4:3 view scaled (pixels repeated) into the top rows; extra rows magenta.
      const ColorCrop crop = RegistrationCrop(cw, ch, w, h);
      color = cv::Mat(ch, cw, CV_8UC3, cv::Scalar(255, 0, 255));
      cv::Mat view;
      cv::resize(rgb, view, cv::Size(crop.width, crop.height), 0, 0, cv::INTER_NEAREST);
      view.copyTo(color(cv::Rect(crop.x, crop.y, crop.width, crop.height)));
    }
    if (e.mirrored) cv::flip(color, color, 1);
    RawImage c;
    c.width = cw;
    c.height = ch;
    c.stride_bytes = cw * 3 + e.row_padding_bytes;
    c.format = PixelFormat::kRgb888;
    c.bytes = Pack(color, e.row_padding_bytes);
    c.timestamp_us = e.timestamp_us + 150;  // colour is captured a little after depth
    c.mirrored = e.mirrored;
    out.color = std::move(c);
  }
  return out;
}

nav::Status WriteRawFrames(const std::string& dir, const std::vector<RawFrame>& frames) {
  const fs::path base = fs::path(dir) / "device";
  fs::create_directories(base);
  std::ofstream index(base / "frames.txt");
  index << "# timestamp_us depth w h stride format [colour w h stride format]\n";
  auto write = [&](const RawImage& img, const std::string& name) {
    std::ofstream f(base / name, std::ios::binary);
    f.write(reinterpret_cast<const char*>(img.bytes.data()),
            static_cast<std::streamsize>(img.bytes.size()));
    index << ' ' << name << ' ' << img.width << ' ' << img.height << ' ' << img.stride_bytes << ' '
          << FormatName(img.format) << (img.mirrored ? ":mirrored" : "");
    return f.good();
  };
  for (std::size_t i = 0; i < frames.size(); ++i) {
    index << frames[i].depth.timestamp_us;
    if (!write(frames[i].depth, std::to_string(i) + ".depth.raw")) {
      return nav::Status::Error("io_error", "cannot write " + (base / "depth").string());
    }
    if (frames[i].color && !write(*frames[i].color, std::to_string(i) + ".rgb.raw")) {
      return nav::Status::Error("io_error", "cannot write " + (base / "rgb").string());
    }
    index << '\n';
  }
  return index.good() ? nav::Status::Ok()
                      : nav::Status::Error("io_error", "cannot write " + base.string());
}

nav::Result<std::vector<RawFrame>> ReadRawFrames(const std::string& dir) {
  const fs::path base = fs::path(dir) / "device";
  std::ifstream index(base / "frames.txt");
  if (!index) return nav::Status::Error("io_error", "no " + (base / "frames.txt").string());
  std::vector<RawFrame> frames;
  std::string line;
  auto read = [&](std::istringstream& in, std::uint64_t ts, RawImage& img) {
    std::string name, format;
    if (!(in >> name >> img.width >> img.height >> img.stride_bytes >> format)) return false;
    img.mirrored = format.size() > 9 && format.substr(format.size() - 9) == ":mirrored";
    if (img.mirrored) format.resize(format.size() - 9);
    img.format = FormatFromName(format);
    img.timestamp_us = ts;
    std::ifstream f(base / name, std::ios::binary);
    img.bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    return static_cast<bool>(f) || f.eof();
  };
  while (std::getline(index, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::uint64_t ts = 0;
    RawFrame frame;
    if (!(in >> ts) || !read(in, ts, frame.depth)) {
      return nav::Status::Error("bad_recording", "bad line: " + line);
    }
    RawImage color;
    if (read(in, ts, color)) frame.color = std::move(color);
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace autochair::hw::openni2::testing
