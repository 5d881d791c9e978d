// Fuzzes the parser of WebSocket client messages (server/api/ws_messages.h): any text a browser
// or a script sends on /api/v1/ws. An accepted message must satisfy what the session relies on.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "server/api/ws_messages.h"

using autochair::server::api::kWsMaxThrottleMs;
using autochair::server::api::ParseWsClientMessage;
using autochair::server::api::WsTopics;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto m = ParseWsClientMessage({reinterpret_cast<const char*>(data), size});
  if (!m.status.ok()) {
    if (m.status.code() != "invalid_json" && m.status.code() != "invalid_argument") std::abort();
    // The session's error reply (WsEnvelope) echoes the id and the message: both must
    // serialize, since a throw there would end the session's thread.
    const nlohmann::json reply = {
        {"op", "error"},
        {"id", m.id},
        {"msg", {{"code", m.status.code()}, {"message", m.status.message()}}}};
    (void)reply.dump();
    return 0;
  }
  if (m.op == "ping") return 0;
  if (m.op != "subscribe" && m.op != "unsubscribe") std::abort();
  if (m.topics.empty()) std::abort();
  for (const auto& t : m.topics) {
    if (std::find(WsTopics().begin(), WsTopics().end(), t) == WsTopics().end()) std::abort();
  }
  if (m.throttle_ms < 0 || m.throttle_ms > kWsMaxThrottleMs) std::abort();
  const nlohmann::json ack = {{"op", "ack"}, {"id", m.id}, {"msg", {{"topics", m.topics}}}};
  (void)ack.dump();
  return 0;
}
