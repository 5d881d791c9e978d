// The WebSocket client message parser, apart from any session: what is accepted and the error
// each bad message gets back.
#include "server/api/ws_messages.h"

#include <gtest/gtest.h>

namespace autochair::server::api {
namespace {

TEST(WsMessagesTest, SubscribeWithTopicsAndThrottle) {
  const auto m = ParseWsClientMessage(
      R"({"op":"subscribe","id":"s1","topic":"status","topics":["pose","map"],)"
      R"("msg":{"throttle_ms":200}})");
  ASSERT_TRUE(m.status.ok()) << m.status.ToString();
  EXPECT_EQ(m.op, "subscribe");
  EXPECT_EQ(m.id, "s1");
  EXPECT_EQ(m.topics, (std::vector<std::string>{"status", "pose", "map"}));
  EXPECT_EQ(m.throttle_ms, 200);
}

TEST(WsMessagesTest, PingNeedsNoTopicAndKeepsItsId) {
  const auto m = ParseWsClientMessage(R"({"op":"ping","id":7})");
  ASSERT_TRUE(m.status.ok());
  EXPECT_EQ(m.op, "ping");
  EXPECT_EQ(m.id, 7);
  EXPECT_TRUE(m.topics.empty());
}

TEST(WsMessagesTest, NotAnEnvelopeIsInvalidJson) {
  for (const char* text :
       {"", "not json", "[]", R"({"id":1})", R"({"op":3})", "{\"op\":\"\xff\"}"}) {
    const auto m = ParseWsClientMessage(text);
    EXPECT_EQ(m.status.code(), "invalid_json") << text;
    EXPECT_TRUE(m.id.is_null()) << text;
  }
}

TEST(WsMessagesTest, BadRequestsAreInvalidArgumentAndKeepTheId) {
  for (
      const char* text : {
          R"({"op":"publish","id":1,"topic":"status"})",
          R"({"op":"subscribe","id":1})",
          R"({"op":"subscribe","id":1,"topics":[3, null]})",
          R"({"op":"unsubscribe","id":1,"topic":"secrets"})",
          R"({"op":"subscribe","id":1,"topic":"status","msg":{"throttle_ms":-1}})",
          R"({"op":"subscribe","id":1,"topic":"status","msg":{"throttle_ms":600001}})",
          R"({"op":"subscribe","id":1,"topic":"status","msg":{"throttle_ms":1.5}})",
          R"({"op":"subscribe","id":1,"topic":"status","msg":{"throttle_ms":18446744073709551615}})",
      }) {
    const auto m = ParseWsClientMessage(text);
    EXPECT_EQ(m.status.code(), "invalid_argument") << text;
    EXPECT_EQ(m.id, 1) << text;
  }
}

TEST(WsMessagesTest, ThrottleLimitsAreInclusive) {
  EXPECT_EQ(ParseWsClientMessage(R"({"op":"subscribe","topic":"map","msg":{"throttle_ms":600000}})")
                .throttle_ms,
            kWsMaxThrottleMs);
  EXPECT_TRUE(ParseWsClientMessage(R"({"op":"subscribe","topic":"map","msg":{"throttle_ms":0}})")
                  .status.ok());
}

}  // namespace
}  // namespace autochair::server::api
