#include "server/http/http_types.h"

#include <nlohmann/json.hpp>

namespace autochair::server {

Response MakeTextResponse(const Request& request, http::status status, std::string body,
                          const std::string& content_type) {
  Response res{status, request.version()};
  res.set(http::field::server, "autochaird");
  res.set(http::field::content_type, content_type);
  res.set(http::field::cache_control, "no-store");
  res.keep_alive(request.keep_alive());
  res.body() = std::move(body);
  res.prepare_payload();
  return res;
}

Response MakeErrorResponse(const Request& request, http::status status, const std::string& code,
                           const std::string& message) {
  const nlohmann::json body = {{"error", {{"code", code}, {"message", message}}}};
  // The message may quote the request (its path, a query value), which need not be UTF-8:
  // such bytes become U+FFFD instead of a throw that no handler catches.
  return MakeTextResponse(request, status,
                          body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                          "application/json");
}

}  // namespace autochair::server
