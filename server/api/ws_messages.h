#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "nav/core/status.h"

namespace autochair::server::api {

// Topics a client may subscribe to.
const std::vector<std::string>& WsTopics();

// The longest throttle a client may ask for, milliseconds.
inline constexpr int kWsMaxThrottleMs = 600000;

// One message from a WebSocket client: {"op", "id", "topic" | "topics", "msg": {"throttle_ms"}}.
struct WsClientMessage {
  // ok, or the error the client is sent back (code invalid_json or invalid_argument).
  nav::Status status;
  std::string op;                   // "ping", "subscribe" or "unsubscribe"
  nlohmann::json id;                // echoed in the reply; null when absent or unparsable
  std::vector<std::string> topics;  // subscribe/unsubscribe: known topics, at least one
  int throttle_ms = 0;              // subscribe: 0 .. kWsMaxThrottleMs
};

// Parses and checks one client text message. Pure, so it can be unit-tested and fuzzed apart
// from the session (server/api/ws_hub.cc).
WsClientMessage ParseWsClientMessage(std::string_view text);

}  // namespace autochair::server::api
