#include "tests/hw/rnet/fake_can_bus.h"

#include <algorithm>
#include <iterator>

#include "hw/rnet/rnet_frames.h"

namespace autochair::hw::rnet::fake {

class FakeCanNetwork::Bus final : public CanBus {
 public:
  Bus(FakeCanNetwork& network, int index) : network_(network), index_(index) {}
  const std::string& interface_name() const override { return network_.interface_; }

  nav::Result<CanWrite> Send(const CanFrame& frame) override {
    std::lock_guard lock(network_.mu_);
    if (network_.down_) {
      return nav::Status::Error("can_io_error", network_.interface_ + ": write: Network is down");
    }
    if (network_.tx_full_) return CanWrite::kBusy;
    network_.sent_.push_back({network_.clock_.Now(), frame, index_});
    return CanWrite::kQueued;
  }

  nav::Result<std::optional<CanReceived>> Receive() override {
    std::lock_guard lock(network_.mu_);
    if (network_.down_) {
      return nav::Status::Error("can_io_error", network_.interface_ + ": read: Network is down");
    }
    if (network_.rx_.empty()) return std::optional<CanReceived>();
    CanReceived next = network_.rx_.front();
    network_.rx_.pop_front();
    return std::optional<CanReceived>(next);
  }

 private:
  FakeCanNetwork& network_;
  const int index_;
};

CanBusOpener FakeCanNetwork::Opener() {
  return [this]() -> nav::Result<std::unique_ptr<CanBus>> {
    std::lock_guard lock(mu_);
    ++open_attempts_;
    if (open_error_) {
      return nav::Status::Error("can_open_failed", interface_ + ": " + *open_error_);
    }
    return std::unique_ptr<CanBus>(std::make_unique<Bus>(*this, opens_++));
  };
}

void FakeCanNetwork::SetOpenError(std::optional<std::string> error) {
  std::lock_guard lock(mu_);
  open_error_ = std::move(error);
}

void FakeCanNetwork::SetInterfaceDown(bool down) {
  std::lock_guard lock(mu_);
  down_ = down;
}

void FakeCanNetwork::SetTxQueueFull(bool full) {
  std::lock_guard lock(mu_);
  tx_full_ = full;
}

void FakeCanNetwork::Inject(const CanReceived& received) {
  std::lock_guard lock(mu_);
  rx_.push_back(received);
}

void FakeCanNetwork::InjectMany(const CanFrame& frame, int count) {
  std::lock_guard lock(mu_);
  for (int i = 0; i < count; ++i) rx_.push_back(frame);
}

std::vector<SentFrame> FakeCanNetwork::sent() const {
  std::lock_guard lock(mu_);
  return sent_;
}

int FakeCanNetwork::opens() const {
  std::lock_guard lock(mu_);
  return opens_;
}

int FakeCanNetwork::open_attempts() const {
  std::lock_guard lock(mu_);
  return open_attempts_;
}

std::size_t FakeCanNetwork::pending_rx() const {
  std::lock_guard lock(mu_);
  return rx_.size();
}

std::vector<SentFrame> JoystickFrames(const std::vector<SentFrame>& sent) {
  std::vector<SentFrame> out;
  std::copy_if(sent.begin(), sent.end(), std::back_inserter(out),
               [](const SentFrame& s) { return IsJoystickId(s.frame); });
  return out;
}

std::vector<SentFrame> Heartbeats(const std::vector<SentFrame>& sent) {
  std::vector<SentFrame> out;
  std::copy_if(sent.begin(), sent.end(), std::back_inserter(out),
               [](const SentFrame& s) { return IsHeartbeat(s.frame); });
  return out;
}

JoystickCommand ControllerOutputAt(const std::vector<SentFrame>& sent, nav::Time t,
                                   nav::Duration timeout) {
  const SentFrame* newest = nullptr;
  for (const SentFrame& s : sent) {
    if (s.at > t) break;
    if (IsJoystickId(s.frame)) newest = &s;
  }
  if (newest == nullptr || t - newest->at > timeout) return {};
  return DecodeJoystick(newest->frame).value_or(JoystickCommand{});
}

}  // namespace autochair::hw::rnet::fake
