#include "hw/replay/recording.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

namespace autochair::hw {
namespace {

namespace fs = std::filesystem;

nav::Status Error(const std::string& message) {
  return nav::Status::Error("bad_recording", message);
}

std::string StampName(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  return buf;
}

nav::Status WriteImage(const fs::path& path, const cv::Mat& image) {
  const fs::path tmp = path.string() + ".tmp.png";
  try {
    if (!cv::imwrite(tmp.string(), image)) return Error("cannot write " + tmp.string());
  } catch (const cv::Exception& e) {
    return Error("cannot write " + tmp.string() + ": " + e.what());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return Error("cannot write " + path.string() + ": " + ec.message());
  return nav::Status::Ok();
}

}  // namespace

nav::Result<RecordingIndex> ReadRecordingIndex(const std::string& dir) {
  RecordingIndex index;
  const fs::path camera = fs::path(dir) / "camera.json";
  std::ifstream cam(camera);
  if (!cam) return Error("cannot read " + camera.string() + ": " + std::strerror(errno));
  try {
    const nlohmann::json j = nlohmann::json::parse(cam);
    if (j.value("format", "") != "autochair-rgbd/1") {
      return Error(camera.string() + ": format: expected \"autochair-rgbd/1\"");
    }
    const auto& in = j.at("intrinsics");
    auto& k = index.intrinsics;
    k.width = in.at("width").get<int>();
    k.height = in.at("height").get<int>();
    k.fx = in.at("fx").get<double>();
    k.fy = in.at("fy").get<double>();
    k.cx = in.at("cx").get<double>();
    k.cy = in.at("cy").get<double>();
    k.min_range = in.value("min_range", k.min_range);
    k.max_range = in.value("max_range", k.max_range);
    if (k.width <= 0 || k.height <= 0 || k.width > 8192 || k.height > 8192) {
      return Error(camera.string() + ": intrinsics: bad image size");
    }
  } catch (const nlohmann::json::exception& e) {
    return Error(camera.string() + ": " + e.what());
  }

  const fs::path frames = fs::path(dir) / "frames.txt";
  std::ifstream in(frames);
  if (!in) return Error("cannot read " + frames.string() + ": " + std::strerror(errno));
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    RecordedFrame f;
    if (!(fields >> f.timestamp_s >> f.rgb_path >> f.depth_path)) {
      return Error(frames.string() + ":" + std::to_string(number) +
                   ": expected \"timestamp rgb_file depth_file\"");
    }
    if (!index.frames.empty() && f.timestamp_s < index.frames.back().timestamp_s) {
      return Error(frames.string() + ":" + std::to_string(number) + ": timestamps go backwards");
    }
    if (f.rgb_path.find("..") != std::string::npos ||
        f.depth_path.find("..") != std::string::npos) {
      return Error(frames.string() + ":" + std::to_string(number) + ": paths must stay inside");
    }
    index.frames.push_back(std::move(f));
  }
  return index;
}

nav::Result<nav::RgbdFrame> ReadRecordedFrame(const std::string& dir, const RecordingIndex& index,
                                              std::size_t i) {
  const RecordedFrame& f = index.frames.at(i);
  const auto& k = index.intrinsics;
  const std::string depth_path = (fs::path(dir) / f.depth_path).string();
  const std::string rgb_path = (fs::path(dir) / f.rgb_path).string();
  cv::Mat depth, bgr;
  try {
    depth = cv::imread(depth_path, cv::IMREAD_ANYDEPTH);
    bgr = cv::imread(rgb_path, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return Error("cannot decode frame " + std::to_string(i) + ": " + e.what());
  }
  if (depth.empty()) return Error("cannot read depth image " + depth_path);
  if (depth.type() != CV_16UC1) return Error(depth_path + ": expected 16-bit single-channel PNG");
  if (depth.cols != k.width || depth.rows != k.height) {
    return Error(depth_path + ": size " + std::to_string(depth.cols) + "x" +
                 std::to_string(depth.rows) + " differs from camera.json");
  }
  if (bgr.empty()) return Error("cannot read colour image " + rgb_path);
  if (bgr.cols != k.width || bgr.rows != k.height) {
    return Error(rgb_path + ": size differs from camera.json");
  }
  nav::RgbdFrame frame;
  frame.stamp = nav::TimeFromSeconds(f.timestamp_s);
  frame.sequence = i;
  frame.intrinsics = k;
  frame.depth_mm.resize(static_cast<std::size_t>(k.width) * k.height);
  frame.rgb.resize(frame.depth_mm.size() * 3);
  for (int y = 0; y < k.height; ++y) {
    const auto* d = depth.ptr<std::uint16_t>(y);
    const auto* c = bgr.ptr<std::uint8_t>(y);
    for (int x = 0; x < k.width; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * k.width + x;
      frame.depth_mm[p] = d[x];
      frame.rgb[3 * p + 0] = c[3 * x + 2];
      frame.rgb[3 * p + 1] = c[3 * x + 1];
      frame.rgb[3 * p + 2] = c[3 * x + 0];
    }
  }
  return frame;
}

nav::Result<RecordingWriter> RecordingWriter::Create(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    return Error("recording folder '" + dir + "' exists and is not empty");
  }
  fs::create_directories(fs::path(dir) / "rgb", ec);
  if (!ec) fs::create_directories(fs::path(dir) / "depth", ec);
  if (ec) return Error("cannot create recording folder '" + dir + "': " + ec.message());
  std::ofstream frames(fs::path(dir) / "frames.txt");
  frames << "# autochair RGB-D recording (TUM layout, depth in millimetres)\n"
            "# timestamp rgb depth\n";
  if (!frames) return Error("cannot write into recording folder '" + dir + "'");
  return RecordingWriter(dir);
}

nav::Status RecordingWriter::Write(const nav::RgbdFrame& frame) {
  if (!frame.HasConsistentSize()) return Error("frame has inconsistent image sizes");
  const nav::CameraIntrinsics& intrinsics = frame.intrinsics;
  if (frames_ == 0) {
    const nlohmann::json camera = {{"format", "autochair-rgbd/1"},
                                   {"intrinsics",
                                    {{"width", intrinsics.width},
                                     {"height", intrinsics.height},
                                     {"fx", intrinsics.fx},
                                     {"fy", intrinsics.fy},
                                     {"cx", intrinsics.cx},
                                     {"cy", intrinsics.cy},
                                     {"min_range", intrinsics.min_range},
                                     {"max_range", intrinsics.max_range}}}};
    std::ofstream out(fs::path(dir_) / "camera.json");
    out << camera.dump(2) << "\n";
    if (!out) return Error("cannot write " + dir_ + "/camera.json");
    intrinsics_ = intrinsics;
  } else if (intrinsics.width != intrinsics_.width || intrinsics.height != intrinsics_.height) {
    return Error("frame size changed during the recording");
  }
  const int w = frame.intrinsics.width, h = frame.intrinsics.height;
  const std::string stamp = StampName(nav::ToSeconds(frame.stamp));
  cv::Mat depth(h, w, CV_16UC1, const_cast<std::uint16_t*>(frame.depth_mm.data()));
  cv::Mat bgr(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y) {
    auto* c = bgr.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * w + x;
      const bool has_rgb = !frame.rgb.empty();
      c[3 * x + 0] = has_rgb ? frame.rgb[3 * p + 2] : 0;
      c[3 * x + 1] = has_rgb ? frame.rgb[3 * p + 1] : 0;
      c[3 * x + 2] = has_rgb ? frame.rgb[3 * p + 0] : 0;
    }
  }
  const std::string rgb_rel = "rgb/" + stamp + ".png", depth_rel = "depth/" + stamp + ".png";
  if (auto s = WriteImage(fs::path(dir_) / depth_rel, depth); !s.ok()) return s;
  if (auto s = WriteImage(fs::path(dir_) / rgb_rel, bgr); !s.ok()) return s;
  std::ofstream frames(fs::path(dir_) / "frames.txt", std::ios::app);
  frames << stamp << " " << rgb_rel << " " << depth_rel << "\n";
  frames.flush();
  if (!frames) return Error("cannot append to " + dir_ + "/frames.txt");
  ++frames_;
  return nav::Status::Ok();
}

}  // namespace autochair::hw
