#pragma once

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl/context.hpp>
#include <memory>

#include "server/http/http_server_options.h"
#include "server/http/request_handler.h"

namespace autochair::server {

// Serves one accepted connection on the socket's strand: reads a request (bounded size,
// bounded time), asks the handler, writes the response, and repeats while the client keeps
// the connection alive; a WebSocket upgrade the handler accepts leaves with the stream.
// With `tls` the connection starts with a TLS handshake (a client that does not speak TLS is
// dropped) and the same loop runs over the encrypted stream; without, it is plain HTTP with no
// TLS layer at all. `options` and `handler` must outlive the connection.
void StartHttpSession(boost::asio::ip::tcp::socket socket, const HttpServerOptions& options,
                      const RequestHandler& handler,
                      std::shared_ptr<boost::asio::ssl::context> tls);

}  // namespace autochair::server
