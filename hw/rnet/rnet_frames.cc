#include "hw/rnet/rnet_frames.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace autochair::hw::rnet {
namespace {

std::uint8_t ToWire(int deflection) {
  const int clamped = std::clamp(deflection, -kMaxDeflection, kMaxDeflection);
  return static_cast<std::uint8_t>(static_cast<std::int8_t>(clamped));
}

int FromWire(std::uint8_t byte) { return static_cast<std::int8_t>(byte); }

}  // namespace

std::uint32_t JoystickId(int device) {
  const auto x = static_cast<std::uint32_t>(device) << kJoystickIdDeviceShift;
  return kJoystickIdBase | (x & kJoystickIdDeviceMask);
}

bool IsJoystickId(const CanFrame& frame) {
  return frame.extended && (frame.id & ~kJoystickIdDeviceMask) == kJoystickIdBase;
}

CanFrame EncodeJoystick(std::uint32_t id, const JoystickCommand& command) {
  CanFrame frame;
  frame.id = id;
  frame.extended = true;
  frame.dlc = kJoystickDlc;
  frame.data[0] = ToWire(-std::clamp(command.turn, -kMaxDeflection, kMaxDeflection));
  frame.data[1] = ToWire(command.forward);
  return frame;
}

std::optional<JoystickCommand> DecodeJoystick(const CanFrame& frame) {
  if (!IsJoystickId(frame) || frame.remote || frame.dlc != kJoystickDlc) return std::nullopt;
  const int x = FromWire(frame.data[0]);
  const int y = FromWire(frame.data[1]);
  if (std::abs(x) > kMaxDeflection || std::abs(y) > kMaxDeflection) return std::nullopt;
  return JoystickCommand{.forward = y, .turn = -x};
}

CanFrame EncodeHeartbeat() {
  CanFrame frame;
  frame.id = kHeartbeatId;
  frame.extended = true;
  frame.dlc = kHeartbeatDlc;
  std::fill_n(frame.data.begin(), kHeartbeatDlc, kHeartbeatByte);
  return frame;
}

bool IsHeartbeat(const CanFrame& frame) {
  return frame.extended && !frame.remote && frame.id == kHeartbeatId;
}

std::string ToCandump(const CanFrame& frame) {
  char buffer[32];
  int n = frame.extended ? std::snprintf(buffer, sizeof buffer, "%08X#", frame.id & 0x1FFFFFFFu)
                         : std::snprintf(buffer, sizeof buffer, "%03X#", frame.id & 0x7FFu);
  std::string text(buffer, static_cast<std::size_t>(n));
  if (frame.remote) return text + "R";
  for (int i = 0; i < std::min<int>(frame.dlc, 8); ++i) {
    std::snprintf(buffer, sizeof buffer, "%02X", frame.data[static_cast<std::size_t>(i)]);
    text += buffer;
  }
  return text;
}

std::string DescribeCanErrors(std::uint32_t bits) {
  static constexpr struct {
    std::uint32_t bit;
    const char* name;
  } kNames[] = {
      {kCanErrorBusOff, "bus-off"},
      {kCanErrorNoAck, "no acknowledgement (no other node on the bus?)"},
      {kCanErrorPassive, "error passive"},
      {kCanErrorWarning, "error warning"},
      {kCanErrorTransceiver, "transceiver (CAN_H/CAN_L wiring)"},
      {kCanErrorProtocol, "protocol violation (bitrate or termination?)"},
      {kCanErrorBusError, "bus error"},
      {kCanErrorTxTimeout, "transmit timeout"},
      {kCanErrorOverflow, "controller buffer overflow"},
      {kCanErrorLostArbitration, "lost arbitration"},
      {kCanErrorRestarted, "controller restarted"},
      {kCanErrorActive, "back to error active"},
  };
  std::string text;
  for (const auto& [bit, name] : kNames) {
    if (bits & bit) text += (text.empty() ? "" : ", ") + std::string(name);
  }
  return text.empty() ? "unspecified error" : text;
}

}  // namespace autochair::hw::rnet
