#include "hw/rnet/rnet_frames.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace autochair::hw::rnet {
namespace {

TEST(RnetFramesTest, JoystickIdCarriesTheDeviceNumber) {
  EXPECT_EQ(JoystickId(0), 0x02000000u);
  EXPECT_EQ(JoystickId(1), 0x02000100u);
  EXPECT_EQ(JoystickId(15), 0x02000F00u);
  EXPECT_EQ(JoystickId(16), 0x02000000u);  // masked to the nibble, never another id
  CanFrame frame = EncodeJoystick(JoystickId(7), {});
  EXPECT_TRUE(IsJoystickId(frame));
  frame.extended = false;
  EXPECT_FALSE(IsJoystickId(frame));
  EXPECT_FALSE(IsJoystickId(EncodeHeartbeat()));
}

// The worked example of hw/README.md: forward +50, turn -20 (to the right) on device 1.
TEST(RnetFramesTest, JoystickFrameByteForByte) {
  const CanFrame frame = EncodeJoystick(JoystickId(1), {.forward = 50, .turn = -20});
  EXPECT_EQ(frame.id, 0x02000100u);
  EXPECT_TRUE(frame.extended);
  EXPECT_FALSE(frame.remote);
  EXPECT_EQ(frame.dlc, 2);
  EXPECT_EQ(frame.data[0], 0x14);  // X = +20: right
  EXPECT_EQ(frame.data[1], 0x32);  // Y = +50: forward
  for (std::size_t i = 2; i < frame.data.size(); ++i) EXPECT_EQ(frame.data[i], 0) << i;
  EXPECT_EQ(ToCandump(frame), "02000100#1432");
}

TEST(RnetFramesTest, FullDeflectionsAndSigns) {
  EXPECT_EQ(ToCandump(EncodeJoystick(JoystickId(1), {.forward = 100, .turn = 0})), "02000100#0064");
  EXPECT_EQ(ToCandump(EncodeJoystick(JoystickId(1), {.forward = -100, .turn = 0})),
            "02000100#009C");
  // Turn left (counter-clockwise, JoystickCommand's positive) is R-net's negative X.
  EXPECT_EQ(ToCandump(EncodeJoystick(JoystickId(1), {.forward = 0, .turn = 100})), "02000100#9C00");
  EXPECT_EQ(ToCandump(EncodeJoystick(JoystickId(1), {.forward = 0, .turn = -100})),
            "02000100#6400");
  EXPECT_EQ(ToCandump(EncodeJoystick(JoystickId(1), {})), "02000100#0000");
}

TEST(RnetFramesTest, OutOfRangeDeflectionsAreClampedNeverWrapped) {
  // 200 as int8 would wrap to -56: full reverse instead of full forward.
  EXPECT_EQ(ToCandump(EncodeJoystick(JoystickId(1), {.forward = 200, .turn = -1000})),
            "02000100#6464");
  EXPECT_EQ(ToCandump(EncodeJoystick(JoystickId(1), {.forward = -128, .turn = 129})),
            "02000100#9C9C");
}

TEST(RnetFramesTest, DecodeRoundTripsEveryDeflection) {
  for (int forward = -100; forward <= 100; forward += 7) {
    for (int turn = -100; turn <= 100; turn += 9) {
      const JoystickCommand command{forward, turn};
      const std::optional<JoystickCommand> decoded =
          DecodeJoystick(EncodeJoystick(JoystickId(3), command));
      ASSERT_TRUE(decoded.has_value());
      EXPECT_EQ(*decoded, command);
    }
  }
}

TEST(RnetFramesTest, DecodeRejectsWhatIsNotAJoystickFrame) {
  const CanFrame good = EncodeJoystick(JoystickId(1), {.forward = 10, .turn = 10});
  ASSERT_TRUE(DecodeJoystick(good).has_value());
  CanFrame wrong_dlc = good;
  wrong_dlc.dlc = 3;
  EXPECT_FALSE(DecodeJoystick(wrong_dlc).has_value());
  CanFrame standard = good;
  standard.extended = false;
  EXPECT_FALSE(DecodeJoystick(standard).has_value());
  CanFrame remote = good;
  remote.remote = true;
  EXPECT_FALSE(DecodeJoystick(remote).has_value());
  CanFrame out_of_range = good;
  out_of_range.data[1] = 0x80;  // -128
  EXPECT_FALSE(DecodeJoystick(out_of_range).has_value());
  CanFrame other_id = good;
  other_id.id = 0x02010100;
  EXPECT_FALSE(DecodeJoystick(other_id).has_value());
}

TEST(RnetFramesTest, HeartbeatByteForByte) {
  const CanFrame frame = EncodeHeartbeat();
  EXPECT_EQ(frame.id, 0x03C30F0Fu);
  EXPECT_TRUE(frame.extended);
  EXPECT_EQ(frame.dlc, 7);
  EXPECT_EQ(ToCandump(frame), "03C30F0F#87878787878787");
  EXPECT_EQ(frame.data[7], 0);
  EXPECT_TRUE(IsHeartbeat(frame));
  CanFrame standard = frame;
  standard.extended = false;
  EXPECT_FALSE(IsHeartbeat(standard));
}

TEST(RnetFramesTest, CandumpFormOfStandardAndRemoteFrames) {
  CanFrame frame;
  frame.id = 0x7B3;
  EXPECT_EQ(ToCandump(frame), "7B3#");
  frame.remote = true;
  EXPECT_EQ(ToCandump(frame), "7B3#R");
  frame = CanFrame{};
  frame.id = 0x00E;
  frame.dlc = 8;
  frame.data = {0x08, 0x90, 0x1C, 0x8A, 0, 0, 0, 0};
  EXPECT_EQ(ToCandump(frame), "00E#08901C8A00000000");
}

TEST(RnetFramesTest, ErrorBitsHaveNames) {
  EXPECT_EQ(DescribeCanErrors(0), "unspecified error");
  EXPECT_THAT(DescribeCanErrors(kCanErrorBusOff | kCanErrorNoAck),
              ::testing::AllOf(::testing::HasSubstr("bus-off"),
                               ::testing::HasSubstr("no acknowledgement")));
}

}  // namespace
}  // namespace autochair::hw::rnet
