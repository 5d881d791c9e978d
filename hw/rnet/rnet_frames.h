#pragma once

// The R-net frames the host sends and recognises: identifiers, lengths and byte layout, in this
// one place (hw/README.md, "R-net joystick emulation (SocketCAN)"). Pure code on CanFrame: no
// I/O, no clock.

#include <cstdint>
#include <optional>
#include <string>

#include "hw/drive_types.h"
#include "hw/rnet/can_bus.h"

namespace autochair::hw::rnet {

// ---------------------------------------------------------------------------------------------
// R-net constants, as publicly described by open projects (can2RNET's frame dictionary and its
// captures of a real joystick module). R-net is not publicly specified and variants exist:
// VERIFY EVERY VALUE BELOW ON THE BENCH CHAIR WITH `candump -L can0` BEFORE DRIVING (hw/README.md
// describes the procedure), and change them here only.
// ---------------------------------------------------------------------------------------------

// Bus speed of R-net, bit/s (set on the interface: `ip link set can0 up type can bitrate 125000`).
inline constexpr int kBitrate = 125000;

// Joystick position, extended id 0x02000X00, X = the joystick module's device number (0..15,
// RnetDriveOptions::joystick_device). DLC 2: byte 0 = X axis, byte 1 = Y axis, int8 two's
// complement, -100..100. X positive = stick pushed right (turn right, clockwise); Y positive =
// stick pushed forward. The joystick module sends it every 10 ms.
inline constexpr std::uint32_t kJoystickIdBase = 0x02000000;
inline constexpr std::uint32_t kJoystickIdDeviceMask = 0x00000F00;  // where X sits
inline constexpr int kJoystickIdDeviceShift = 8;
inline constexpr std::uint8_t kJoystickDlc = 2;
inline constexpr int kJoystickPeriodMs = 10;
inline constexpr int kMaxDeflection = 100;  // |X|, |Y| at full deflection

// Joystick module heartbeat, extended id 0x03C30F0F, DLC 7, every byte 0x87, every 100 ms.
// (can2RNET's dictionary lists 8 bytes; its capture of a real module shows 7.)
inline constexpr std::uint32_t kHeartbeatId = 0x03C30F0F;
inline constexpr std::uint8_t kHeartbeatDlc = 7;
inline constexpr std::uint8_t kHeartbeatByte = 0x87;
inline constexpr int kHeartbeatPeriodMs = 100;

// Not sent by the host, documented for the bench: the power module's heartbeat (extended
// 0x0C140X00, 1 byte, about every 1 s) and the speed setting (extended 0x0A040X00, 1 byte,
// 0..100 %), which the host deliberately leaves alone (hw/README.md, "Speed cap").
inline constexpr std::uint32_t kPowerModuleHeartbeatIdBase = 0x0C140000;
inline constexpr std::uint32_t kSpeedSettingIdBase = 0x0A040000;
// ---------------------------------------------------------------------------------------------

// The joystick frame id for device number `device` (0..15; other values are masked).
std::uint32_t JoystickId(int device);
// Whether `frame` has a joystick frame's id (any device number), whatever its payload.
bool IsJoystickId(const CanFrame& frame);

// The joystick frame for `command` on `id`: Y = forward, X = -turn (R-net's X grows to the
// right, JoystickCommand's turn to the left). Deflections are clamped to -100..100.
CanFrame EncodeJoystick(std::uint32_t id, const JoystickCommand& command);
// The command in a joystick frame; nothing if it is not one (id, extended flag, DLC) or a value
// is outside -100..100.
std::optional<JoystickCommand> DecodeJoystick(const CanFrame& frame);

CanFrame EncodeHeartbeat();
bool IsHeartbeat(const CanFrame& frame);

// The frame in candump's compact form, as cansend takes it: "02000100#1432" (extended ids with
// 8 hex digits, standard ones with 3, "R" for a remote frame).
std::string ToCandump(const CanFrame& frame);

}  // namespace autochair::hw::rnet
