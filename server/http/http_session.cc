#include "server/http/http_session.h"

#include <boost/asio/dispatch.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>

#include "nav/core/log.h"

namespace autochair::server {

namespace beast = boost::beast;

HttpSession::HttpSession(boost::asio::ip::tcp::socket&& socket, const HttpServerOptions& options,
                         const RequestHandler& handler)
    : stream_(std::move(socket)), options_(options), handler_(handler) {
  boost::system::error_code ec;
  const auto remote = stream_.socket().remote_endpoint(ec);
  if (!ec) client_.address = remote.address().to_string();
}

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
  // The header first: the body limit depends on the route (map imports are larger).
  http::async_read_header(stream_, buffer_, *parser_,
                          beast::bind_front_handler(&HttpSession::OnHeader, shared_from_this()));
}

void HttpSession::OnHeader(beast::error_code ec, std::size_t bytes) {
  if (ec) return OnRead(ec, bytes);
  if (const std::size_t limit = handler_.BodyLimit(parser_->get()); limit > 0) {
    parser_->body_limit(static_cast<std::uint64_t>(limit));
  }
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
    const std::size_t limit = handler_.BodyLimit(parser_->get());
    res = MakeErrorResponse(stub, http::status::payload_too_large, "payload_too_large",
                            "request body exceeds " +
                                std::to_string(limit > 0 ? limit : options_.body_limit_bytes) +
                                " bytes");
    res.keep_alive(false);
  } else if (ec) {
    res = MakeErrorResponse(stub, http::status::bad_request, "bad_request",
                            "malformed HTTP request: " + ec.message());
    res.keep_alive(false);
  } else if (beast::websocket::is_upgrade(parser_->get())) {
    if (auto refusal = handler_.CheckUpgrade(parser_->get(), client_)) {
      refusal->keep_alive(false);
      return Reply(std::move(*refusal));
    }
    stream_.expires_never();  // the WebSocket session sets its own timeouts
    handler_.TakeWebSocket(std::move(stream_), parser_->release(), client_);
    return;
  } else {
    res = handler_.Handle(parser_->get(), client_);
  }
  Reply(std::move(res));
}

void HttpSession::Reply(Response res) {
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
