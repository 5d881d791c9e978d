#include "hw/openni2/camera_link.h"

#include <cstdio>

#include "nav/core/log.h"

namespace autochair::hw::openni2 {
namespace {

constexpr const char* kLogModule = "openni2";

std::string Secs(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

}  // namespace

CameraLink::CameraLink(const OpenNi2CameraOptions& options, std::unique_ptr<DeviceBackend> backend,
                       const nav::Clock& clock)
    : options_(options), backend_(std::move(backend)), clock_(clock) {
  next_open_ = clock_.Now();
}

CameraLink::~CameraLink() { Shutdown(); }

void CameraLink::Shutdown() {
  if (state_ == State::kStreaming) backend_->Close();
  state_ = State::kClosed;
  next_open_.reset();
}

std::string CameraLink::RetryText() const { return "retrying every " + Secs(options_.reconnect_s); }

std::optional<nav::RgbdFrame> CameraLink::TakeFrame() {
  std::optional<nav::RgbdFrame> out = std::move(latest_);
  latest_.reset();
  return out;
}

void CameraLink::Step(nav::Duration max_wait) {
  const nav::Time now = clock_.Now();
  if (state_ == State::kClosed) {
    if (next_open_ && now >= *next_open_) TryOpen(now);
    return;
  }
  if (backend_->Disconnected()) {
    Lose("camera unplugged, " + RetryText());
    return;
  }
  auto read = backend_->ReadFrame(max_wait, [&](const DeviceFrame& frame) {
    const nav::Time arrival = clock_.Now();
    auto converted = converter_->Convert(frame, arrival);
    if (!converted.ok()) {
      ++status_.errors;
      if (converted.status().message() != last_frame_error_) {
        LOG_WARNING(kLogModule) << "frame rejected: " << converted.status().message();
      }
      last_frame_error_ = converted.status().message();
      status_.detail = last_frame_error_;
      return;
    }
    latest_ = std::move(converted).value();
    ++status_.frames;
    last_valid_ = arrival;
    last_frame_error_.clear();
    status_.detail = setup_->note;
  });
  if (!read.ok()) {
    const nav::Status& s = read.status();
    Lose(s.code() == "camera_unplugged" || backend_->Disconnected()
             ? "camera unplugged, " + RetryText()
             : "camera stream failed (" + s.message() + "), reopening; " + RetryText());
    return;
  }
  const double silent_s = nav::ToSeconds(clock_.Now() - last_valid_);
  if (silent_s > options_.frame_timeout_s) {
    Lose(last_frame_error_.empty()
             ? "camera sent no frame for " + Secs(options_.frame_timeout_s) +
                   " (unplugged or stalled), reopening; " + RetryText()
             : last_frame_error_ + "; no valid frame for " + Secs(options_.frame_timeout_s) +
                   ", reopening the camera; " + RetryText());
  }
}

void CameraLink::TryOpen(nav::Time now) {
  ++open_attempts_;
  auto setup = backend_->Open(options_);
  const nav::Time after = clock_.Now();
  if (!setup.ok()) {
    backend_->Close();  // a half-opened device must not linger
    const nav::Status& s = setup.status();
    std::string detail;
    if (s.code() == "camera_not_found") {
      detail =
          was_streaming_ ? "camera unplugged, " + RetryText() : s.message() + "; " + RetryText();
    } else {
      detail = s.message() + "; " + RetryText();
    }
    if (detail != status_.detail) LOG_WARNING(kLogModule) << detail;
    status_.connected = false;
    status_.detail = std::move(detail);
    next_open_ = std::max(now, after) + nav::FromSeconds(options_.reconnect_s);
    return;
  }
  // Intrinsics are fixed for the session: the device's field of view at the delivered size.
  auto intrinsics = IntrinsicsFromFov(setup->width, setup->height, setup->fov, options_.min_range,
                                      options_.max_range);
  if (!intrinsics.ok()) {
    backend_->Close();
    status_.connected = false;
    status_.detail = intrinsics.status().message() + "; " + RetryText();
    LOG_WARNING(kLogModule) << status_.detail;
    next_open_ = after + nav::FromSeconds(options_.reconnect_s);
    return;
  }
  ConversionSpec spec;
  spec.width = options_.width;
  spec.height = options_.height;
  spec.intrinsics = *intrinsics;
  spec.flip = options_.mirror;
  converter_.emplace(spec);  // a fresh device clock: the camera may have restarted
  setup_ = std::move(setup).value();
  state_ = State::kStreaming;
  next_open_.reset();
  last_valid_ = after;
  last_frame_error_.clear();
  ++opens_;
  status_.connected = true;
  status_.detail = setup_->note;
  LOG_INFO(kLogModule) << (was_streaming_ ? "reopened " : "opened ") << setup_->name << " ("
                       << setup_->uri << "): " << setup_->width << "x" << setup_->height << " @ "
                       << setup_->fps << " fps, " << ToString(setup_->depth_format)
                       << (setup_->color ? ", registered colour " : ", no colour")
                       << (setup_->color ? std::to_string(setup_->color_width) + "x" +
                                               std::to_string(setup_->color_height)
                                         : std::string())
                       << ", fx " << spec.intrinsics.fx << " fy " << spec.intrinsics.fy
                       << (setup_->note.empty() ? "" : "; " + setup_->note);
  was_streaming_ = true;
}

void CameraLink::Lose(const std::string& reason) {
  backend_->Close();
  state_ = State::kClosed;
  ++losses_;
  status_.connected = false;
  status_.detail = reason;
  next_open_ = clock_.Now() + nav::FromSeconds(options_.reconnect_s);
  LOG_WARNING(kLogModule) << reason;
}

}  // namespace autochair::hw::openni2
