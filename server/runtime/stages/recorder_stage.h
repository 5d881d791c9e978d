#pragma once

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

#include "hw/replay/recording.h"
#include "server/runtime/stage.h"

namespace autochair::server {

// `autochaird --record DIR`: hands every new camera frame to a writer thread that stores it in
// the TUM layout (hw/replay/recording.h). The tick thread never waits on the disk: when the
// writer falls behind, frames are dropped and counted.
class RecorderStage final : public Stage {
 public:
  static nav::Result<std::unique_ptr<RecorderStage>> Create(const std::string& dir);
  ~RecorderStage() override;
  std::string_view name() const override { return "recorder"; }
  void Step(const TickContext& tick, RuntimeState& state) override;
  // Waits until every queued frame is written (for tests and shutdown).
  void Flush();
  std::size_t dropped() const;
  std::size_t written() const;

 private:
  explicit RecorderStage(hw::RecordingWriter writer);
  void WriterLoop();

  hw::RecordingWriter writer_;
  std::shared_ptr<const nav::RgbdFrame> last_seen_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::shared_ptr<const nav::RgbdFrame>> queue_;
  bool busy_ = false;
  bool stop_ = false;
  std::size_t dropped_ = 0;
  std::size_t written_ = 0;
  std::thread thread_;
};

}  // namespace autochair::server
