#pragma once

#include <string>

#include "nav/core/options.h"
#include "nav/core/status.h"

namespace autochair::server {

// TLS certificate and key files, checked as the listener would load them: both or neither,
// each a readable file, PEM, and the key belongs to the certificate. Errors name the key
// (tls_cert, tls_key) and the file. Defined in tls_context.cc.
nav::Status CheckTlsFiles(const std::string& cert_path, const std::string& key_path);

struct HttpServerOptions {
  std::string bind_address = "0.0.0.0";  // IPv4 or IPv6 address to listen on
  int port = 8080;                       // TCP port; 0 picks a free one (tests)
  int body_limit_bytes = 1 << 20;        // larger request bodies are refused with 413
  double request_timeout_s = 30.0;       // an idle or slow connection is closed after this
  int threads = 2;                       // threads running the listener and connections
  // HTTPS: with both set, the port speaks TLS only (HTTPS and WSS; plain HTTP is refused).
  std::string tls_cert;  // PEM certificate file (the server's first, then any intermediates)
  std::string tls_key;   // PEM private key file of tls_cert, not encrypted

  bool tls() const { return !tls_cert.empty() && !tls_key.empty(); }

  template <class V>
  void VisitFields(V& v) {
    v.Field("bind_address", bind_address, "address to listen on");
    v.Field("port", port, "TCP port, 0 = any free port", nav::Range{0, 65535});
    v.Field("body_limit_bytes", body_limit_bytes, "largest accepted request body, bytes",
            nav::Range{1024, 256 << 20});
    v.Field("request_timeout_s", request_timeout_s, "idle connection timeout, s",
            nav::Range{1, 3600});
    v.Field("threads", threads, "I/O threads", nav::Range{1, 64});
    v.Field("tls_cert", tls_cert,
            "PEM certificate chain file; with tls_key the listener serves HTTPS and WSS only");
    v.Field("tls_key", tls_key, "PEM private key file of tls_cert (no passphrase)");
  }
  nav::Status Validate() const { return CheckTlsFiles(tls_cert, tls_key); }
};

}  // namespace autochair::server
