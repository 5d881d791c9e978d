#include "server/runtime/stages/recorder_stage.h"

#include "nav/core/log.h"

namespace autochair::server {
namespace {
constexpr std::size_t kMaxQueuedFrames = 8;  // ~0.8 s of frames at 10 Hz
}

nav::Result<std::unique_ptr<RecorderStage>> RecorderStage::Create(const std::string& dir) {
  auto writer = hw::RecordingWriter::Create(dir);
  if (!writer.ok()) return writer.status();
  return std::unique_ptr<RecorderStage>(new RecorderStage(std::move(writer).value()));
}

RecorderStage::RecorderStage(hw::RecordingWriter writer)
    : writer_(std::move(writer)), thread_([this] { WriterLoop(); }) {}

RecorderStage::~RecorderStage() {
  Flush();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void RecorderStage::Step(const TickContext&, RuntimeState& state) {
  if (!state.frame || state.frame == last_seen_) return;
  last_seen_ = state.frame;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.size() >= kMaxQueuedFrames) {
      ++dropped_;
      return;
    }
    queue_.push_back(state.frame);
  }
  changed_.notify_all();
}

void RecorderStage::WriterLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stop requested and nothing left
    auto frame = queue_.front();
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    const nav::Status s = writer_.Write(*frame);
    if (!s.ok()) LOG_ERROR("recorder") << s.message();
    lock.lock();
    busy_ = false;
    if (s.ok()) ++written_;
    changed_.notify_all();
  }
}

void RecorderStage::Flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return queue_.empty() && !busy_; });
}

std::size_t RecorderStage::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

std::size_t RecorderStage::written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

}  // namespace autochair::server
