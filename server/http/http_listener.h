#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl/context.hpp>
#include <memory>

#include "nav/core/status.h"
#include "server/http/http_server_options.h"
#include "server/http/request_handler.h"

namespace autochair::server {

// Accepts TCP connections and runs one HTTP session per connection on its own strand
// (the Boost.Beast advanced-server layout: timeouts, body limits, keep-alive). With
// options.tls_cert and tls_key every connection is TLS (HTTPS, WSS); plain HTTP is refused.
class HttpListener : public std::enable_shared_from_this<HttpListener> {
 public:
  // Opens, binds and listens; a port in use or a bad address is an error naming the address,
  // a certificate or key that does not load an error naming the file.
  static nav::Result<std::shared_ptr<HttpListener>> Open(boost::asio::io_context& ioc,
                                                         const HttpServerOptions& options,
                                                         const RequestHandler& handler);
  void Start();
  void Stop();
  // The bound port (the real one when options.port was 0).
  unsigned short port() const { return port_; }
  // True when the listener speaks TLS only.
  bool tls() const { return tls_ != nullptr; }

 private:
  HttpListener(boost::asio::io_context& ioc, const HttpServerOptions& options,
               const RequestHandler& handler);
  void Accept();

  boost::asio::io_context& ioc_;
  HttpServerOptions options_;
  const RequestHandler& handler_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::shared_ptr<boost::asio::ssl::context> tls_;  // null: plain HTTP
  unsigned short port_ = 0;
};

}  // namespace autochair::server
