#include "hw/rnet/socket_can_bus.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "hw/rnet/rnet_drive.h"
#include "hw/rnet/rnet_frames.h"
#include "nav/core/clock.h"

namespace autochair::hw::rnet {
namespace {

using ::testing::HasSubstr;

bool HasFault(const DriveStatus& status, DriveFault fault) {
  return std::find(status.faults.begin(), status.faults.end(), fault) != status.faults.end();
}

TEST(SocketCanBusTest, InterfaceNamesAreChecked) {
  EXPECT_TRUE(IsValidInterfaceName("can0"));
  EXPECT_TRUE(IsValidInterfaceName("vcan0"));
  EXPECT_TRUE(IsValidInterfaceName("can-rnet.1_a"));
  EXPECT_FALSE(IsValidInterfaceName(""));
  EXPECT_FALSE(IsValidInterfaceName("can 0"));
  EXPECT_FALSE(IsValidInterfaceName("../can0"));
  EXPECT_FALSE(IsValidInterfaceName("sixteen-chars-00"));
  EXPECT_EQ(SocketCanBus::Open("can 0").status().code(), "invalid_config");
}

// Works whether or not the kernel has CAN support: either way the error names the interface.
TEST(SocketCanBusTest, AMissingInterfaceIsAClearError) {
  auto bus = SocketCanBus::Open("nocan7");
  ASSERT_FALSE(bus.ok());
  EXPECT_EQ(bus.status().code(), "can_open_failed");
  EXPECT_THAT(bus.status().message(), HasSubstr("nocan7"));
}

TEST(SocketCanBusTest, TheChairsDriveOnAMissingBusReportsAFaultAndNeverCrashes) {
  RnetDriveOptions options;
  options.interface = "nocan7";
  auto drive = OpenRnetDrive(options);
  ASSERT_TRUE(drive.ok()) << drive.status().message();
  nav::WallClock clock;
  for (int i = 0; i < 3; ++i) {
    (*drive)->Send({.forward = 50, .turn = 0}, clock.Now());
    EXPECT_FALSE((*drive)->PollTicks(clock.Now()).has_value());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const DriveStatus s = (*drive)->status(clock.Now());
  EXPECT_FALSE(s.connected);
  ASSERT_TRUE(HasFault(s, DriveFault::kLinkError));
  EXPECT_THAT(s.detail, HasSubstr("nocan7"));
  EXPECT_EQ((*drive)->name(), "rnet");
}

// A dry run on a virtual bus, when the machine has one:
//   sudo modprobe vcan && sudo ip link add dev vcan0 type vcan && sudo ip link set vcan0 up
TEST(SocketCanBusTest, FramesCrossAVirtualBus) {
  auto reader = SocketCanBus::Open("vcan0");
  if (!reader.ok()) GTEST_SKIP() << "no vcan0 here: " << reader.status().message();
  RnetDriveOptions options;
  options.interface = "vcan0";
  options.bus_silent_timeout_ms = 0;
  auto drive = OpenRnetDrive(options);
  ASSERT_TRUE(drive.ok()) << drive.status().message();
  nav::WallClock clock;
  (*drive)->Send({.forward = 50, .turn = -20}, clock.Now());
  int joystick = 0;
  int heartbeats = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(250);
  while (std::chrono::steady_clock::now() < deadline) {
    auto received = (*reader)->Receive();
    ASSERT_TRUE(received.ok()) << received.status().message();
    if (!received->has_value()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    if (const auto* frame = std::get_if<CanFrame>(&**received)) {
      if (IsHeartbeat(*frame)) ++heartbeats;
      if (auto c = DecodeJoystick(*frame)) {
        ++joystick;
        EXPECT_EQ(ToCandump(*frame), "02000100#1432");
      }
    }
  }
  EXPECT_GE(joystick, 10);
  EXPECT_GE(heartbeats, 2);
  EXPECT_TRUE((*drive)->status(clock.Now()).faults.empty()) << (*drive)->status(clock.Now()).detail;
}

}  // namespace
}  // namespace autochair::hw::rnet
