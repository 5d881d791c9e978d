#include "server/http/http_session.h"

#include <boost/asio/dispatch.hpp>
#include <chrono>

#include "nav/core/log.h"

namespace autochair::server {

namespace beast = boost::beast;

HttpSession::HttpSession(boost::asio::ip::tcp::socket&& socket, const HttpServerOptions& options,
                         const RequestHandler& handler)
    : stream_(std::move(socket)), options_(options), handler_(handler) {}

void HttpSession::Run() {
  // Run on the session's strand so no two handlers of one connection run at once.
  boost::asio::dispatch(stream_.get_executor(),
                        beast::bind_front_handler(&HttpSession::Read, shared_from_this()));
}

void HttpSession::Read() {
  parser_.emplace();
  parser_->body_limit(static_cast<std::uint64_t>(options_.body_limit_bytes));
  parser_->header_limit(16 * 1024);
  stream_.expires_after(
      std::chrono::milliseconds(static_cast<long long>(options_.request_timeout_s * 1000.0)));
  http::async_read(stream_, buffer_, *parser_,
                   beast::bind_front_handler(&HttpSession::OnRead, shared_from_this()));
}

void HttpSession::OnRead(beast::error_code ec, std::size_t) {
  if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
      ec == boost::asio::error::operation_aborted || ec == boost::asio::error::connection_reset) {
    return Close();
  }
  // A request that failed to parse has no version or keep-alive to answer with: use HTTP/1.1
  // and close.
  Request stub;
  stub.version(11);
  Response res;
  if (ec == http::error::body_limit) {
    res = MakeErrorResponse(
        stub, http::status::payload_too_large, "payload_too_large",
        "request body exceeds " + std::to_string(options_.body_limit_bytes) + " bytes");
    res.keep_alive(false);
  } else if (ec) {
    res = MakeErrorResponse(stub, http::status::bad_request, "bad_request",
                            "malformed HTTP request: " + ec.message());
    res.keep_alive(false);
  } else {
    res = handler_.Handle(parser_->get());
  }
  response_ = std::make_shared<Response>(std::move(res));
  const bool keep_alive = response_->keep_alive();
  http::async_write(
      stream_, *response_,
      beast::bind_front_handler(&HttpSession::OnWrite, shared_from_this(), keep_alive));
}

void HttpSession::OnWrite(bool keep_alive, beast::error_code ec, std::size_t) {
  response_.reset();
  if (ec || !keep_alive) return Close();
  Read();
}

void HttpSession::Close() {
  beast::error_code ec;
  stream_.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_send, ec);
}

}  // namespace autochair::server
