#include "server/http/request_handler.h"

namespace autochair::server {

Response LivezResponse(const Request& request) {
  if (request.method() != http::verb::get && request.method() != http::verb::head) {
    Response res = MakeErrorResponse(request, http::status::method_not_allowed,
                                     "method_not_allowed", "/livez answers GET and HEAD only");
    res.set(http::field::allow, "GET, HEAD");
    return res;
  }
  // The process is up and its HTTP thread answers: that is all liveness means.
  return MakeTextResponse(request, http::status::ok, "ok\n");
}

Response RequestHandler::Handle(const Request& request, const ClientInfo&) const {
  const auto target = request.target();
  const auto path = target.substr(0, target.find('?'));
  if (path == "/livez") return LivezResponse(request);
  return MakeErrorResponse(request, http::status::not_found, "not_found",
                           "no route for " + std::string(path));
}

std::optional<Response> RequestHandler::CheckUpgrade(const Request& request,
                                                     const ClientInfo&) const {
  return MakeErrorResponse(request, http::status::not_found, "not_found",
                           "no WebSocket at " + std::string(request.target()));
}

}  // namespace autochair::server
