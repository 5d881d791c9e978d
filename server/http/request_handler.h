#pragma once

#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/ssl/ssl_stream.hpp>
#include <cstddef>
#include <optional>
#include <string>

#include "server/http/http_types.h"

namespace autochair::server {

// A connection after its TLS handshake (server.http.tls_cert/tls_key set).
using TlsStream = boost::beast::ssl_stream<boost::beast::tcp_stream>;

// Where a request came from (the session knows; the handler may rate-limit by it).
struct ClientInfo {
  std::string address;  // remote IP address
};

// Turns one HTTP request into one response. It knows nothing of sockets, so it is unit-tested
// and fuzzed directly; the session only moves bytes. The base answers /livez and 404s the
// rest; the API (server/api) overrides it.
class RequestHandler {
 public:
  virtual ~RequestHandler() = default;
  virtual Response Handle(const Request& request, const ClientInfo& client) const;
  Response Handle(const Request& request) const { return Handle(request, ClientInfo{}); }

  // The largest body accepted for a request with these headers, bytes (checked before the body
  // is read); 0 keeps the listener's default.
  virtual std::size_t BodyLimit(const Request& /*headers*/) const { return 0; }

  // A WebSocket upgrade request: a response refuses it (sent, then the connection closes);
  // nullopt accepts it, and the session hands its stream to TakeWebSocket.
  virtual std::optional<Response> CheckUpgrade(const Request& request,
                                               const ClientInfo& client) const;
  virtual void TakeWebSocket(boost::beast::tcp_stream /*stream*/, Request /*request*/,
                             const ClientInfo& /*client*/) const {}
  // The same over TLS (WSS). The default drops the connection.
  virtual void TakeSecureWebSocket(TlsStream /*stream*/, Request /*request*/,
                                   const ClientInfo& /*client*/) const {}
};

// The answer to /livez: the process is up and its HTTP threads answer.
Response LivezResponse(const Request& request);

}  // namespace autochair::server
