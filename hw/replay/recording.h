#pragma once

#include <string>
#include <vector>

#include "nav/core/rgbd_frame.h"
#include "nav/core/status.h"

namespace autochair::hw {

// An RGB-D recording folder in the TUM RGB-D layout, depth in millimetres:
//   DIR/camera.json     {"format": "autochair-rgbd/1", "intrinsics": {...}}
//   DIR/frames.txt      "# timestamp rgb depth" then one line per frame:
//                       "<seconds> rgb/<seconds>.png depth/<seconds>.png"
//   DIR/rgb/*.png       8-bit colour
//   DIR/depth/*.png     16-bit depth, millimetres, 0 = no return
struct RecordedFrame {
  double timestamp_s = 0.0;
  std::string rgb_path;    // relative to the folder
  std::string depth_path;  // relative to the folder
};

struct RecordingIndex {
  nav::CameraIntrinsics intrinsics;
  std::vector<RecordedFrame> frames;  // in time order
};

// Reads camera.json and frames.txt; errors name the file and line.
nav::Result<RecordingIndex> ReadRecordingIndex(const std::string& dir);
// Decodes one frame's images; wrong sizes or unreadable images are errors naming the file.
nav::Result<nav::RgbdFrame> ReadRecordedFrame(const std::string& dir, const RecordingIndex& index,
                                              std::size_t i);

// Writes frames into a new recording folder. Each image is written to a temporary name and
// renamed, and a frame's line is appended to frames.txt only after both images exist, so an
// interrupted recording is still a valid one.
class RecordingWriter {
 public:
  // Creates DIR (which must not exist yet, or be empty). camera.json is written with the first
  // frame's intrinsics; later frames must have the same.
  static nav::Result<RecordingWriter> Create(const std::string& dir);
  nav::Status Write(const nav::RgbdFrame& frame);
  std::size_t frames_written() const { return frames_; }
  const std::string& dir() const { return dir_; }

 private:
  explicit RecordingWriter(std::string dir) : dir_(std::move(dir)) {}
  std::string dir_;
  std::size_t frames_ = 0;
  nav::CameraIntrinsics intrinsics_;
};

}  // namespace autochair::hw
