#pragma once

#include <boost/asio/io_context.hpp>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

#include "maps/accounts.h"
#include "maps/map_store.h"
#include "server/api/api_options.h"
#include "server/api/jobs.h"
#include "server/api/metrics.h"
#include "server/api/rate_limiter.h"
#include "server/api/router.h"
#include "server/api/ws_hub.h"
#include "server/http/request_handler.h"
#include "server/runtime/runtime.h"

namespace autochair::server::api {

// The REST and WebSocket API over the runtime and the stores: routes with role checks, rate
// limiting, metrics per route, /readyz, /metrics, the OpenAPI document, and the WebSocket hub.
// Handle() needs no socket, so tests call it directly.
class ApiServer final : public RequestHandler {
 public:
  ApiServer(boost::asio::io_context& ioc, const ApiOptions& options, Runtime& runtime,
            maps::MapStore& store, maps::AccountStore& accounts, std::size_t body_limit);
  ~ApiServer() override;

  Response Handle(const Request& request, const ClientInfo& client) const override;
  using RequestHandler::Handle;
  std::size_t BodyLimit(const Request& headers) const override;
  std::optional<Response> CheckUpgrade(const Request& request,
                                       const ClientInfo& client) const override;
  void TakeWebSocket(boost::beast::tcp_stream stream, Request request,
                     const ClientInfo& client) const override;
  void TakeSecureWebSocket(TlsStream stream, Request request,
                           const ClientInfo& client) const override;

  // After every tick (any thread): telemetry to WebSocket clients, goal outcomes to the store.
  void OnTick(std::shared_ptr<const Snapshot> snapshot);
  // Mid-tick, on the tick thread (Runtime::SampleListener): the tick's early sample, from which
  // WebSocket clients get status and pose before perception and navigation have run.
  void OnSample(std::shared_ptr<const Snapshot> sample, double sample_ms);
  // Sends the active map version and its zones to the stack (at start and on activation).
  nav::Status LoadActiveMap(const std::string& source) const;

  const Router& router() const { return router_; }
  MetricsRegistry& metrics() const { return metrics_; }
  JobRunner& jobs() const { return *jobs_; }
  WsHub& hub() const { return *hub_; }
  void Shutdown();

  // --- for the route handlers (routes_*.cc) ---
  Runtime& runtime() const { return runtime_; }
  maps::MapStore& store() const { return store_; }
  maps::AccountStore& accounts() const { return accounts_; }
  const ApiOptions& options() const { return options_; }
  // Posts a command; queue_full when the runtime refuses it.
  nav::Status Post(Command command) const;
  // Sends a map's zones to the stack when it is the active map.
  void RefreshZonesIfActive(std::int64_t map_id) const;
  nlohmann::json OpenApi() const;
  Response Readyz(const Request& request) const;
  Response Metrics(const Request& request) const;

 private:
  void AddRoutes();
  void TrackGoal(const Snapshot& snapshot);
  nav::Result<maps::Account> Authenticate(const Request& request, bool allow_query) const;
  // Takes one request from the client's bucket; the 429 when it is empty.
  std::optional<Response> RateLimited(const Request& request, const std::string& key) const;

  boost::asio::io_context& ioc_;
  ApiOptions options_;
  Runtime& runtime_;
  maps::MapStore& store_;
  maps::AccountStore& accounts_;
  std::size_t body_limit_;  // ordinary routes' body limit, bytes (the listener's, at sockets)
  mutable MetricsRegistry metrics_;
  mutable RateLimiter limiter_;
  Router router_;
  std::shared_ptr<WsHub> hub_;
  std::unique_ptr<JobRunner> jobs_;
  mutable LatencyWindow latency_;

  std::mutex goal_mutex_;
  bool mission_was_active_ = false;
};

// Route groups, one file each.
void AddSystemRoutes(Router& router, const ApiServer& api);
void AddMapRoutes(Router& router, const ApiServer& api);
void AddPlaceRoutes(Router& router, const ApiServer& api);
void AddMotionRoutes(Router& router, const ApiServer& api);
void AddAccountRoutes(Router& router, const ApiServer& api);

}  // namespace autochair::server::api
