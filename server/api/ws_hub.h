#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "server/api/api_options.h"
#include "server/api/metrics.h"
#include "server/api/telemetry.h"
#include "server/http/http_types.h"
#include "server/runtime/snapshot.h"

namespace autochair::server::api {

inline constexpr const char* kWsSubprotocol = "autochair.v1";
// Topics a client may subscribe to.
const std::vector<std::string>& WsTopics();

// One message for clients: the serialized frame, shared by every client that gets it.
struct WsFrame {
  std::string topic;
  std::shared_ptr<const std::string> data;
  bool binary = false;
};

class WsSession;

// The WebSocket side of the API (/api/v1/ws). Each tick the runtime's snapshot is turned into
// one frame per topic (JSON text, or binary PNG frames for costmaps and map tiles) on the
// hub's strand, then offered to every client, which sends what it subscribed to at its
// throttle. Each client's queue is bounded: when full, its oldest telemetry is dropped (and
// counted), so a slow client never blocks the chair or grows memory. Thread-safe.
class WsHub : public std::enable_shared_from_this<WsHub> {
 public:
  WsHub(boost::asio::io_context& ioc, const ApiOptions& options, MetricsRegistry& metrics);

  // Takes over an upgrade request whose token and Origin were checked.
  void Accept(boost::beast::tcp_stream stream, Request request, std::string account);
  // From any thread (the tick thread): queues the snapshot for broadcast. Cheap: the work runs
  // on the I/O threads, and a snapshot still waiting is replaced by the newer one.
  void Publish(std::shared_ptr<const Snapshot> snapshot);
  // Sends a message on a topic without a snapshot (progress of long jobs).
  void PublishMessage(const std::string& topic, const nlohmann::json& msg);
  int clients() const;
  // Closes every client (server shutdown).
  void CloseAll();

  // The newest frames of a topic, for a client that just subscribed (map: every tile).
  std::vector<WsFrame> Latest(const std::string& topic) const;
  void Register(const std::shared_ptr<WsSession>& session);
  void Unregister(const WsSession* session);
  const ApiOptions& options() const { return options_; }
  MetricsRegistry& metrics() { return metrics_; }

 private:
  void Broadcast();
  void Offer(std::vector<WsFrame> frames);

  boost::asio::io_context& ioc_;
  ApiOptions options_;
  MetricsRegistry& metrics_;
  boost::asio::strand<boost::asio::io_context::executor_type> strand_;

  mutable std::mutex mutex_;
  std::vector<std::weak_ptr<WsSession>> sessions_;
  std::map<std::string, std::vector<WsFrame>> latest_;
  std::shared_ptr<const Snapshot> pending_;  // the newest snapshot not yet broadcast
  bool broadcast_queued_ = false;

  // Broadcast state (hub strand only).
  std::shared_ptr<const Snapshot> previous_;
  MapTiler tiler_;
  std::int64_t events_sent_ = 0;
  std::string last_goal_;
  std::string last_door_;  // phase/sightings/found of the last door message
};

// Serializes a server message: {"op", "id", "topic", "msg"} (id and topic omitted when empty).
std::string WsEnvelope(const std::string& op, const nlohmann::json& id, const std::string& topic,
                       const nlohmann::json& msg);

}  // namespace autochair::server::api
