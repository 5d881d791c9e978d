#pragma once

#include <string>
#include <vector>

#include "nav/core/options.h"

namespace autochair::server::api {

// The REST and WebSocket API: limits, rate limiting, browser origins.
struct ApiOptions {
  // Browser origins allowed to open the WebSocket besides the server's own (same host:port),
  // e.g. "https://tablet.local:8443". Requests without an Origin (not a browser) need only a
  // token.
  std::vector<std::string> allowed_origins;
  double rate_limit_per_s = 50.0;     // sustained requests per client (token or address), 1/s
  int rate_limit_burst = 100;         // requests a client may make at once before 429
  int import_body_limit_mb = 64;      // map imports may be this large, MiB (others: http limit)
  int ws_queue_capacity = 64;         // messages waiting per WebSocket client before old drop
  int ws_max_clients = 200;           // further WebSocket upgrades get 503
  double teleop_timeout_s = 0.3;      // the chair stops this long after the last teleop message
  double teleop_max_speed = 0.5;      // teleop speed cap, m/s
  double teleop_max_turn_rate = 0.8;  // teleop turn rate cap, rad/s
  bool metrics_public = false;        // true: /metrics needs no token (a scraper on loopback)
  bool print_first_token = true;      // print an operator token at the first start

  template <class V>
  void VisitFields(V& v) {
    v.Field("allowed_origins", allowed_origins, "extra browser origins allowed for WebSocket");
    v.Field("rate_limit_per_s", rate_limit_per_s, "sustained requests per client, 1/s",
            nav::Range{0.1, 1e6});
    v.Field("rate_limit_burst", rate_limit_burst, "burst of requests per client before 429",
            nav::Range{1, 1e6});
    v.Field("import_body_limit_mb", import_body_limit_mb, "largest map import body, MiB",
            nav::Range{1, 1024});
    v.Field("ws_queue_capacity", ws_queue_capacity, "queued messages per WebSocket client",
            nav::Range{4, 4096});
    v.Field("ws_max_clients", ws_max_clients, "most WebSocket clients at once",
            nav::Range{1, 10000});
    v.Field("teleop_timeout_s", teleop_timeout_s, "dead-man timeout of teleop, s",
            nav::Range{0.05, 2});
    v.Field("teleop_max_speed", teleop_max_speed, "teleop speed cap, m/s", nav::Range{0, 2});
    v.Field("teleop_max_turn_rate", teleop_max_turn_rate, "teleop turn rate cap, rad/s",
            nav::Range{0, 3});
    v.Field("metrics_public", metrics_public, "serve /metrics without a token");
    v.Field("print_first_token", print_first_token,
            "print an operator token once when the database has no account");
  }
};

}  // namespace autochair::server::api
