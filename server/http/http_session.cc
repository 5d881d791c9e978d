#include "server/http/http_session.h"

#include <boost/asio/dispatch.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <limits>
#include <optional>
#include <type_traits>

#include "nav/core/log.h"

namespace autochair::server {
namespace {

namespace beast = boost::beast;
namespace ssl = boost::asio::ssl;
using tcp = boost::asio::ip::tcp;

// One connection over Stream: beast::tcp_stream (plain HTTP) or TlsStream (HTTPS). The two
// differ only in the handshake, the close and where an upgraded WebSocket goes.
template <class Stream>
class HttpSession : public std::enable_shared_from_this<HttpSession<Stream>> {
 public:
  static constexpr bool kTls = std::is_same_v<Stream, TlsStream>;

  HttpSession(tcp::socket&& socket, const HttpServerOptions& options, const RequestHandler& handler,
              std::shared_ptr<ssl::context> tls)
      : stream_(MakeStream(std::move(socket), tls.get())),
        options_(options),
        handler_(handler),
        tls_(std::move(tls)) {
    boost::system::error_code ec;
    const auto remote = tcp_layer().socket().remote_endpoint(ec);
    if (!ec) client_.address = remote.address().to_string();
  }

  void Run() {
    // Run on the session's strand so no two handlers of one connection run at once.
    boost::asio::dispatch(stream_.get_executor(),
                          beast::bind_front_handler(&HttpSession::Start, this->shared_from_this()));
  }

 private:
  static Stream MakeStream(tcp::socket&& socket, ssl::context* tls) {
    if constexpr (kTls) {
      return Stream(std::move(socket), *tls);
    } else {
      return Stream(std::move(socket));
    }
  }
  beast::tcp_stream& tcp_layer() { return beast::get_lowest_layer(stream_); }
  std::chrono::milliseconds Timeout() const {
    return std::chrono::milliseconds(static_cast<long long>(options_.request_timeout_s * 1000.0));
  }

  // The largest body of the request whose header was read: the route's, else the listener's.
  std::uint64_t BodyLimit() const {
    const std::size_t route = handler_.BodyLimit(parser_->get());
    return route > 0 ? route : static_cast<std::uint64_t>(options_.body_limit_bytes);
  }

  void Start() {
    if constexpr (kTls) {
      tcp_layer().expires_after(Timeout());
      stream_.async_handshake(
          ssl::stream_base::server,
          beast::bind_front_handler(&HttpSession::OnHandshake, this->shared_from_this()));
    } else {
      Read();
    }
  }

  void OnHandshake(beast::error_code ec) {
    if (ec) {
      // Plain HTTP on the HTTPS port, a client that distrusts our certificate, or too slow:
      // nothing was read, so there is nothing to answer. The socket closes with the session.
      LOG_DEBUG("http") << "TLS handshake with " << client_.address << " failed: " << ec.message();
      return;
    }
    Read();
  }

  void Read() {
    parser_.emplace();
    // No limit while the header is read: Beast checks a Content-Length against the limit in
    // force when the header ends, which would apply the default to routes with a larger one
    // (map imports). OnHeader sets the route's limit and checks the length itself.
    parser_->body_limit(std::numeric_limits<std::uint64_t>::max());
    parser_->header_limit(16 * 1024);
    tcp_layer().expires_after(Timeout());
    // The header first: the body limit depends on the route (map imports are larger).
    http::async_read_header(
        stream_, buffer_, *parser_,
        beast::bind_front_handler(&HttpSession::OnHeader, this->shared_from_this()));
  }

  void OnHeader(beast::error_code ec, std::size_t bytes) {
    if (ec) return OnRead(ec, bytes);
    const std::uint64_t limit = BodyLimit();
    if (const auto length = parser_->content_length(); length && *length > limit) {
      return OnRead(http::error::body_limit, bytes);  // refused before any of it is read
    }
    parser_->body_limit(limit);  // a chunked body counts against it as it arrives
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&HttpSession::OnRead, this->shared_from_this()));
  }

  void OnRead(beast::error_code ec, std::size_t) {
    if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
        ec == boost::asio::error::operation_aborted || ec == boost::asio::error::connection_reset) {
      return Close();
    }
    if constexpr (kTls) {
      // The client closed the socket without a TLS close_notify: nothing left to say.
      if (ec == ssl::error::stream_truncated) return;
    }
    // A request that failed to parse has no version or keep-alive to answer with: use HTTP/1.1
    // and close.
    Request stub;
    stub.version(11);
    Response res;
    if (ec == http::error::body_limit) {
      res = MakeErrorResponse(stub, http::status::payload_too_large, "payload_too_large",
                              "request body exceeds " + std::to_string(BodyLimit()) + " bytes");
      res.keep_alive(false);
    } else if (ec == http::error::header_limit) {
      res = MakeErrorResponse(stub, http::status::request_header_fields_too_large,
                              "header_too_large", "request headers exceed 16384 bytes");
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
      tcp_layer().expires_never();  // the WebSocket session sets its own timeouts
      if constexpr (kTls) {
        handler_.TakeSecureWebSocket(std::move(stream_), parser_->release(), client_);
      } else {
        handler_.TakeWebSocket(std::move(stream_), parser_->release(), client_);
      }
      return;
    } else {
      res = handler_.Handle(parser_->get(), client_);
    }
    Reply(std::move(res));
  }

  void Reply(Response res) {
    response_ = std::make_shared<Response>(std::move(res));
    const bool keep_alive = response_->keep_alive();
    http::async_write(
        stream_, *response_,
        beast::bind_front_handler(&HttpSession::OnWrite, this->shared_from_this(), keep_alive));
  }

  void OnWrite(bool keep_alive, beast::error_code ec, std::size_t) {
    response_.reset();
    if (ec || !keep_alive) return Close();
    Read();
  }

  void Close() {
    if constexpr (kTls) {
      // close_notify, bounded in time; the socket closes with the session either way.
      tcp_layer().expires_after(std::min(Timeout(), std::chrono::milliseconds(5000)));
      stream_.async_shutdown([self = this->shared_from_this()](beast::error_code) {});
    } else {
      beast::error_code ec;
      stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    }
  }

  Stream stream_;
  beast::flat_buffer buffer_;
  const HttpServerOptions& options_;
  const RequestHandler& handler_;
  std::shared_ptr<ssl::context> tls_;  // kept alive while its connection is (null: plain)
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<Response> response_;  // kept alive until the write completes
  ClientInfo client_;
};

}  // namespace

void StartHttpSession(tcp::socket socket, const HttpServerOptions& options,
                      const RequestHandler& handler, std::shared_ptr<ssl::context> tls) {
  if (tls) {
    std::make_shared<HttpSession<TlsStream>>(std::move(socket), options, handler, std::move(tls))
        ->Run();
  } else {
    std::make_shared<HttpSession<beast::tcp_stream>>(std::move(socket), options, handler, nullptr)
        ->Run();
  }
}

}  // namespace autochair::server
