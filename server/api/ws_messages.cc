#include "server/api/ws_messages.h"

#include <algorithm>

namespace autochair::server::api {

const std::vector<std::string>& WsTopics() {
  static const std::vector<std::string> topics = {"status",        "pose",     "path",     "scan",
                                                  "local_costmap", "map",      "goal",     "door",
                                                  "events",        "progress", "obstacles"};
  return topics;
}

WsClientMessage ParseWsClientMessage(std::string_view text) {
  WsClientMessage out;
  auto fail = [&out](const std::string& code, const std::string& message) {
    out.status = nav::Status::Error(code, message);
    return out;
  };
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("op") || !j["op"].is_string()) {
    return fail("invalid_json", "expected {\"op\", \"id\", \"topic\", \"msg\"}");
  }
  out.id = j.value("id", nlohmann::json(nullptr));
  out.op = j["op"];
  if (out.op == "ping") return out;
  if (out.op != "subscribe" && out.op != "unsubscribe") {
    return fail("invalid_argument", "unknown op '" + out.op + "'");
  }
  if (j.contains("topic") && j["topic"].is_string()) out.topics.push_back(j["topic"]);
  if (j.contains("topics") && j["topics"].is_array()) {
    for (const auto& t : j["topics"]) {
      if (t.is_string()) out.topics.push_back(t);
    }
  }
  if (out.topics.empty()) return fail("invalid_argument", "give a topic or topics");
  for (const auto& t : out.topics) {
    if (std::find(WsTopics().begin(), WsTopics().end(), t) == WsTopics().end()) {
      return fail("invalid_argument", "unknown topic '" + t + "'");
    }
  }
  const nlohmann::json msg = j.value("msg", nlohmann::json::object());
  if (msg.is_object() && msg.contains("throttle_ms")) {
    if (!msg["throttle_ms"].is_number_integer() || msg["throttle_ms"].get<long long>() < 0 ||
        msg["throttle_ms"].get<long long>() > kWsMaxThrottleMs) {
      return fail("invalid_argument", "throttle_ms must be an integer within 0..600000");
    }
    out.throttle_ms = msg["throttle_ms"].get<int>();
  }
  return out;
}

}  // namespace autochair::server::api
