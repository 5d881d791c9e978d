#pragma once

#include <string>

#include "nav/core/options.h"

namespace autochair::server {

struct HttpServerOptions {
  std::string bind_address = "0.0.0.0";  // IPv4 or IPv6 address to listen on
  int port = 8080;                       // TCP port; 0 picks a free one (tests)
  int body_limit_bytes = 1 << 20;        // larger request bodies are refused with 413
  double request_timeout_s = 30.0;       // an idle or slow connection is closed after this
  int threads = 2;                       // threads running the listener and connections

  template <class V>
  void VisitFields(V& v) {
    v.Field("bind_address", bind_address, "address to listen on");
    v.Field("port", port, "TCP port, 0 = any free port", nav::Range{0, 65535});
    v.Field("body_limit_bytes", body_limit_bytes, "largest accepted request body, bytes",
            nav::Range{1024, 256 << 20});
    v.Field("request_timeout_s", request_timeout_s, "idle connection timeout, s",
            nav::Range{1, 3600});
    v.Field("threads", threads, "I/O threads", nav::Range{1, 64});
  }
};

}  // namespace autochair::server
