#pragma once

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <memory>
#include <optional>

#include "server/http/http_server_options.h"
#include "server/http/request_handler.h"

namespace autochair::server {

// One HTTP connection: reads a request (bounded size, bounded time), asks the handler, writes
// the response, and repeats while the client keeps the connection alive.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(boost::asio::ip::tcp::socket&& socket, const HttpServerOptions& options,
              const RequestHandler& handler);
  void Run();

 private:
  void Read();
  void OnHeader(boost::beast::error_code ec, std::size_t bytes);
  void OnRead(boost::beast::error_code ec, std::size_t bytes);
  void Reply(Response res);
  void OnWrite(bool keep_alive, boost::beast::error_code ec, std::size_t bytes);
  void Close();

  boost::beast::tcp_stream stream_;
  boost::beast::flat_buffer buffer_;
  const HttpServerOptions& options_;
  const RequestHandler& handler_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<Response> response_;  // kept alive until the write completes
  ClientInfo client_;
};

}  // namespace autochair::server
