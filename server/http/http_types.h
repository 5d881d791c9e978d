#pragma once

#include <boost/beast/http.hpp>
#include <string>

namespace autochair::server {

namespace http = boost::beast::http;
using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

// The design's JSON error body: {"error": {"code": "...", "message": "..."}}.
Response MakeErrorResponse(const Request& request, http::status status, const std::string& code,
                           const std::string& message);
Response MakeTextResponse(const Request& request, http::status status, std::string body,
                          const std::string& content_type = "text/plain; charset=utf-8");

}  // namespace autochair::server
