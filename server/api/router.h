#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "maps/accounts.h"
#include "server/http/http_types.h"

namespace autochair::server::api {

// Who is asking: the account behind the bearer token (none on open routes).
struct Caller {
  std::optional<maps::Account> account;
  std::string name() const { return account ? account->name : "anonymous"; }
};

// One matched request: path parameters by name ("{map}" -> "3") and the caller.
struct RouteRequest {
  const Request& http;
  std::map<std::string, std::string> params;
  std::map<std::string, std::string> query;
  Caller caller;
};

using RouteHandler = std::function<Response(const RouteRequest&)>;

// A route and what the OpenAPI document says about it.
struct Route {
  http::verb method;
  std::string pattern;                 // "/api/v1/maps/{map}/versions"
  std::optional<maps::Role> min_role;  // nullopt: open without a token
  std::string summary;
  std::string tag;
  std::string request_schema;   // a components/schemas name, empty when there is no body
  std::string response_schema;  // the 2xx body's schema name, empty for "any JSON"
  RouteHandler handler;
  std::size_t body_limit = 0;  // bytes; 0 = the listener's default
};

// Matches method and path against the routes: literal segments exactly, "{name}" any one
// non-empty segment. A path that matches with another method is 405 with an Allow list.
class Router {
 public:
  void Add(Route route);
  const std::vector<Route>& routes() const { return routes_; }

  struct Match {
    const Route* route = nullptr;  // null: no route for this method
    std::map<std::string, std::string> params;
    std::string allow;  // when route is null and the path exists
  };
  Match Find(http::verb method, std::string_view path) const;

 private:
  std::vector<Route> routes_;
};

// The request target as a std::string_view (Beast has its own string_view type).
inline std::string_view TargetOf(const Request& request) {
  return {request.target().data(), request.target().size()};
}

// The path without its query, and the query's key=value pairs (percent-decoded).
std::string_view PathOf(std::string_view target);
std::map<std::string, std::string> QueryOf(std::string_view target);

// A path parameter as a positive integer id; invalid_argument otherwise.
nav::Result<std::int64_t> IdParam(const RouteRequest& req, const std::string& name);

}  // namespace autochair::server::api
