#include "server/http/http_listener.h"

#include <boost/asio/strand.hpp>

#include "nav/core/log.h"
#include "server/http/http_session.h"
#include "server/http/tls_context.h"

namespace autochair::server {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

HttpListener::HttpListener(asio::io_context& ioc, const HttpServerOptions& options,
                           const RequestHandler& handler)
    : ioc_(ioc), options_(options), handler_(handler), acceptor_(asio::make_strand(ioc)) {}

nav::Result<std::shared_ptr<HttpListener>> HttpListener::Open(asio::io_context& ioc,
                                                              const HttpServerOptions& options,
                                                              const RequestHandler& handler) {
  const std::string where = options.bind_address + ":" + std::to_string(options.port);
  boost::system::error_code ec;
  const asio::ip::address address = asio::ip::make_address(options.bind_address, ec);
  if (ec) {
    return nav::Status::Error("invalid_config", "server.bind_address: '" + options.bind_address +
                                                    "' is not an IP address");
  }
  std::shared_ptr<HttpListener> listener(new HttpListener(ioc, options, handler));
  if (!options.tls_cert.empty() || !options.tls_key.empty()) {
    auto tls = MakeTlsContext(options.tls_cert, options.tls_key);
    if (!tls.ok()) {
      return nav::Status::Error("invalid_config", "server.http." + tls.status().message());
    }
    listener->tls_ = std::move(tls).value();
  }
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(options.port));
  auto fail = [&](const char* what) {
    return nav::Status::Error("listen_failed",
                              std::string("cannot ") + what + " " + where + ": " + ec.message());
  };
  listener->acceptor_.open(endpoint.protocol(), ec);
  if (ec) return fail("open a socket for");
  listener->acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  if (ec) return fail("set options on");
  listener->acceptor_.bind(endpoint, ec);
  if (ec) return fail("listen on");
  listener->acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) return fail("listen on");
  listener->port_ = listener->acceptor_.local_endpoint().port();
  return listener;
}

void HttpListener::Start() { Accept(); }

void HttpListener::Stop() {
  asio::post(acceptor_.get_executor(), [self = shared_from_this()] {
    boost::system::error_code ec;
    self->acceptor_.close(ec);
  });
}

void HttpListener::Accept() {
  acceptor_.async_accept(
      asio::make_strand(ioc_),
      [self = shared_from_this()](boost::system::error_code ec, tcp::socket socket) {
        if (ec == asio::error::operation_aborted || !self->acceptor_.is_open()) return;
        if (ec) {
          LOG_WARNING("http") << "accept failed: " << ec.message();
        } else {
          StartHttpSession(std::move(socket), self->options_, self->handler_, self->tls_);
        }
        self->Accept();
      });
}

}  // namespace autochair::server
