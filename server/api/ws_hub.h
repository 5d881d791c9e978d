#pragma once

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "server/api/api_options.h"
#include "server/api/metrics.h"
#include "server/api/telemetry.h"
#include "server/api/ws_messages.h"
#include "server/http/http_types.h"
#include "server/http/request_handler.h"
#include "server/runtime/snapshot.h"
#include "server/runtime/thread_priority.h"

namespace autochair::server::api {

inline constexpr const char* kWsSubprotocol = "autochair.v1";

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
// throttle. Each frame is serialized once and shared by all clients. Status and pose come
// from the tick's early sample when the runtime publishes one (before perception and
// navigation run), else from the snapshot, offered before the other topics are encoded. The
// hub and its clients run on a thread of their own at telemetry priority (real time, below the
// tick), so what the rider sees is not delayed by HTTP load: an upgraded connection leaves the
// HTTP I/O threads. Each client's queue is bounded: when full, its oldest telemetry is dropped
// (and counted), so a slow client never blocks the chair or grows memory. Thread-safe.
class WsHub {
 public:
  WsHub(const ApiOptions& options, MetricsRegistry& metrics,
        const ThreadPriority& priority = kTelemetryPriority);
  // Stops the hub's thread (CloseAll first lets clients see a close frame).
  ~WsHub();

  // Takes over an upgrade request whose token and Origin were checked.
  void Accept(boost::beast::tcp_stream stream, Request request, std::string account);
  // The same over TLS (wss://).
  void Accept(TlsStream stream, Request request, std::string account);
  // From any thread (the tick thread): queues the end-of-tick snapshot for broadcast. Cheap:
  // the work runs on the hub's thread, and a snapshot still waiting is replaced by the newer
  // one. Its status and pose go out only when no early sample of this tick or a newer one did.
  void Publish(std::shared_ptr<const Snapshot> snapshot);
  // From the tick thread, mid-tick (Runtime::SampleListener): queues the tick's early sample,
  // from which status and pose go out (status gains loop.sample_ms, the tick's start to the
  // sample). Other topics wait for the end-of-tick snapshot. Cheap, replaced as above.
  void PublishSample(std::shared_ptr<const Snapshot> sample, double sample_ms);
  // Sends a message on a topic without a snapshot (progress of long jobs).
  void PublishMessage(const std::string& topic, const nlohmann::json& msg);
  int clients() const;
  // Closes every client, waits (at most a second) for them to go, and stops the hub's thread:
  // server shutdown. Later publications are dropped.
  void CloseAll();

  // The newest frames of a topic, for a client that just subscribed (map: every tile).
  std::vector<WsFrame> Latest(const std::string& topic) const;
  void Register(const std::shared_ptr<WsSession>& session);
  void Unregister(const WsSession* session);
  const ApiOptions& options() const { return options_; }
  MetricsRegistry& metrics() { return metrics_; }

 private:
  void Broadcast();
  void BroadcastSample();
  // Status and pose of `snap` to every client, and kept for new subscribers.
  void OfferStatusAndPose(const Snapshot& snap, std::optional<double> sample_ms);
  void Offer(std::vector<WsFrame> frames);

  void StopThread();

  ApiOptions options_;
  MetricsRegistry& metrics_;
  // The hub's own I/O: its strand and every client's run on `thread_`.
  std::unique_ptr<boost::asio::io_context> io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_;
  boost::asio::strand<boost::asio::io_context::executor_type> strand_;

  mutable std::mutex mutex_;
  std::vector<std::weak_ptr<WsSession>> sessions_;
  std::map<std::string, std::vector<WsFrame>> latest_;
  std::shared_ptr<const Snapshot> pending_;  // the newest snapshot not yet broadcast
  bool broadcast_queued_ = false;
  std::shared_ptr<const Snapshot> pending_sample_;  // the newest early sample not yet sent
  double pending_sample_ms_ = 0.0;
  bool sample_queued_ = false;

  // Broadcast state (hub strand only).
  std::shared_ptr<const Snapshot> previous_;
  std::int64_t sample_tick_ = -1;  // tick of the newest early sample sent (-1: none yet)
  MapTiler tiler_;
  std::int64_t events_sent_ = 0;
  std::string last_goal_;
  std::string last_door_;  // phase/sightings/found of the last door message

  std::thread thread_;  // last: starts once the hub is built
};

// Serializes a server message: {"op", "id", "topic", "msg"} (id and topic omitted when empty).
std::string WsEnvelope(const std::string& op, const nlohmann::json& id, const std::string& topic,
                       const nlohmann::json& msg);

}  // namespace autochair::server::api
